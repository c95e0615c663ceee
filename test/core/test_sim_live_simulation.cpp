// sim::LiveSimulation: the clock of successive runs, the headless step and the live step giving
// the same exposures, and the camera faults applied between the renderer and what is delivered.
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "fuzzy_visual_servo/sim/live_simulation.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr std::int64_t kSecond = 1000000000;

class LiveSimulationTest : public ::testing::Test
{
protected:
  LiveSimulationTest()
    : scenario_(loadScenario(std::string(FVS_SOURCE_DIR) + "/config/scenario_paper.yaml"))
    , urdf_(std::string(FVS_SOURCE_DIR) + "/urdf/scara.urdf")
  {
  }

  CameraPose start(std::size_t i) const { return CameraPose::heading(scenario_.points.test_starts.at(i), 0.0); }

  Scenario scenario_;
  std::string urdf_;
};

bool sameImage(const cv::Mat& a, const cv::Mat& b)
{
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST_F(LiveSimulationTest, EachRunStartsOnAWholeSecondAtLeastASecondAfterTheLastClock)
{
  LiveSimulation live(scenario_, urdf_);
  EXPECT_EQ(live.epoch(), 0);
  std::int64_t last = 0;
  std::mt19937 rng(7);
  for (int run = 0; run < 6; ++run)
  {
    const std::int64_t epoch = live.reset(start(run % scenario_.points.test_starts.size()));
    EXPECT_EQ(epoch % kSecond, 0) << "run " << run;
    EXPECT_GE(epoch, last + kSecond) << "run " << run;
    EXPECT_LT(epoch, last + 2 * kSecond) << "run " << run;
    EXPECT_EQ(live.epoch(), epoch);
    // A run of a random number of control periods; the clock only goes forward.
    std::int64_t previous = epoch;
    const int steps = std::uniform_int_distribution<int>(1, 40)(rng);
    for (int k = 0; k < steps; ++k)
    {
      const LiveSimulation::Step s = live.step();
      EXPECT_GT(s.clock, previous);
      EXPECT_EQ(s.clock, live.clockAt(s.time));
      previous = s.clock;
    }
    last = previous;
  }
  // A second reset with no step between starts on the same second as the first.
  const std::int64_t a = live.reset(start(0));
  EXPECT_EQ(live.reset(start(1)), a);
}

TEST_F(LiveSimulationTest, TheClockAddsTheRunsTimeRoundedToTheNanosecondAsRosDoes)
{
  LiveSimulation live(scenario_, urdf_);
  live.step();
  const std::int64_t epoch = live.reset(start(0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> seconds(0.0, 5000.0);
  for (int i = 0; i < 1000; ++i)
  {
    const double t = seconds(rng);
    // ros::Duration(t): whole seconds floor(t), nanoseconds round((t - floor(t)) * 1e9).
    const double whole = std::floor(t);
    const std::int64_t expected =
        epoch + static_cast<std::int64_t>(whole) * kSecond + std::llround((t - whole) * 1e9);
    EXPECT_EQ(live.clockAt(t), expected) << t;
    EXPECT_NEAR(static_cast<double>(live.clockAt(t) - epoch) * 1e-9, t, 1e-9);
  }
  EXPECT_EQ(live.clockAt(0.0), epoch);
  EXPECT_EQ(live.clockAt(1.0), epoch + kSecond);
}

TEST_F(LiveSimulationTest, TheHeadlessStepGivesTheExposuresOfTheLiveStep)
{
  // The same faults on both: delays, drops and repeats come out the same, image for image.
  FaultSettings faults;
  faults.drop_probability = 0.2;
  faults.delay_samples = 1;
  faults.repeat_probability = 0.2;
  faults.occlusion_start = 3;
  faults.occlusion_samples = 2;
  faults.seed = 11;
  LiveSimulation live(scenario_, urdf_), headless(scenario_, urdf_);
  live.faults().setSettings(faults);
  headless.faults().setSettings(faults);
  live.reset(start(1));
  headless.reset(start(1));
  std::size_t delivered = 0, missing = 0;
  for (int sample = 0; sample < 20; ++sample)
  {
    // The robot moves between the samples, the same on both.
    CameraIncrement c;
    c.translation = Eigen::Vector3d(0.0005 * std::sin(sample), 0.0, 0.001);
    live.simulator().command(c);
    headless.simulator().command(c);
    std::optional<Exposure> from_live;
    for (int k = 0; k < 1000 && !from_live; ++k)
      from_live = live.step().image;
    ASSERT_TRUE(from_live) << "no visual sample in 1000 control periods";
    const Exposure from_headless = headless.stepToExposure();
    EXPECT_DOUBLE_EQ(from_live->time, from_headless.time) << "sample " << sample;
    EXPECT_TRUE(from_live->camera.position.isApprox(from_headless.camera.position, 1e-12)) << "sample " << sample;
    ASSERT_EQ(from_live->delivered.has_value(), from_headless.delivered.has_value()) << "sample " << sample;
    if (!from_live->delivered)
    {
      ++missing;
      continue;
    }
    ++delivered;
    EXPECT_DOUBLE_EQ(from_live->delivered->time, from_headless.delivered->time) << "sample " << sample;
    EXPECT_TRUE(sameImage(from_live->delivered->image, from_headless.delivered->image)) << "sample " << sample;
    // What is delivered is never from the future, and a delayed image keeps its exposure's time.
    EXPECT_LE(from_live->delivered->time, from_live->time);
  }
  // The faults were there: some exposures were not delivered, most were.
  EXPECT_GT(missing, 0u);
  EXPECT_GT(delivered, 10u);
}

TEST_F(LiveSimulationTest, AnOcclusionHidesTheSquareFromItsExposuresOnly)
{
  FaultSettings faults;
  faults.occlusion_start = 2;
  faults.occlusion_samples = 1;
  LiveSimulation live(scenario_, urdf_);
  live.faults().setSettings(faults);
  live.reset(start(0));
  std::vector<double> brightest;
  for (int sample = 0; sample < 3; ++sample)
  {
    const Exposure e = live.stepToExposure();
    ASSERT_TRUE(e.delivered);
    double max = 0.0;
    cv::minMaxLoc(e.delivered->image, nullptr, &max);
    brightest.push_back(max);
  }
  // The white square shows in the first and third image, not in the second.
  EXPECT_GT(brightest[0], 200.0);
  EXPECT_LT(brightest[1], brightest[0] - 100.0);
  EXPECT_GT(brightest[2], 200.0);
  EXPECT_FALSE(live.simulator().objectHidden());
}

TEST_F(LiveSimulationTest, AResetOutOfReachChangesNothing)
{
  LiveSimulation live(scenario_, urdf_);
  live.reset(start(0));
  for (int k = 0; k < 10; ++k)
    live.step();
  const std::int64_t epoch = live.epoch();
  const double time = live.simulator().time();
  EXPECT_THROW(live.reset(CameraPose::heading(Eigen::Vector3d(5.0, 5.0, 5.0), 0.0)), std::invalid_argument);
  EXPECT_EQ(live.epoch(), epoch);
  EXPECT_DOUBLE_EQ(live.simulator().time(), time);
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
