#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
constexpr double EPS = 1e-12;  // [m], positions compared after the same arithmetic

// Synthetic plant of §3 and §5: the camera approaches along its optical axis, the robot follows
// its velocity command through 6.5/(s + 6.5) (Fig. 6), simulated at 1 ms; 160 ms visual samples;
// at most 11 mm per sample; a 4 cm square seen with a 750 px focal length.
constexpr double kSamplePeriod = 0.16;          // [s]
constexpr double kSimulationStep = 0.001;       // [s]
constexpr int kStepsPerSample = 160;            // kSamplePeriod / kSimulationStep
constexpr double kRobotPole = 6.5;              // [1/s]
constexpr double kMaxStep = 0.011;              // [m] per visual sample
constexpr double kAreaTimesDepthSquared = 750.0 * 750.0 * 0.04 * 0.04;  // F3 Z² [px² m²]
constexpr double kTargetDepth = 0.247;          // [m], T
constexpr double kStartDepth = 0.37;            // [m], L_1
constexpr double kLinearMoveAcceleration = 0.1; // [m/s²] of the robot's own linear move
constexpr int kSettlingSamples = 3;             // recorded after the move's command has ended
constexpr int kHoldSamples = 5;                 // of each trial after the desired trajectory ends
constexpr int kTrials = 30;                     // the paper: "within 30 trials"

class ApproachPlant
{
public:
  ApproachPlant(double depth, double speed) : depth_(depth), speed_(speed) {}

  double area() const { return kAreaTimesDepthSquared / (depth_ * depth_); }
  double distanceToTarget() const { return depth_ - kTargetDepth; }

  /// One visual sample with the velocity command of commanded(time) [m/s] at each 1 ms step.
  template <typename VelocityCommand>
  void runSample(VelocityCommand commanded)
  {
    const double decay = std::exp(-kRobotPole * kSimulationStep);
    for (int i = 0; i < kStepsPerSample; ++i)
    {
      const double command = commanded(i);
      speed_ = command + (speed_ - command) * decay;
      depth_ -= speed_ * kSimulationStep;
    }
  }

  /// One visual sample executing the approach step dx3 [m], saturated like the robot.
  void runStep(double dx3)
  {
    const double command = std::clamp(dx3, -kMaxStep, kMaxStep) / kSamplePeriod;
    runSample([command](int) { return command; });
  }

private:
  double depth_;
  double speed_;
};

// Recording of one linear move of the robot controller: a trapezoidal velocity profile (top
// speed 11 mm per sample) from rest at start_depth to rest at T, through the robot's lag.
struct LinearMove
{
  std::vector<double> f3;
  std::vector<double> distance_to_target;
  std::vector<ApproachPlant> states;
  double deceleration_time = 0.0;  // [s] at which the commanded speed starts to fall
};

LinearMove recordLinearMove(double start_depth)
{
  const double length = start_depth - kTargetDepth;
  double top_speed = kMaxStep / kSamplePeriod;
  double ramp_time = top_speed / kLinearMoveAcceleration;
  if (top_speed * ramp_time > length)
  {
    ramp_time = std::sqrt(length / kLinearMoveAcceleration);
    top_speed = kLinearMoveAcceleration * ramp_time;
  }
  const double cruise_time = (length - top_speed * ramp_time) / top_speed;
  const double end_time = 2.0 * ramp_time + cruise_time;
  auto profile = [&](double time) {
    if (time < ramp_time)
      return kLinearMoveAcceleration * time;
    if (time < ramp_time + cruise_time)
      return top_speed;
    return std::max(0.0, top_speed - kLinearMoveAcceleration * (time - ramp_time - cruise_time));
  };

  LinearMove move;
  move.deceleration_time = ramp_time + cruise_time;
  ApproachPlant plant(start_depth, 0.0);
  const int samples = static_cast<int>(std::ceil(end_time / kSamplePeriod)) + kSettlingSamples;
  for (int k = 0; k < samples; ++k)
  {
    move.f3.push_back(plant.area());
    move.distance_to_target.push_back(plant.distanceToTarget());
    move.states.push_back(plant);
    plant.runSample([&](int i) { return profile((k * kStepsPerSample + i + 0.5) * kSimulationStep); });
  }
  return move;
}

struct TrialResult
{
  double rms_error = 0.0;    // [px²] of F3^R(t) − F3(t) over the trial
  double final_error = 0.0;  // |F3 − F3^T| / F3^T at the last sample
};

// How a trial reaches D: exactly as the linear move did, or as the paper's controller does it,
// "with its maximum velocity unless F3 is larger than F3^D".
enum class Arrival
{
  AsTheLinearMove,
  AtMaximumSpeed,
};

// One approach from D with command(f3) giving the step for each visual sample.
template <typename Command>
TrialResult runApproach(const DesiredTrajectory& trajectory, const ApproachPlant& at_d, Arrival arrival,
                        Command command)
{
  ApproachPlant plant = at_d;
  if (arrival == Arrival::AtMaximumSpeed)
  {
    plant = ApproachPlant(kStartDepth, 0.0);
    while (plant.area() < trajectory.f3_at_d)
      plant.runStep(kMaxStep);
  }
  const std::size_t length = trajectory.size() + kHoldSamples;
  double squared = 0.0;
  double last = 0.0;
  for (std::size_t t = 0; t < length; ++t)
  {
    last = plant.area();
    squared += std::pow(trajectory.reference(t) - last, 2);
    plant.runStep(command(last));
  }
  return { std::sqrt(squared / static_cast<double>(length)),
           std::abs(last - trajectory.f3_at_t) / trajectory.f3_at_t };
}

// One learning trial: the trainer commands every step and learns online.
TrialResult runTrial(FmfnnTrainer* trainer, const ApproachPlant& at_d, Arrival arrival,
                     std::vector<TrajectorySample>* records = nullptr)
{
  trainer->beginTrial();
  return runApproach(trainer->trajectory(), at_d, arrival, [&](double f3) {
    const TrajectorySample sample = trainer->step(f3);
    if (records)
      records->push_back(sample);
    return sample.commanded_dx3;
  });
}

class ApproachTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    move = recordLinearMove(kStartDepth);
    index_of_d = findDecelerationStart(move.distance_to_target);
    trajectory = DesiredTrajectory::fromLinearMove(move.f3, move.distance_to_target, index_of_d);
  }

  FmfnnTrainer makeTrainer(const LearningParameters& parameters) const
  {
    return FmfnnTrainer(Fmfnn::initial(trajectory.f3_at_d, trajectory.f3_at_t, trajectory.approachStepAtD(),
                                       FmfnnLayout{}),
                        trajectory, 0, kSamplePeriod, parameters);
  }

  LinearMove move;
  std::size_t index_of_d = 0;
  DesiredTrajectory trajectory;
};

TEST_F(ApproachTest, DecelerationStartIsWhereTheMoveStopsCruising)
{
  const double t_d = static_cast<double>(index_of_d) * kSamplePeriod;
  EXPECT_LE(std::abs(t_d - move.deceleration_time), kSamplePeriod);
  // Steps shrink from D on: the robot decelerates.
  for (std::size_t k = index_of_d; k + 1 < move.distance_to_target.size(); ++k)
  {
    const double step = move.distance_to_target[k] - move.distance_to_target[k + 1];
    const double before = move.distance_to_target[k - 1] - move.distance_to_target[k];
    EXPECT_LT(step, before) << "sample " << k;
  }
}

TEST_F(ApproachTest, DesiredTrajectoryHoldsTheSamplesFromDWithAreaAtLeastFThreeD)
{
  ASSERT_GE(trajectory.size(), 4u);
  EXPECT_EQ(trajectory.f3_at_d, move.f3[index_of_d]);
  EXPECT_EQ(trajectory.delta_f3_at_d, move.f3[index_of_d] - move.f3[index_of_d - 1]);
  EXPECT_EQ(trajectory.size(), move.f3.size() - index_of_d);
  for (std::size_t t = 0; t < trajectory.size(); ++t)
  {
    EXPECT_GE(trajectory.f3[t], trajectory.f3_at_d);
    EXPECT_EQ(trajectory.f3[t], move.f3[index_of_d + t]);
    EXPECT_EQ(trajectory.distance_to_target[t], move.distance_to_target[index_of_d + t]);
  }
  EXPECT_EQ(trajectory.f3_at_t, trajectory.f3.back());
  // The recording ends with the camera (nearly) at rest at T.
  const double area_at_target = kAreaTimesDepthSquared / (kTargetDepth * kTargetDepth);
  EXPECT_NEAR(trajectory.f3_at_t, area_at_target, 0.005 * area_at_target);
  EXPECT_NO_THROW(trajectory.validate());
}

TEST_F(ApproachTest, LaterStartsReachDWithSmallerAreaChange)
{
  // Starts closer to T never reach top speed, so δF3 at D tells the trajectories apart.
  std::vector<DesiredTrajectory> trajectories;
  for (double start : { 0.28, 0.29, 0.31, kStartDepth })
  {
    const LinearMove other = recordLinearMove(start);
    trajectories.push_back(DesiredTrajectory::fromLinearMove(other.f3, other.distance_to_target,
                                                             findDecelerationStart(other.distance_to_target)));
  }
  for (std::size_t i = 1; i < trajectories.size(); ++i)
    EXPECT_LT(trajectories[i - 1].delta_f3_at_d, trajectories[i].delta_f3_at_d);
  const TrajectoryLibrary library(kSamplePeriod, trajectories);
  const ClassBracket between = library.bracket(0.5 * (trajectories[1].delta_f3_at_d + trajectories[2].delta_f3_at_d));
  EXPECT_EQ(between.lower, 1u);
  EXPECT_EQ(between.upper, 2u);
}

TEST_F(ApproachTest, InitialNetworkRoughlyFollowsButDoesNotMatch)
{
  const Fmfnn network =
      Fmfnn::initial(trajectory.f3_at_d, trajectory.f3_at_t, trajectory.approachStepAtD(), FmfnnLayout{});
  const TrialResult initial = runApproach(trajectory, move.states[index_of_d], Arrival::AsTheLinearMove,
                                          [&](double f3) { return network.step(f3); });
  std::cout << "initial network: RMS error " << initial.rms_error << " px², final error "
            << 100.0 * initial.final_error << " %\n";
  EXPECT_LT(initial.rms_error, 0.05 * trajectory.f3_at_t);
  EXPECT_GT(initial.rms_error, 0.005 * trajectory.f3_at_t);
  EXPECT_GT(initial.final_error, 0.01);  // settles beyond the set point (Eq. 3: "Large -> Small")
  EXPECT_LT(initial.final_error, 0.05);
}

struct LearningCase
{
  const char* name;
  LearningParameters parameters;
  Arrival arrival;
};

LearningParameters parametersOf(LearningRule rule, double eta, std::size_t credit_delay)
{
  LearningParameters parameters;
  parameters.rule = rule;
  parameters.eta = eta;
  parameters.credit_delay = credit_delay;
  return parameters;
}

class LearningConvergenceTest : public ApproachTest, public ::testing::WithParamInterface<LearningCase>
{
};

TEST_P(LearningConvergenceTest, LearningLowersTheErrorAndReachesOnePercentWithinThirtyTrials)
{
  FmfnnTrainer trainer = makeTrainer(GetParam().parameters);
  std::vector<TrialResult> results;
  for (int trial = 0; trial < kTrials; ++trial)
    results.push_back(runTrial(&trainer, move.states[index_of_d], GetParam().arrival));

  // Converged: the trial tracks the desired trajectory within 1 % of F3^T (RMS) and ends within
  // 1 % of it. Learning already acts during trial 1, so its final error may be below 1 % too.
  const auto first_trial = [&](auto&& converged) {
    for (int trial = 0; trial < kTrials; ++trial)
      if (converged(results[trial]))
        return trial + 1;
    return -1;
  };
  const int first_final = first_trial([](const TrialResult& r) { return r.final_error < 0.01; });
  const int first_tracking = first_trial([&](const TrialResult& r) {
    return r.final_error < 0.01 && r.rms_error < 0.01 * trajectory.f3_at_t;
  });
  const int first_half_percent = first_trial([&](const TrialResult& r) {
    return r.final_error < 0.005 && r.rms_error < 0.005 * trajectory.f3_at_t;
  });
  RecordProperty("first_trial_final_error_below_1_percent", first_final);
  RecordProperty("first_trial_tracking_within_1_percent", first_tracking);
  RecordProperty("first_trial_tracking_within_half_percent", first_half_percent);
  RecordProperty("rms_error_first_trial_px2", std::to_string(results.front().rms_error));
  RecordProperty("rms_error_last_trial_px2", std::to_string(results.back().rms_error));
  std::cout << GetParam().name << ": trials to final error < 1 %: " << first_final
            << ", to tracking within 1 %: " << first_tracking << ", within 0.5 %: " << first_half_percent
            << "; RMS error " << results.front().rms_error << " px² (trial 1) -> " << results.back().rms_error
            << " px² (trial " << kTrials << "), final error " << 100.0 * results.back().final_error << " %\n";

  EXPECT_GT(first_tracking, 0);
  EXPECT_LT(results.back().final_error, 0.01);
  EXPECT_LT(results.back().rms_error, 0.5 * results.front().rms_error);
  // Lower over trials, not only at the end: the last third beats the first third throughout.
  const double first_third_best =
      std::min_element(results.begin(), results.begin() + kTrials / 3, [](const TrialResult& a, const TrialResult& b) {
        return a.rms_error < b.rms_error;
      })->rms_error;
  for (int trial = 2 * kTrials / 3; trial < kTrials; ++trial)
    EXPECT_LT(results[trial].rms_error, first_third_best) << "trial " << trial + 1;
}

INSTANTIATE_TEST_SUITE_P(
    Rules, LearningConvergenceTest,
    ::testing::Values(
        LearningCase{ "PaperSign", parametersOf(LearningRule::PaperSign, 5e-7, 1), Arrival::AsTheLinearMove },
        LearningCase{ "MembershipWeightedLagCredit", parametersOf(LearningRule::MembershipWeighted, 2e-6, 2),
                      Arrival::AsTheLinearMove },
        LearningCase{ "PaperSignArrivingAtMaximumSpeed", parametersOf(LearningRule::PaperSign, 5e-7, 1),
                      Arrival::AtMaximumSpeed },
        LearningCase{ "MembershipWeightedLagCreditArrivingAtMaximumSpeed",
                      parametersOf(LearningRule::MembershipWeighted, 2e-6, 2), Arrival::AtMaximumSpeed }),
    [](const ::testing::TestParamInfo<LearningCase>& info) { return std::string(info.param.name); });

TEST_F(ApproachTest, LagCreditedVariantTracksBetterThanThePaperRule)
{
  FmfnnTrainer paper = makeTrainer(parametersOf(LearningRule::PaperSign, 5e-7, 1));
  FmfnnTrainer variant = makeTrainer(parametersOf(LearningRule::MembershipWeighted, 2e-6, 2));
  TrialResult paper_result;
  TrialResult variant_result;
  for (int trial = 0; trial < kTrials; ++trial)
  {
    paper_result = runTrial(&paper, move.states[index_of_d], Arrival::AsTheLinearMove);
    variant_result = runTrial(&variant, move.states[index_of_d], Arrival::AsTheLinearMove);
  }
  EXPECT_LT(variant_result.rms_error, 0.5 * paper_result.rms_error);
}

TEST_F(ApproachTest, ReplayOfAClosedLoopRecordingGivesBitIdenticalWeights)
{
  for (const LearningParameters& parameters : { parametersOf(LearningRule::PaperSign, 5e-7, 1),
                                                parametersOf(LearningRule::MembershipWeighted, 2e-6, 2) })
  {
    FmfnnTrainer online = makeTrainer(parameters);
    std::vector<TrajectorySample> records;
    for (int trial = 0; trial < 10; ++trial)
      runTrial(&online, move.states[index_of_d], Arrival::AtMaximumSpeed, &records);

    FmfnnTrainer replayed = makeTrainer(parameters);
    for (const TrajectorySample& record : records)
    {
      const TrajectorySample again = replayed.replay(record);
      ASSERT_EQ(again.commanded_dx3, record.commanded_dx3) << "trial " << record.trial << " t " << record.t;
    }
    EXPECT_EQ(replayed.network().weights(), online.network().weights());
    EXPECT_EQ(replayed.network(), online.network());
    EXPECT_NE(online.network().weights(), makeTrainer(parameters).network().weights());
  }
}

TEST_F(ApproachTest, PlantFollowsTheCommandedStepThroughItsLag)
{
  // A constant command settles to its own step per sample: the plant is a unit-gain lag.
  ApproachPlant plant(kStartDepth, 0.0);
  double before = plant.distanceToTarget();
  double step = 0.0;
  for (int k = 0; k < 20; ++k)
  {
    plant.runStep(0.005);
    step = before - plant.distanceToTarget();
    before = plant.distanceToTarget();
  }
  EXPECT_NEAR(step, 0.005, 1e-6);
  ApproachPlant saturated(kStartDepth, 0.0);
  for (int k = 0; k < 20; ++k)
    saturated.runStep(1.0);
  ApproachPlant at_limit(kStartDepth, 0.0);
  for (int k = 0; k < 20; ++k)
    at_limit.runStep(kMaxStep);
  EXPECT_NEAR(saturated.distanceToTarget(), at_limit.distanceToTarget(), EPS);
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
