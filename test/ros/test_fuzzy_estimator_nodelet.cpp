// The FuzzyEstimator nodelet: features in, the core's estimate out; reload_tables refuses a bad
// file, says why, and keeps estimating with the tables it had.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <geometry_msgs/PoseStamped.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "../core/render_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
class FuzzyEstimatorNodelet : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ASSERT_TRUE(ros::service::waitForService("fuzzy_estimator/reload_tables", ros::Duration(30.0)));
    pub_ = nh_.advertise<fvs::ImageFeatures>("features", 1);
    sub_ = nh_.subscribe<fvs::PoseEstimate>("estimate", 1, [this](const fvs::PoseEstimate::ConstPtr& m) { last_ = m; });
    const auto k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
    pose_.centre = Eigen::Vector3d(0.01, 0.0, 0.27);
    pose_.yaw = 0.15;
    const fvs::features::FeatureExtractor extractor(fvs::features::QuadDetectorConfig(), k);
    features_ = extractor.extract(fvs::test::renderSquare(pose_, k));
    ASSERT_TRUE(features_.valid);
  }

  fvs::PoseEstimate::ConstPtr estimateOnce()
  {
    last_.reset();
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while (!last_ && ros::WallTime::now() < deadline)
    {
      pub_.publish(fvs::toMsg(features_, header));
      ros::WallDuration(0.05).sleep();
      ros::spinOnce();
    }
    return last_;
  }

  ros::NodeHandle nh_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  fvs::PoseEstimate::ConstPtr last_;
  fvs::test::SquarePose pose_;
  fvs::features::QuadFeatures features_;
};

TEST_F(FuzzyEstimatorNodelet, EstimatesWhatTheCoreEstimates)
{
  const auto msg = estimateOnce();
  ASSERT_TRUE(msg);
  ASSERT_TRUE(msg->valid) << msg->reason;
  const std::string dir = ros::NodeHandle("~").param<std::string>("rules_dir", "");
  const fvs::estimation::FuzzyPoseEstimator core(
      fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(dir)), {});
  const auto expected = core.estimate(fvs::fromMsg(fvs::toMsg(features_, {})));
  EXPECT_DOUBLE_EQ(msg->beta, expected.beta);
  EXPECT_DOUBLE_EQ(msg->z, expected.z);
  EXPECT_NEAR(msg->beta, pose_.yaw, 0.5 * M_PI / 180);
  EXPECT_NEAR(msg->z, pose_.centre.z(), 0.01 * pose_.centre.z());
}

TEST_F(FuzzyEstimatorNodelet, TheEstimateIsAlsoAPoseStampedAndATfFrame)
{
  // Issue 24: the estimate in the standard types, geometry_msgs/PoseStamped on estimate_pose and
  // the TF frame object_estimate under the features' frame, both the core's
  // objectPoseInCamera() of the estimate.
  geometry_msgs::PoseStamped::ConstPtr pose;
  ros::Subscriber pose_sub = nh_.subscribe<geometry_msgs::PoseStamped>(
      "estimate_pose", 1, [&pose](const geometry_msgs::PoseStamped::ConstPtr& m) { pose = m; });
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  features_.valid = true;
  std_msgs::Header header;
  header.frame_id = "camera_optical_frame";
  fvs::PoseEstimate::ConstPtr estimate;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while ((!pose || !buffer.canTransform("camera_optical_frame", "object_estimate", ros::Time())) &&
         ros::WallTime::now() < deadline)
  {
    header.stamp = ros::Time::now();
    pub_.publish(fvs::toMsg(features_, header));
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }
  ASSERT_TRUE(pose) << "nothing on estimate_pose";
  EXPECT_EQ(pose->header.frame_id, "camera_optical_frame");
  ASSERT_TRUE(last_ && last_->valid);
  const Eigen::Isometry3d expected = fvs::estimation::objectPoseInCamera(fvs::fromMsg(*last_));
  EXPECT_NEAR(pose->pose.position.z, expected.translation().z(), 1e-9);
  EXPECT_NEAR(pose->pose.position.z, pose_.centre.z(), 0.01 * pose_.centre.z());
  EXPECT_NEAR(pose->pose.position.x, pose_.centre.x(), 0.003);
  const geometry_msgs::TransformStamped tf = buffer.lookupTransform("camera_optical_frame", "object_estimate", ros::Time());
  EXPECT_NEAR(tf.transform.translation.z, pose_.centre.z(), 0.01 * pose_.centre.z());
}

TEST_F(FuzzyEstimatorNodelet, BadReloadKeepsTheOldTablesAndSaysWhy)
{
  const auto before = estimateOnce();
  ASSERT_TRUE(before && before->valid);
  const std::string bad = "/tmp/fvs_bad_yaw_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(bad) << "schema_version: 1\nname: yaw_from_f4\ninput: {name: tan_yaw_feature, unit: '1', centres: [0.1, ";
  ros::NodeHandle estimator("fuzzy_estimator");
  std::string good;
  ASSERT_TRUE(estimator.getParam("yaw_table", good));
  estimator.setParam("yaw_table", bad);
  std_srvs::Trigger reload;
  ASSERT_TRUE(ros::service::call("fuzzy_estimator/reload_tables", reload));
  EXPECT_FALSE(reload.response.success);
  EXPECT_NE(reload.response.message.find(bad), std::string::npos) << reload.response.message;
  const auto after = estimateOnce();
  ASSERT_TRUE(after && after->valid);
  EXPECT_DOUBLE_EQ(after->beta, before->beta);

  estimator.setParam("yaw_table", good);
  ASSERT_TRUE(ros::service::call("fuzzy_estimator/reload_tables", reload));
  EXPECT_TRUE(reload.response.success) << reload.response.message;
  std::remove(bad.c_str());
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_fuzzy_estimator_nodelet");
  return RUN_ALL_TESTS();
}
