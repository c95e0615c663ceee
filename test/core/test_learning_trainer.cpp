#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
constexpr double EPS = 1e-15;  // relative rounding of a sum of a few increments

class FmfnnTrainerTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    trajectory.delta_f3_at_d = 800.0;
    trajectory.f3_at_d = 11000.0;
    trajectory.f3_at_t = 14700.0;
    trajectory.f3 = { 11000.0, 11900.0, 12800.0, 13600.0, 14200.0, 14550.0, 14680.0, 14700.0 };
    trajectory.distance_to_target = { 0.034, 0.023, 0.0135, 0.0065, 0.0025, 0.0008, 0.0002, 0.0 };
    network = std::make_unique<Fmfnn>(
        Fmfnn::initial(trajectory.f3_at_d, trajectory.f3_at_t, trajectory.approachStepAtD(), FmfnnLayout{}, slope));

    // Areas a little off the reference, as a closed loop would measure them.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> off(-150.0, 150.0);
    for (std::size_t t = 0; t < trajectory.size(); ++t)
      measured.push_back(trajectory.f3[t] + (t == 0 ? 0.0 : off(rng)));
  }

  FmfnnTrainer trainer(LearningRule rule, std::size_t credit_delay = 1) const
  {
    LearningParameters parameters;
    parameters.rule = rule;
    parameters.eta = eta;
    parameters.credit_delay = credit_delay;
    return FmfnnTrainer(*network, trajectory, 3, 0.16, parameters);
  }

  // Weights expected after one trial along `measured`: each update depends only on the areas and
  // errors of the trial, never on the weights, so the increments add up independently.
  std::vector<double> expectedWeights(LearningRule rule, std::size_t credit_delay) const
  {
    std::vector<double> weights = network->weights();
    for (std::size_t t = credit_delay; t < measured.size(); ++t)
    {
      const double error = trajectory.f3[t] - measured[t];
      const std::vector<double> phi = network->table().memberships(measured[t - credit_delay]);
      for (std::size_t i = 0; i < weights.size(); ++i)
        if (rule == LearningRule::Printed)
          weights[i] += slope * eta * error;
        else if (phi[i] > 0.0)
          weights[i] += slope * eta * error * (rule == LearningRule::PaperSign ? 1.0 : phi[i]);
    }
    return weights;
  }

  void expectWeightsNear(const std::vector<double>& actual, const std::vector<double>& expected) const
  {
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t i = 0; i < actual.size(); ++i)
      EXPECT_NEAR(actual[i], expected[i], 10.0 * EPS * std::max(std::abs(expected[i]), 1e-3)) << "weight " << i;
  }

  DesiredTrajectory trajectory;
  std::unique_ptr<Fmfnn> network;
  std::vector<double> measured;
  double slope = 0.5;
  double eta = 3e-7;
};

TEST_F(FmfnnTrainerTest, PaperSignAddsTheFullStepToEachRuleThatFiredForThePreviousArea)
{
  FmfnnTrainer paper = trainer(LearningRule::PaperSign);
  paper.beginTrial();
  for (double f3 : measured)
    paper.step(f3);
  expectWeightsNear(paper.network().weights(), expectedWeights(LearningRule::PaperSign, 1));
}

TEST_F(FmfnnTrainerTest, MembershipWeightedSharesTheStepByMembership)
{
  FmfnnTrainer weighted = trainer(LearningRule::MembershipWeighted);
  weighted.beginTrial();
  for (double f3 : measured)
    weighted.step(f3);
  expectWeightsNear(weighted.network().weights(), expectedWeights(LearningRule::MembershipWeighted, 1));
}

TEST_F(FmfnnTrainerTest, PrintedAddsTheFullStepToEveryWeightAtEverySample)
{
  // Eq. (11) as printed: every lambda_i, whichever rule fired, from the first sample on.
  FmfnnTrainer printed = trainer(LearningRule::Printed, 0);
  printed.beginTrial();
  for (double f3 : measured)
    printed.step(f3);
  expectWeightsNear(printed.network().weights(), expectedWeights(LearningRule::Printed, 0));
  double total_error = 0.0;
  for (std::size_t t = 0; t < measured.size(); ++t)
    total_error += trajectory.f3[t] - measured[t];
  for (std::size_t i = 0; i < network->size(); ++i)
    EXPECT_NEAR(printed.network().weights()[i] - network->weights()[i], slope * eta * total_error, 1e-15);
}

TEST_F(FmfnnTrainerTest, CreditDelayChargesTheErrorToTheAreaThatManySamplesBack)
{
  for (std::size_t delay : { 0u, 2u, 3u })
  {
    FmfnnTrainer delayed = trainer(LearningRule::MembershipWeighted, delay);
    delayed.beginTrial();
    for (double f3 : measured)
      delayed.step(f3);
    expectWeightsNear(delayed.network().weights(), expectedWeights(LearningRule::MembershipWeighted, delay));
  }
}

TEST_F(FmfnnTrainerTest, OnlyRulesThatFiredChange)
{
  FmfnnTrainer paper = trainer(LearningRule::PaperSign);
  paper.beginTrial();
  paper.step(measured[0]);
  paper.step(measured[1]);
  const std::vector<double> phi = network->table().memberships(measured[0]);
  for (std::size_t i = 0; i < phi.size(); ++i)
  {
    if (phi[i] == 0.0)
    {
      EXPECT_EQ(paper.network().weights()[i], network->weights()[i]) << "weight " << i;
    }
  }
}

TEST_F(FmfnnTrainerTest, AreaBelowReferenceRaisesTheStepAndAboveLowersIt)
{
  // Eq. (11) with sgn = +1: lagging behind the reference asks for a longer step.
  for (double offset : { -200.0, 200.0 })
  {
    FmfnnTrainer paper = trainer(LearningRule::PaperSign);
    paper.beginTrial();
    paper.step(trajectory.f3[0]);
    const double before = paper.network().step(trajectory.f3[0]);
    paper.step(trajectory.f3[1] + offset);
    const double after = paper.network().step(trajectory.f3[0]);
    if (offset < 0.0)
    {
      EXPECT_GT(after, before);
    }
    else
    {
      EXPECT_LT(after, before);
    }
  }
}

TEST_F(FmfnnTrainerTest, NothingIsLearntAcrossTrials)
{
  FmfnnTrainer paper = trainer(LearningRule::PaperSign);
  paper.beginTrial();
  paper.step(measured[0]);
  const std::vector<double> after_first = paper.network().weights();
  paper.beginTrial();
  const TrajectorySample first = paper.step(measured[0] + 500.0);
  EXPECT_EQ(paper.network().weights(), after_first);
  EXPECT_EQ(first.t, 0u);
  EXPECT_EQ(first.trial, 1u);
  EXPECT_EQ(paper.trialCount(), 2u);
}

TEST_F(FmfnnTrainerTest, RecordHoldsWhatEquationElevenNeeds)
{
  FmfnnTrainer paper = trainer(LearningRule::PaperSign);
  paper.beginTrial();
  TrajectorySample sample;
  for (std::size_t t = 0; t < trajectory.size() + 3; ++t)
    sample = paper.step(measured[std::min(t, measured.size() - 1)]);
  EXPECT_EQ(sample.trajectory_class, 3u);
  EXPECT_EQ(sample.t, trajectory.size() + 2);
  EXPECT_DOUBLE_EQ(sample.time_since_d, 0.16 * static_cast<double>(sample.t));
  EXPECT_EQ(sample.f3_reference, trajectory.f3.back());  // held after the end
  EXPECT_EQ(sample.delta_f3_at_d, trajectory.delta_f3_at_d);
  EXPECT_EQ(sample.commanded_dx3, paper.network().step(sample.f3));
}

TEST_F(FmfnnTrainerTest, ReplayOfRecordsGivesTheSameWeightsAndCommands)
{
  FmfnnTrainer online = trainer(LearningRule::MembershipWeighted, 2);
  std::vector<TrajectorySample> records;
  for (int trial = 0; trial < 3; ++trial)
  {
    online.beginTrial();
    for (double f3 : measured)
      records.push_back(online.step(f3 + 10.0 * trial));
  }
  FmfnnTrainer replayed = trainer(LearningRule::MembershipWeighted, 2);
  for (const TrajectorySample& record : records)
    EXPECT_EQ(replayed.replay(record), record);
  EXPECT_EQ(replayed.network(), online.network());
  EXPECT_EQ(replayed.trialCount(), 3u);
}

TEST_F(FmfnnTrainerTest, GapInRecordingSkipsOnlyTheUpdatesThatNeedTheMissingArea)
{
  FmfnnTrainer online = trainer(LearningRule::PaperSign);
  std::vector<TrajectorySample> records;
  online.beginTrial();
  for (double f3 : measured)
    records.push_back(online.step(f3));
  const std::size_t missing = 3;
  records.erase(records.begin() + static_cast<std::ptrdiff_t>(missing));

  FmfnnTrainer replayed = trainer(LearningRule::PaperSign);
  for (const TrajectorySample& record : records)
    replayed.replay(record);
  // The updates of samples `missing` (lost) and `missing + 1` (F3(t − 1) lost) are skipped.
  std::vector<double> expected = network->weights();
  for (std::size_t t = 1; t < measured.size(); ++t)
  {
    if (t == missing || t == missing + 1)
      continue;
    for (const fuzzy::Membership& m : network->activeMemberships(measured[t - 1]))
      if (m.weight > 0.0)
        expected[m.index] += slope * eta * (trajectory.f3[t] - measured[t]);
  }
  expectWeightsNear(replayed.network().weights(), expected);
}

TEST_F(FmfnnTrainerTest, BadRecordsAndParametersAreRejected)
{
  FmfnnTrainer paper = trainer(LearningRule::PaperSign);
  EXPECT_THROW(paper.step(measured[0]), std::logic_error);
  paper.beginTrial();
  EXPECT_THROW(paper.step(std::nan("")), std::invalid_argument);

  FmfnnTrainer replayed = trainer(LearningRule::PaperSign);
  TrajectorySample record;
  record.trajectory_class = 3;
  record.f3 = measured[0];
  record.f3_reference = trajectory.f3[0];
  record.t = 4;
  replayed.replay(record);
  EXPECT_THROW(replayed.replay(record), std::invalid_argument);  // same t again
  record.t = 2;
  EXPECT_THROW(replayed.replay(record), std::invalid_argument);  // back in time
  record.t = 5;
  record.trajectory_class = 2;
  EXPECT_THROW(replayed.replay(record), std::invalid_argument);
  record.trajectory_class = 3;
  record.f3_reference = INFINITY;
  EXPECT_THROW(replayed.replay(record), std::invalid_argument);

  LearningParameters parameters;
  parameters.eta = 0.0;
  EXPECT_THROW(FmfnnTrainer(*network, trajectory, 0, 0.16, parameters), std::invalid_argument);
  parameters = LearningParameters();
  parameters.credit_delay = LearningParameters::kMaxCreditDelay + 1;
  EXPECT_THROW(FmfnnTrainer(*network, trajectory, 0, 0.16, parameters), std::invalid_argument);
  EXPECT_THROW(FmfnnTrainer(*network, trajectory, 0, 0.0, LearningParameters()), std::invalid_argument);
  DesiredTrajectory bad = trajectory;
  bad.f3.resize(1);
  EXPECT_THROW(FmfnnTrainer(*network, bad, 0, 0.16, LearningParameters()), std::invalid_argument);
}

TEST_F(FmfnnTrainerTest, RuleNamesRoundTrip)
{
  for (LearningRule rule : { LearningRule::Printed, LearningRule::PaperSign, LearningRule::MembershipWeighted })
    EXPECT_EQ(parseLearningRule(toString(rule)), rule);
  EXPECT_THROW(parseLearningRule("gradient"), std::invalid_argument);
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
