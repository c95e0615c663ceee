// The FeatureExtractor nodelet, loaded in a manager, turns a rendered image into the features
// message the core computes for it.
#include <atomic>

#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "../core/render_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
fvs::ImageFeatures::ConstPtr publishUntilAnswered(ros::NodeHandle& nh, const cv::Mat& image,
                                                 const fvs::CameraIntrinsics& k)
{
  image_transport::ImageTransport it(nh);
  image_transport::CameraPublisher pub = it.advertiseCamera("camera/image_raw", 1);
  fvs::ImageFeatures::ConstPtr received;
  ros::Subscriber sub = nh.subscribe<fvs::ImageFeatures>(
      "features", 1, [&received](const fvs::ImageFeatures::ConstPtr& m) { received = m; });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!received && ros::ok() && ros::WallTime::now() < deadline)
  {
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = "camera_optical_frame";
    sensor_msgs::CameraInfo info = fvs::cameraInfoFromIntrinsics(k);
    info.header = header;
    pub.publish(*cv_bridge::CvImage(header, "mono8", image).toImageMsg(), info);
    ros::WallDuration(0.1).sleep();
    ros::spinOnce();
  }
  return received;
}
}  // namespace

TEST(FeatureExtractorNodelet, PublishesFeaturesOfRenderedSquare)
{
  ros::NodeHandle nh, pnh("~");
  const double tolerance = pnh.param("centre_tolerance", 0.1);
  const fvs::CameraIntrinsics k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  fvs::test::SquarePose pose;
  pose.centre = Eigen::Vector3d(0.02, -0.01, 0.25);
  pose.roll = 0.1;
  const auto msg = publishUntilAnswered(nh, fvs::test::renderSquare(pose, k), k);
  ASSERT_TRUE(msg) << "no message on features";
  ASSERT_TRUE(msg->valid) << msg->reason;
  EXPECT_EQ(msg->header.frame_id, "camera_optical_frame");
  const Eigen::Vector2d centre = fvs::test::projectCentre(pose, k);
  EXPECT_NEAR(msg->f1, centre.x() - k.cx, tolerance);
  EXPECT_NEAR(msg->f2, centre.y() - k.cy, tolerance);
  EXPECT_NEAR(msg->f6, pose.roll, 0.2 * M_PI / 180.0);
  const double side_px = k.fx * pose.side / pose.centre.z();
  EXPECT_NEAR(msg->f3 / (side_px * side_px), 1.0, 0.01);
}

TEST(FeatureExtractorNodelet, ReportsDarkImageAsInvalid)
{
  ros::NodeHandle nh;
  const fvs::CameraIntrinsics k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  const auto msg = publishUntilAnswered(nh, cv::Mat(480, 640, CV_8UC1, cv::Scalar(20)), k);
  ASSERT_TRUE(msg);
  EXPECT_FALSE(msg->valid);
  EXPECT_EQ(msg->reason.rfind("no_blob", 0), 0u) << msg->reason;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_feature_extractor_nodelet");
  return RUN_ALL_TESTS();
}
