// Issue 22, "the plant identified from the recording": the command delay and the lag pole found
// from what a robot's bag holds (the commands and the estimator's distances), never the
// simulator's ground truth, on plants of the grid the README benchmarks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/plant_identification.h"
#include "../support/paper_rig.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
/// experiment train's identification moves on the simulated plant.
std::vector<IdentificationRun> recordOn(const sim::Scenario& scenario, std::size_t samples, unsigned seed)
{
  auto rig = test_support::makeRig(scenario);
  return experiments::recordIdentificationMoves(*rig, samples, seed);
}

sim::Scenario plant(double period, int delay, double lag)
{
  sim::Scenario s = sim::loadScenario(std::string(FVS_SOURCE_DIR) + "/config/scenario_paper.yaml");
  s.timing.visual_period = period;
  s.timing.command_delay_samples = delay;
  s.motion.lag_pole = lag;
  s.motion.rotation_lag_pole = lag;
  return s;
}

TEST(PlantIdentification, FindsTheDelayExactlyAndTheLagWithinTenPercentOnTheGrid)
{
  struct Case
  {
    double period;
    int delay;
    double lag;
  };
  for (const Case c : { Case{ 0.16, 1, 6.5 }, Case{ 0.16, 0, 3.0 }, Case{ 0.16, 2, 15.0 }, Case{ 0.16, 3, 6.5 },
                        Case{ 0.08, 2, 3.0 }, Case{ 0.04, 1, 15.0 }, Case{ 0.08, 0, 6.5 } })
  {
    const std::string name = "period " + std::to_string(c.period) + " s, delay " + std::to_string(c.delay) +
                             ", lag " + std::to_string(c.lag) + " 1/s";
    // Forty samples of 0.16 s, and as long a time at the shorter periods.
    const auto samples = static_cast<std::size_t>(std::lround(40 * 0.16 / c.period));
    const PlantIdentification p =
        identifyPlant(recordOn(plant(c.period, c.delay, c.lag), samples, 7), c.period, name);
    EXPECT_EQ(p.command_delay_samples, c.delay) << name << ": " << describeIdentification(p);
    EXPECT_NEAR(p.lag_pole, c.lag, 0.1 * c.lag) << name << ": " << describeIdentification(p);
    EXPECT_LT(p.residual, 0.3) << name;
    std::printf("%s: %s\n", name.c_str(), describeIdentification(p).c_str());
  }
}

TEST(PlantIdentification, ARecordingThatCannotIdentifyThePlantIsRefused)
{
  const auto refused = [](const std::vector<IdentificationRun>& runs, const std::string& words) {
    try
    {
      identifyPlant(runs, 0.16, "rec.bag");
      ADD_FAILURE() << "accepted; expected: " << words;
    }
    catch (const std::invalid_argument& e)
    {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("rec.bag: ", 0), 0u) << m;
      EXPECT_NE(m.find(words), std::string::npos) << m;
    }
  };
  const std::vector<IdentificationRun> recorded = recordOn(plant(0.16, 1, 6.5), 40, 3);
  // Too short.
  IdentificationRun short_run(recorded[0].begin(), recorded[0].begin() + 10);
  refused({ short_run }, "at least 20");
  // No motion commanded.
  IdentificationRun still = recorded[0];
  for (IdentificationSample& s : still)
    s.command = 0.0;
  refused({ still }, "no motion");
  // Observed motion unrelated to the commands: the distances shuffled.
  IdentificationRun shuffled = recorded[0];
  std::mt19937 random(5);
  std::shuffle(shuffled.begin(), shuffled.end(), random);
  for (std::size_t k = 0; k < shuffled.size(); ++k)
    shuffled[k].command = recorded[0][k].command;
  refused({ shuffled }, "does not follow");
  // The estimate's scale does not matter: the gain takes it.
  std::vector<IdentificationRun> scaled = recorded;
  for (IdentificationRun& run : scaled)
    for (IdentificationSample& s : run)
      s.distance *= 1.3;
  const PlantIdentification p = identifyPlant(scaled, 0.16, "scaled");
  EXPECT_EQ(p.command_delay_samples, 1);
  EXPECT_NEAR(p.gain, 1.3 * identifyPlant(recorded, 0.16, "recorded").gain, 1e-6);
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
