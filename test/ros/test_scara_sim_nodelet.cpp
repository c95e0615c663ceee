// The ScaraSim nodelet under /use_sim_time: images with consistent camera_info, a linear move
// that arrives, and refused requests that say why.
#include <gtest/gtest.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "fuzzy_visual_servo/LinearMove.h"
#include "fuzzy_visual_servo/ResetCamera.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
/// Spins until `done` or `seconds` of wall time passed.
template <class Done>
bool spinUntil(Done done, double seconds)
{
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && !done() && ros::WallTime::now() < deadline)
  {
    ros::spinOnce();
    ros::WallDuration(0.005).sleep();
  }
  return done();
}

/// Under /use_sim_time a ros::Duration timeout runs at the simulator's pace: wait in wall time.
bool waitForService(const std::string& name)
{
  return spinUntil([&] { return ros::service::exists(name, false); }, 30.0);
}
}  // namespace

TEST(ScaraSimNodelet, PublishesImagesWithMatchingCameraInfo)
{
  ros::NodeHandle nh;
  sensor_msgs::CameraInfo::ConstPtr info;
  sensor_msgs::Image::ConstPtr image;
  auto info_sub = nh.subscribe<sensor_msgs::CameraInfo>("camera/camera_info", 1, [&](const auto& m) { info = m; });
  auto image_sub = nh.subscribe<sensor_msgs::Image>("camera/image_raw", 1, [&](const auto& m) { image = m; });
  ASSERT_TRUE(spinUntil([&] { return info && image; }, 30.0));
  EXPECT_EQ(image->width, 640u);
  EXPECT_EQ(image->height, 480u);
  EXPECT_EQ(image->encoding, "mono8");
  EXPECT_EQ(info->width, 640u);
  EXPECT_DOUBLE_EQ(info->K[0], 750.0);  // f k_s = 7.5 mm * 640 px / 6.4 mm
  EXPECT_DOUBLE_EQ(info->K[4], 750.0);
  EXPECT_DOUBLE_EQ(info->K[2], 319.5);
  EXPECT_EQ(info->header.frame_id, "camera_optical_frame");
}

TEST(ScaraSimNodelet, LinearMoveArrivesAtItsTarget)
{
  ros::NodeHandle nh, pnh("~");
  const double tolerance = pnh.param("position_tolerance", 1e-4);
  ASSERT_TRUE(waitForService("linear_move"));
  fvs::LinearMove move;
  move.request.target.x = 0.253;
  move.request.target.y = 0.558;
  move.request.target.z = 0.108;
  ASSERT_TRUE(ros::service::call("linear_move", move));
  ASSERT_TRUE(move.response.success) << move.response.message;
  EXPECT_LT(move.response.acceleration_end_time, move.response.deceleration_start_time);

  geometry_msgs::PoseStamped::ConstPtr pose;
  auto sub = nh.subscribe<geometry_msgs::PoseStamped>("ground_truth/camera_pose", 10, [&](const auto& m) { pose = m; });
  const auto arrived = [&] {
    return pose && std::hypot(pose->pose.position.x - 0.253, pose->pose.position.y - 0.558,
                              pose->pose.position.z - 0.108) < tolerance &&
           pose->header.stamp > move.response.deceleration_start_time;
  };
  EXPECT_TRUE(spinUntil(arrived, 60.0)) << "last camera pose " << (pose ? pose->pose.position.x : -1.0) << ", "
                                        << (pose ? pose->pose.position.y : -1.0);
}

TEST(ScaraSimNodelet, UnreachableResetIsRefusedWithAReason)
{
  ASSERT_TRUE(waitForService("reset"));
  fvs::ResetCamera reset;
  reset.request.position.x = 5.0;  // far beyond the arm's reach
  ASSERT_TRUE(ros::service::call("reset", reset));
  EXPECT_FALSE(reset.response.success);
  EXPECT_FALSE(reset.response.message.empty());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_scara_sim_nodelet");
  return RUN_ALL_TESTS();
}
