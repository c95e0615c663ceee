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

TEST(LearningFollowsThePlant, ThePapersPlantGivesTheShippedTablesParametersExactly)
{
  // The shipped tables were learnt with d = 3 and eta = 1e-6 (docs/paper_notes.md, Eq. 11): on the
  // paper's plant the derivation gives them to the bit, so that the default `experiment train`
  // writes those tables.
  const LearningParameters p = learningParametersFor(1, 6.5, 0.16);
  EXPECT_EQ(p.credit_delay, 3u);
  EXPECT_EQ(p.eta, 1.0e-6);
  EXPECT_EQ(p.rule, LearningRule::PaperSign);
  LearningParameters weighted;
  weighted.rule = LearningRule::MembershipWeighted;
  EXPECT_EQ(learningParametersFor(1, 6.5, 0.16, weighted).rule, LearningRule::MembershipWeighted) << "the rule is kept";
}

TEST(LearningFollowsThePlant, TheCreditDelayIsWhereACommandsMotionIsCentred)
{
  // d grows one for one with the command delay, and with the lag's time constant in samples.
  for (int delay = 0; delay <= 3; ++delay)
    for (double period : { 0.04, 0.08, 0.16 })
      for (double lag : { 3.0, 6.5, 15.0 })
      {
        const LearningParameters p = learningParametersFor(delay, lag, period);
        const std::string name = std::to_string(delay) + " " + std::to_string(period) + " " + std::to_string(lag);
        EXPECT_EQ(static_cast<double>(p.credit_delay), std::round(delay + 1 + 1 / (lag * period))) << name;
        EXPECT_EQ(learningParametersFor(delay + 1, lag, period).credit_delay, p.credit_delay + 1) << name;
        EXPECT_GE(p.credit_delay, learningParametersFor(delay, 2 * lag, period).credit_delay) << name;
        // eta per sample shrinks with the period and with the delay it is charged over.
        EXPECT_NEAR(p.eta, 1e-6 * (period / 0.16) * (3.0 / static_cast<double>(p.credit_delay)), 1e-18) << name;
        EXPECT_NO_THROW(p.validate()) << name;
      }
  // A robot whose lag is long against its period: d stays within what the trainer keeps.
  EXPECT_EQ(learningParametersFor(3, 0.5, 0.04).credit_delay, LearningParameters::kMaxCreditDelay);
}

TEST(LearningFollowsThePlant, AnImpossiblePlantIsRefusedNamingTheField)
{
  const auto refused = [](int delay, double lag, double period, const std::string& field) {
    try
    {
      learningParametersFor(delay, lag, period);
      ADD_FAILURE() << "accepted " << field;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused(-1, 6.5, 0.16, "command_delay_samples");
  refused(1, 0.0, 0.16, "lag_pole");
  refused(1, std::nan(""), 0.16, "lag_pole");
  refused(1, 6.5, -0.16, "visual_period");
  refused(1, 6.5, std::numeric_limits<double>::infinity(), "visual_period");
}

TEST(LearningFollowsThePlant, ASlowerRobotIsTrainedAndEveryMovePassesDInMotion)
{
  // Issue 22: on a robot with the lag pole at 3 1/s the camera is still 6 cm back when L1's plan
  // starts to decelerate, past L4's start; "sample 0 already reaches F3^D" refused training. D now
  // moves on to the first image of L1 every move reaches only after three images of its own.
  auto rig = test_support::makeRig(plant(0.16, 1, 3.0));
  const std::vector<experiments::LinearMoveRecording> moves =
      experiments::recordLinearMoves(*rig, rig->scenario().points.learning_starts);
  ASSERT_EQ(moves.size(), 4u);
  for (const experiments::LinearMoveRecording& m : moves)
  {
    EXPECT_GE(m.index_of_d, 3u);
    EXPECT_GT(m.speed_at_d, 0.0);
    EXPECT_EQ(m.trajectory.f3_at_d, moves.front().trajectory.f3_at_d) << "one D";
  }
  // On the paper's plant D stays the image nearest where L1 starts to decelerate.
  auto paper = test_support::makeRig(plant(0.16, 1, 6.5));
  const std::vector<experiments::LinearMoveRecording> paper_moves =
      experiments::recordLinearMoves(*paper, paper->scenario().points.learning_starts);
  const experiments::LinearMoveRecording& l1 = paper_moves.front();
  std::size_t nearest = 0;
  for (std::size_t k = 0; k < l1.time.size(); ++k)
    if (std::abs(l1.time[k] - l1.move.deceleration_start_time) < std::abs(l1.time[nearest] - l1.move.deceleration_start_time))
      nearest = k;
  EXPECT_EQ(l1.index_of_d, nearest);
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
