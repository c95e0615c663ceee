// learning::OnlineLearning: the learning trials a running servo makes, one after the other.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"
#include "fuzzy_visual_servo/learning/online_learning.h"
#include "../support/synthetic_approach.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
using test_support::areaAt;
using test_support::kSamplePeriod;
using test_support::kTargetDepth;
using test_support::makeTrajectory;

constexpr double EPS = 0.0;  // the same arithmetic: the same weights

TrajectoryLibrary library()
{
  return TrajectoryLibrary(kSamplePeriod, { makeTrajectory(0.008, 9), makeTrajectory(0.011, 10) });
}

LearningParameters parameters()
{
  LearningParameters p;
  p.eta = 1e-6;
  p.credit_delay = 2;
  return p;
}

/// A lagging 1-D approach from D of class c: 60 % of a step in its sample, the rest in the next.
struct Plant
{
  explicit Plant(const DesiredTrajectory& t) : depth(kTargetDepth + t.distance_to_target[0]) {}
  double f3() const { return areaAt(depth); }
  void execute(double dx3)
  {
    depth -= pending + 0.6 * dx3;
    pending = 0.4 * dx3;
  }
  double depth;
  double pending = 0.0;
};

/// Runs one trial of OnlineLearning on the plant; returns the samples it took, and the trial
/// number its records carry in *number.
std::size_t runTrial(OnlineLearning* learning, const DesiredTrajectory& start, double delta_f3_at_d,
                     std::size_t* number = nullptr)
{
  learning->beginTrial();
  Plant plant(start);
  std::size_t samples = 0;
  while (learning->inTrial())
  {
    const TrajectorySample record = learning->step(plant.f3(), delta_f3_at_d);
    plant.execute(record.commanded_dx3);
    if (number)
      *number = record.trial;
    ++samples;
  }
  return samples;
}

TEST(OnlineLearning, TrialsLearnWhatOneTrainerRunningTheSameTrialsLearns)
{
  const TrajectoryLibrary lib = library();
  const FmfnnSet initial = initialFmfnnSet(lib, FmfnnLayout{}, 1.0);
  OnlineLearning::Options options;
  options.trajectory_class = 1;
  options.parameters = parameters();
  OnlineLearning learning(lib, initial, options);

  FmfnnTrainer trainer(initial.network(1), lib.trajectory(1), 1, kSamplePeriod, parameters());
  const std::size_t length = lib.trajectory(1).size() + options.hold_samples;
  for (std::size_t trial = 0; trial < 3; ++trial)
  {
    std::size_t number = 99;
    EXPECT_EQ(runTrial(&learning, lib.trajectory(1), 0.0, &number), length) << "trial " << trial;
    EXPECT_EQ(number, trial) << "records numbered as one trainer numbers its trials";
    trainer.beginTrial();
    Plant plant(lib.trajectory(1));
    for (std::size_t t = 0; t < length; ++t)
      plant.execute(trainer.step(plant.f3()).commanded_dx3);
  }
  EXPECT_EQ(learning.completedTrials(), 3u);
  const std::vector<double>& online = learning.networks().network(1).weights();
  const std::vector<double>& reference = trainer.network().weights();
  ASSERT_EQ(online.size(), reference.size());
  for (std::size_t j = 0; j < online.size(); ++j)
    EXPECT_NEAR(online[j], reference[j], EPS) << "rule " << j;
  EXPECT_NE(learning.networks().network(1), initial.network(1)) << "three trials taught nothing";
  EXPECT_EQ(learning.networks().network(0), initial.network(0)) << "a class no trial trained changed";
}

TEST(OnlineLearning, WithoutAFixedClassTheTrialTrainsTheClassNearestDeltaF3AtD)
{
  const TrajectoryLibrary lib = library();
  const FmfnnSet initial = initialFmfnnSet(lib, FmfnnLayout{}, 1.0);
  OnlineLearning::Options options;
  options.parameters = parameters();
  EXPECT_FALSE(OnlineLearning(lib, initial, options).trajectoryClass());
  const std::vector<double>& keys = lib.deltaF3Keys();
  for (std::size_t c = 0; c < 2; ++c)
  {
    OnlineLearning learning(lib, initial, options);
    // A quarter of the way from the own key toward the other: nearest to class c.
    const double delta = keys[c] + 0.25 * (keys[1 - c] - keys[c]);
    runTrial(&learning, lib.trajectory(c), delta);
    EXPECT_NE(learning.networks().network(c), initial.network(c)) << "class " << c;
    EXPECT_EQ(learning.networks().network(1 - c), initial.network(1 - c)) << "class " << c;
  }
}

TEST(OnlineLearning, AFixedClassIsTheClassEveryTrialTrains)
{
  const TrajectoryLibrary lib = library();
  OnlineLearning::Options options;
  options.parameters = parameters();
  for (int c = 0; c < 2; ++c)
  {
    options.trajectory_class = c;
    const OnlineLearning learning(lib, initialFmfnnSet(lib, FmfnnLayout{}, 1.0), options);
    ASSERT_TRUE(learning.trajectoryClass());
    EXPECT_EQ(*learning.trajectoryClass(), std::size_t(c));
  }
}

TEST(OnlineLearning, AnAbortedOrRestartedTrialTeachesNothing)
{
  const TrajectoryLibrary lib = library();
  const FmfnnSet initial = initialFmfnnSet(lib, FmfnnLayout{}, 1.0);
  OnlineLearning::Options options;
  options.trajectory_class = 0;
  options.parameters = parameters();
  OnlineLearning learning(lib, initial, options);
  Plant plant(lib.trajectory(0));
  learning.beginTrial();
  for (int t = 0; t < 5; ++t)
    plant.execute(learning.step(plant.f3(), 0.0).commanded_dx3);
  learning.abortTrial();
  EXPECT_FALSE(learning.inTrial());
  learning.beginTrial();
  for (int t = 0; t < 5; ++t)
    plant.execute(learning.step(plant.f3(), 0.0).commanded_dx3);
  learning.beginTrial();  // restarted: the unfinished one is dropped
  EXPECT_EQ(learning.networks(), initial);
  EXPECT_EQ(learning.completedTrials(), 0u);
}

TEST(OnlineLearning, RefusesWhatCannotBeLearnt)
{
  const TrajectoryLibrary lib = library();
  const FmfnnSet initial = initialFmfnnSet(lib, FmfnnLayout{}, 1.0);
  OnlineLearning::Options options;
  options.parameters = parameters();
  options.trajectory_class = 2;
  EXPECT_THROW(OnlineLearning(lib, initial, options), std::invalid_argument);
  options.trajectory_class = -2;
  EXPECT_THROW(OnlineLearning(lib, initial, options), std::invalid_argument);
  options.trajectory_class = -1;
  options.parameters.eta = -1.0;
  EXPECT_THROW(OnlineLearning(lib, initial, options), std::invalid_argument);
  options.parameters = parameters();
  const FmfnnSet one({ lib.deltaF3Keys()[0] }, { initial.network(0) });
  EXPECT_THROW(OnlineLearning(lib, one, options), std::invalid_argument);
  OnlineLearning learning(lib, initial, options);
  EXPECT_THROW(learning.step(areaAt(0.3), 0.0), std::logic_error);
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
