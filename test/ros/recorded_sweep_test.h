#ifndef FUZZY_VISUAL_SERVO_TEST_RECORDED_SWEEP_TEST_H
#define FUZZY_VISUAL_SERVO_TEST_RECORDED_SWEEP_TEST_H

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include "fuzzy_visual_servo/ros/spin_until.h"
#include "../support/temp_dir_test.h"

namespace fuzzy_visual_servo
{
namespace test_support
{
/// The rostests of a recording made by launch/record_sweep.launch (end_launch false): the bag
/// (~bag) once sweep_driver has finished and the recorder has closed it, and a temporary
/// directory for what the tools make of it. The bag is removed afterwards.
class RecordedSweepTest : public TempDirTest
{
protected:
  explicit RecordedSweepTest(std::string prefix) : TempDirTest(std::move(prefix)) {}

  void SetUp() override
  {
    TempDirTest::SetUp();
    if (HasFatalFailure())
      return;
    bag = pnh.param<std::string>("bag", "");
    ASSERT_FALSE(bag.empty()) << "no ~bag";
  }

  void TearDown() override
  {
    if (!bag.empty())
      std::filesystem::remove(bag);
    TempDirTest::TearDown();
  }

  /// Waits for sweep_driver's latched sweep_done, then stops the recorder as Ctrl-C does, which
  /// closes the bag, and waits for the bag to be closed. `what` names what the driver drove.
  void awaitClosedBag(const std::string& what)
  {
    namespace fs = std::filesystem;
    bool done = false;
    const ros::Subscriber sub =
        nh.subscribe<std_msgs::Bool>("sweep_done", 1, [&](const std_msgs::Bool::ConstPtr& m) { done = m->data; });
    ASSERT_TRUE(spinUntil([&] { return done; }, 240.0)) << "sweep_driver did not finish the " << what;
    ASSERT_EQ(std::system("rosnode kill /record_sweep > /dev/null 2>&1"), 0);
    for (int i = 0; i < 300 && !(fs::exists(bag) && !fs::exists(bag + ".active")); ++i)
      ros::WallDuration(0.1).sleep();
    ASSERT_TRUE(fs::exists(bag)) << bag << " was not closed";
  }

  ros::NodeHandle nh, pnh{ "~" };
  std::string bag;
};

}  // namespace test_support
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TEST_RECORDED_SWEEP_TEST_H
