// A component that disappears mid-servo (issue 26, item 3): the FuzzyEstimator is unloaded from
// the manager while the servo flies A->D. The features of the next image get no estimate; the
// ServoController answers them after ~stale_timeout of wall time as a lost target: LOST on
// servo_state at once (the sim clock waits in lockstep), the motion under way taken back, and
// no motion after it, instead of the simulator waiting command_timeout per image for ever.
#include <atomic>
#include <future>
#include <string>

#include <gtest/gtest.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/ros/ros_servo_runner.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
TEST(StaleInputs, AnEstimatorThatDisappearsMidServoStopsTheRobotAndSaysLost)
{
  ros::NodeHandle nh, pnh("~");
  const fvs::sim::Scenario scenario = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
  fvs::RosServoOptions options;
  options.wall_timeout = 60.0;
  options.max_samples = 24;
  options.stale_samples = 8;  // LOST images enough to see the robot stop; the default ends at the first
  fvs::RosServoRunner runner(nh, scenario, options);
  ASSERT_EQ(runner.waitForPipeline(), "");

  // The unload, from another thread, once the servo has answered a few images of A->D.
  std::atomic<std::size_t> answered{ 0 };
  ros::Subscriber states = nh.subscribe<fvs::ServoState>("servo_state", 100, [&](const fvs::ServoState::ConstPtr& m) {
    answered += m->phase == fvs::ServoState::A_TO_D ? 1 : 0;
  });
  auto unload = std::async(std::launch::async, [&] {
    if (!fvs::spinUntil([&] { return answered >= 4; }, 60.0))
      return std::string("the servo never answered 4 images of A->D");
    nodelet::NodeletUnload srv;
    srv.request.name = "/fuzzy_estimator";
    if (!ros::service::call("/manager/unload_nodelet", srv) || !srv.response.success)
      return std::string("the manager did not unload /fuzzy_estimator");
    return std::string();
  });
  const fvs::RosServoRun run = runner.servoFrom(scenario.points.test_starts.at(0));
  ASSERT_EQ(unload.get(), "");
  // The run ends on the eighth stale answer, naming what went, the samples kept.
  EXPECT_TRUE(run.pipeline_lost);
  EXPECT_NE(run.failure.find("went stale: 8 servo_states LOST with 'stale: no estimate'"), std::string::npos)
      << run.failure;
  EXPECT_NE(run.failure.find("the FuzzyEstimator stopped answering"), std::string::npos) << run.failure;
  ASSERT_GT(run.samples.size(), 10u);
  ASSERT_LT(run.samples.size(), options.max_samples);
  // Every image after the estimator went is answered, and answered LOST; none arrives.
  std::size_t first_lost = run.samples.size();
  for (std::size_t i = 0; i < run.samples.size(); ++i)
    if (run.samples[i].status.phase == fvs::control::ServoPhase::Lost && first_lost == run.samples.size())
      first_lost = i;
  ASSERT_LT(first_lost, run.samples.size()) << "never LOST";
  EXPECT_GE(first_lost, 4u);
  for (std::size_t i = first_lost; i < run.samples.size(); ++i)
  {
    EXPECT_EQ(run.samples[i].status.phase, fvs::control::ServoPhase::Lost) << "sample " << i;
    EXPECT_EQ(run.samples[i].status.reason, "stale: no estimate") << "sample " << i;  // servo_state says why
  }
  // Consecutive images one visual period apart: no image waited out the simulator's timeout.
  for (std::size_t i = 1; i < run.samples.size(); ++i)
    EXPECT_NEAR(run.samples[i].time - run.samples[i - 1].time, scenario.timing.visual_period, 1e-6) << "sample " << i;
  // The robot stops: once the motion under way has run out, it no longer moves.
  const auto& last = run.samples.back().camera.position;
  const auto& before = run.samples[run.samples.size() - 4].camera.position;
  EXPECT_LT((last - before).norm(), 1e-5) << "the camera still moves with the estimator gone";
}

TEST(StaleInputs, ASimulatorThatDisappearsMidServoEndsTheRunAsStalledNotAfterTheWallTimeout)
{
  // Issue 26, item 5: after SIGKILL of the simulator the demo's supervisor waited its 300 s wall
  // timeout with nothing logged. The runner ends a run that gets no servo_state for
  // stall_timeout of wall time, saying so. (After the test above, the estimator is gone too: the
  // images are answered LOST, which is still an answer per image.)
  ros::NodeHandle nh, pnh("~");
  const fvs::sim::Scenario scenario = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
  fvs::RosServoOptions options;
  options.wall_timeout = 120.0;
  options.max_samples = 300;  // stall_timeout its default, 4 s
  options.stale_samples = 1000;  // the estimator went in the test above; this one is about the simulator
  fvs::RosServoRunner runner(nh, scenario, options);
  ASSERT_EQ(runner.waitForPipeline(), "");
  std::atomic<std::size_t> answered{ 0 }, no_features{ 0 };
  ros::Subscriber states = nh.subscribe<fvs::ServoState>("servo_state", 100, [&](const fvs::ServoState::ConstPtr& m) {
    ++answered;
    no_features += m->phase == fvs::ServoState::LOST && m->reason == "stale: no features" ? 1 : 0;
  });
  auto unload = std::async(std::launch::async, [&] {
    if (!fvs::spinUntil([&] { return answered >= 4; }, 60.0))
      return std::string("the servo never answered 4 images");
    nodelet::NodeletUnload srv;
    srv.request.name = "/scara_sim";
    if (!ros::service::call("/manager/unload_nodelet", srv) || !srv.response.success)
      return std::string("the manager did not unload /scara_sim");
    return std::string();
  });
  const ros::WallTime began = ros::WallTime::now();
  const fvs::RosServoRun run = runner.servoFrom(scenario.points.test_starts.at(0));
  const double took = (ros::WallTime::now() - began).toSec();
  ASSERT_EQ(unload.get(), "");
  EXPECT_TRUE(run.pipeline_lost);
  EXPECT_NE(run.failure.find("stalled"), std::string::npos) << run.failure;
  EXPECT_NE(run.failure.find("the simulator scara_sim is gone"), std::string::npos) << run.failure;
  EXPECT_LT(took, 30.0) << "the run waited for the wall timeout";
  // Without images the controller said so once on servo_state: LOST, its inputs stale.
  EXPECT_EQ(no_features.load(), 1u);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_stale_inputs");
  return RUN_ALL_TESTS();
}
