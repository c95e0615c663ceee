// The FeatureExtractor nodelet, loaded in a manager, turns a rendered image into the features
// message the core computes for it.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <cv_bridge/cv_bridge.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <gtest/gtest.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/common/lens_distortion.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/ros/camera_input.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "../core/render_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
fvs::ImageFeatures::ConstPtr publishInfoUntilAnswered(ros::NodeHandle& nh, const cv::Mat& image,
                                                     const sensor_msgs::CameraInfo& camera_info,
                                                     const std::string& topic = "camera/image_raw")
{
  image_transport::ImageTransport it(nh);
  image_transport::CameraPublisher pub = it.advertiseCamera(topic, 1);
  fvs::ImageFeatures::ConstPtr received;
  ros::Subscriber sub = nh.subscribe<fvs::ImageFeatures>(
      "features", 1, [&received](const fvs::ImageFeatures::ConstPtr& m) { received = m; });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!received && ros::ok() && ros::WallTime::now() < deadline)
  {
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = "camera_optical_frame";
    sensor_msgs::CameraInfo info = camera_info;
    info.header = header;
    pub.publish(*cv_bridge::CvImage(header, "mono8", image).toImageMsg(), info);
    ros::WallDuration(0.1).sleep();
    ros::spinOnce();
  }
  return received;
}

fvs::ImageFeatures::ConstPtr publishUntilAnswered(ros::NodeHandle& nh, const cv::Mat& image,
                                                 const fvs::CameraIntrinsics& k)
{
  return publishInfoUntilAnswered(nh, image, fvs::cameraInfoFromIntrinsics(k));
}

/// The shipped tables' camera (the paper's), in whose pixels the nodelet measures the features.
fvs::CameraIntrinsics papersCamera()
{
  return fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
}

/// A camera_info with K = (800, 790, 330, 250), D != 0 (plumb_bob) and P = the paper's camera:
/// a raw camera whose rectified image (image_proc's image_rect) is the paper's pinhole.
sensor_msgs::CameraInfo distortedCameraInfo()
{
  const fvs::CameraIntrinsics p = papersCamera();
  sensor_msgs::CameraInfo info = fvs::cameraInfoFromIntrinsics(p);
  info.K = { 800.0, 0.0, 330.0, 0.0, 790.0, 250.0, 0.0, 0.0, 1.0 };
  info.D = { -0.3, 0.1, 0.001, -0.001, 0.0 };
  return info;
}

/// The image of `ideal` (rendered with P, the rectified pinhole) as the raw camera of `info` sees
/// it: each raw pixel takes the value of the ideal image where undistortion sends it.
cv::Mat distort(const cv::Mat& ideal, const sensor_msgs::CameraInfo& info)
{
  const cv::Matx33d k(info.K[0], info.K[1], info.K[2], info.K[3], info.K[4], info.K[5], info.K[6], info.K[7], info.K[8]);
  const cv::Matx34d p(info.P[0], info.P[1], info.P[2], info.P[3], info.P[4], info.P[5], info.P[6], info.P[7], info.P[8],
                      info.P[9], info.P[10], info.P[11]);
  std::vector<cv::Point2f> raw;
  for (int v = 0; v < ideal.rows; ++v)
    for (int u = 0; u < ideal.cols; ++u)
      raw.emplace_back(float(u), float(v));
  std::vector<cv::Point2f> rectified;
  cv::undistortPoints(raw, rectified, k, info.D, cv::noArray(), p);
  cv::Mat map_x(ideal.size(), CV_32FC1), map_y(ideal.size(), CV_32FC1);
  for (int v = 0; v < ideal.rows; ++v)
    for (int u = 0; u < ideal.cols; ++u)
    {
      map_x.at<float>(v, u) = rectified[std::size_t(v) * ideal.cols + u].x;
      map_y.at<float>(v, u) = rectified[std::size_t(v) * ideal.cols + u].y;
    }
  cv::Mat out;
  cv::remap(ideal, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

void expectSameFeatures(const fvs::ImageFeatures& got, const fvs::features::QuadFeatures& want, double px)
{
  ASSERT_TRUE(got.valid) << got.reason;
  ASSERT_TRUE(want.valid) << want.reason;
  EXPECT_EQ(got.fx, want.fx);
  EXPECT_EQ(got.fy, want.fy);
  EXPECT_NEAR(got.f1, want.f1, px);
  EXPECT_NEAR(got.f2, want.f2, px);
  EXPECT_NEAR(got.f3, want.f3, 0.005 * want.f3);
  EXPECT_NEAR(got.f6, want.f6, 0.2 * M_PI / 180.0);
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

TEST(FeatureExtractorNodelet, ARectifiedImageIsReadWithPNotK)
{
  // Issue 23: K = (800, 790, 330, 250), P = (750, 750, 319.5, 239.5), D != 0; the features of
  // image_proc's image_rect must be those of P's pinhole (before: fx = 800 from K).
  ros::NodeHandle nh("rect");
  fvs::test::SquarePose pose;
  pose.centre = Eigen::Vector3d(0.03, -0.02, 0.28);
  pose.yaw = 0.15;
  pose.roll = 0.1;
  const fvs::CameraIntrinsics p = papersCamera();
  const cv::Mat rectified = fvs::test::renderSquare(pose, p);
  const auto msg = publishInfoUntilAnswered(nh, rectified, distortedCameraInfo(), "image_rect");
  ASSERT_TRUE(msg) << "no features from /rect/image_rect";
  expectSameFeatures(*msg, fvs::features::FeatureExtractor(fvs::features::QuadDetectorConfig(), p).extract(rectified),
                     0.05);
}

TEST(FeatureExtractorNodelet, ARawImageWithDistortionHasItsCornersUndistorted)
{
  // The same view through the raw lens (k1 = -0.3): the corners found in the distorted image,
  // undistorted with K and D into P, give P's features within the resampling's noise; read as
  // an undistorted image they are far off (the metric can fail).
  ros::NodeHandle nh("distorted");
  fvs::test::SquarePose pose;
  pose.centre = Eigen::Vector3d(0.05, 0.03, 0.26);
  pose.yaw = -0.1;
  const fvs::CameraIntrinsics p = papersCamera();
  const cv::Mat ideal = fvs::test::renderSquare(pose, p);
  const sensor_msgs::CameraInfo info = distortedCameraInfo();
  const cv::Mat raw = distort(ideal, info);
  const auto msg = publishInfoUntilAnswered(nh, raw, info, "image_raw");
  ASSERT_TRUE(msg) << "no features from /distorted/image_raw";
  const fvs::features::QuadFeatures want =
      fvs::features::FeatureExtractor(fvs::features::QuadDetectorConfig(), p).extract(ideal);
  expectSameFeatures(*msg, want, 0.3);
  fvs::CameraIntrinsics k = p;
  k.fx = info.K[0];
  k.fy = info.K[4];
  k.cx = info.K[2];
  k.cy = info.K[5];
  const fvs::features::QuadFeatures ignored =
      fvs::features::FeatureExtractor(fvs::features::QuadDetectorConfig(), k, p).extract(raw);
  ASSERT_TRUE(ignored.valid);
  EXPECT_GT(std::abs(ignored.f3 - want.f3), 0.02 * want.f3) << "the distortion did not matter";
}

TEST(ImageCornerRays, AreThePinholesForARawPinholeAndTheUndistortedCornersThroughPForALens)
{
  // ServoMarkers' frustum (issue 23): the image corners' rays through the camera model the
  // extractor reads the camera with. A pinhole: K's unprojection of the corners. The raw lens of
  // distortedCameraInfo(): its corners undistorted with K and D into P (fvs::Lens, the detector's
  // own undistortion), unprojected with P; the naive K unprojection is far from it.
  const fvs::CameraIntrinsics p = papersCamera();
  const auto pinhole = fvs::imageCornerRays(fvs::cameraInfoFromIntrinsics(p), false);
  EXPECT_NEAR(pinhole[0].x(), (-0.5 - p.cx) / p.fx, 1e-12);
  EXPECT_NEAR(pinhole[2].y(), (479.5 - p.cy) / p.fy, 1e-12);
  const sensor_msgs::CameraInfo info = distortedCameraInfo();
  const auto lens_rays = fvs::imageCornerRays(info, false);
  fvs::CameraIntrinsics k = p;
  k.fx = info.K[0];
  k.fy = info.K[4];
  k.cx = info.K[2];
  k.cy = info.K[5];
  fvs::LensDistortion d;
  std::copy(info.D.begin(), info.D.end(), d.coefficients.begin());
  const std::vector<Eigen::Vector2d> rectified = fvs::Lens(k, d, p).undistort(
      { Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(639.5, -0.5), Eigen::Vector2d(639.5, 479.5), Eigen::Vector2d(-0.5, 479.5) });
  for (std::size_t i = 0; i < 4; ++i)
  {
    const Eigen::Vector3d want((rectified[i].x() - p.cx) / p.fx, (rectified[i].y() - p.cy) / p.fy, 1.0);
    // rectifyPoint stops after OpenCV's default 5 iterations: at the image's corners that leaves
    // a few 1e-6 of the normalised plane (0.005 px), which Lens's 20 do not.
    EXPECT_LT((lens_rays[i] - want).norm(), 2e-5) << "corner " << i;
  }
  EXPECT_GT(std::abs(lens_rays[0].x() - (-0.5 - k.cx) / k.fx), 0.01) << "the lens did not matter";
  // Declared rectified: P's unprojection of the corners as they are.
  const auto rect = fvs::imageCornerRays(info, true);
  EXPECT_NEAR(rect[1].x(), (639.5 - p.cx) / p.fx, 1e-12);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_feature_extractor_nodelet");
  return RUN_ALL_TESTS();
}
