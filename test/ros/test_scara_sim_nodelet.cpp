// The ScaraSim nodelet under /use_sim_time: images with consistent camera_info, a linear move
// that arrives, refused requests that say why, a clock that only goes forward across resets, and
// a pause that stops it.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_srvs/Empty.h>

#include "fuzzy_visual_servo/LinearMove.h"
#include "fuzzy_visual_servo/ResetCamera.h"
#include "fuzzy_visual_servo/ros/spin_until.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
/// Spins until `done` or `seconds` of wall time passed.
template <class Done>
bool spinUntil(Done done, double seconds)
{
  return fvs::spinUntil(done, seconds, 0.005);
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
  ASSERT_TRUE(waitForService("scara_sim/linear_move"));
  fvs::LinearMove move;
  move.request.target.x = 0.253;
  move.request.target.y = 0.558;
  move.request.target.z = 0.108;
  ASSERT_TRUE(ros::service::call("scara_sim/linear_move", move));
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
  ASSERT_TRUE(waitForService("scara_sim/reset"));
  fvs::ResetCamera reset;
  reset.request.position.x = 5.0;  // far beyond the arm's reach
  ASSERT_TRUE(ros::service::call("scara_sim/reset", reset));
  EXPECT_FALSE(reset.response.success);
  EXPECT_FALSE(reset.response.message.empty());
}

TEST(ScaraSimNodelet, ClockOnlyGoesForwardAcrossResets)
{
  ros::NodeHandle nh;
  ASSERT_TRUE(waitForService("scara_sim/reset"));
  std::vector<ros::Time> clock;
  auto clock_sub = nh.subscribe<rosgraph_msgs::Clock>("/clock", 100, [&](const auto& m) { clock.push_back(m->clock); });
  std::vector<ros::Time> starts;
  for (const double x : { 0.13, 0.15, 0.17 })  // L1, L2, L3
  {
    const std::size_t seen = clock.size();
    ASSERT_TRUE(spinUntil([&] { return clock.size() > seen + 5; }, 30.0));
    fvs::ResetCamera reset;
    reset.request.position.x = x;
    reset.request.position.y = 0.558;
    reset.request.position.z = 0.108;
    ASSERT_TRUE(ros::service::call("scara_sim/reset", reset));
    ASSERT_TRUE(reset.response.success) << reset.response.message;
    // Everything published before the reset is older than the new run's time 0.
    EXPECT_LT(clock.back(), reset.response.start_time);
    EXPECT_EQ(reset.response.start_time.nsec, 0u) << "runs start on a whole second";
    starts.push_back(reset.response.start_time);
  }
  ASSERT_TRUE(spinUntil([&] { return clock.back() > starts.back() + ros::Duration(0.5); }, 30.0))
      << "the clock did not go on after the last reset";
  for (std::size_t k = 1; k < clock.size(); ++k)
    ASSERT_GT(clock[k], clock[k - 1]) << "the clock went back at message " << k;
  for (std::size_t k = 1; k < starts.size(); ++k)
    EXPECT_GE((starts[k] - starts[k - 1]).toSec(), 1.0);
}

TEST(ScaraSimNodelet, PausedPhysicsPublishNothingUntilUnpaused)
{
  ros::NodeHandle nh;
  ASSERT_TRUE(waitForService("scara_sim/pause_physics"));
  ASSERT_TRUE(waitForService("scara_sim/unpause_physics"));
  ros::Time last;
  std::size_t count = 0;
  auto clock_sub = nh.subscribe<rosgraph_msgs::Clock>("/clock", 100, [&](const auto& m) {
    last = m->clock;
    ++count;
  });
  ASSERT_TRUE(spinUntil([&] { return count > 5; }, 30.0));
  std_srvs::Empty call;
  ASSERT_TRUE(ros::service::call("scara_sim/pause_physics", call));
  // What was on its way when the call returned arrives; then nothing.
  spinUntil([] { return false; }, 0.3);
  const ros::Time paused_at = last;
  const std::size_t paused_count = count;
  spinUntil([] { return false; }, 1.0);
  EXPECT_EQ(count, paused_count) << "the clock went on while paused";
  EXPECT_EQ(last, paused_at);
  ASSERT_TRUE(ros::service::call("scara_sim/unpause_physics", call));
  EXPECT_TRUE(spinUntil([&] { return last > paused_at + ros::Duration(1.0); }, 30.0)) << "no clock after unpause";
}

TEST(ScaraSimNodelet, ServicesSitUnderTheSimulatorsNameNotAtTheRoot)
{
  for (const char* name : { "reset", "pause_physics", "unpause_physics", "linear_move", "set_object_motion" })
  {
    EXPECT_TRUE(waitForService(std::string("scara_sim/") + name)) << name;
    EXPECT_FALSE(ros::service::exists(std::string("/") + name, false)) << "/" << name << " is still at the root";
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_scara_sim_nodelet");
  return RUN_ALL_TESTS();
}
