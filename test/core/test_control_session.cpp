// control::ServoSession: trials counted, D->T records, learning trials as a mode that ends by
// itself and learns what OnlineLearning learns, evaluation runs that learn nothing, and the
// provenance of what was learnt.
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "fuzzy_visual_servo/control/servo_session.h"
#include "../support/synthetic_approach.h"

namespace fuzzy_visual_servo
{
namespace control
{
namespace
{
using test_support::areaAt;
using test_support::kSamplePeriod;
using test_support::kTargetDepth;
using test_support::makeTrajectory;
using test_support::view;

learning::TrajectoryLibrary library()
{
  return learning::TrajectoryLibrary(kSamplePeriod, { makeTrajectory(0.008, 9), makeTrajectory(0.011, 10) });
}

std::shared_ptr<const ServoTables> tables()
{
  const learning::TrajectoryLibrary l = library();
  return makeServoTables(learning::initialFmfnnSet(l, learning::FmfnnLayout()), l, test_support::rangeTable());
}

ServoParameters parameters()
{
  ServoParameters p;
  p.law = ControlLaw::Paper;
  p.f3_at_d = library().fullSpeedF3AtD();
  p.sample_period = kSamplePeriod;
  return p;
}

learning::OnlineLearning::Options learningOptions(int trajectory_class)
{
  learning::OnlineLearning::Options o;
  o.trajectory_class = trajectory_class;
  o.parameters.eta = 1e-6;
  o.parameters.credit_delay = 1;
  o.hold_samples = 4;
  return o;
}

/// A camera on the axis of the square that executes each command at once.
struct Plant
{
  double depth = kTargetDepth + 0.06;
  double time = 0.0;

  template <class Session>
  SessionSample step(Session& session)
  {
    const auto [f, e] = view(depth, 0.0, 0.0);
    time += kSamplePeriod;
    const SessionSample out = session.update(f, e, time);
    depth -= out.command.increment.translation.z();
    return out;
  }
};

TEST(ServoSession, ServosAreCountedAndTheirDToTRecordsCarryTheTrial)
{
  ServoSession session(tables(), parameters());
  EXPECT_EQ(session.trial(), 0u);
  EXPECT_EQ(session.start(), "trial 1");
  Plant plant;
  std::size_t records = 0;
  for (int i = 0; i < 40; ++i)
  {
    const SessionSample out = plant.step(session);
    EXPECT_EQ(out.trial, 1u);
    EXPECT_FALSE(out.trial_ended);
    if (out.trajectory_sample)
    {
      ++records;
      EXPECT_EQ(out.command.status.phase, ServoPhase::DToT);
      EXPECT_EQ(out.trajectory_sample->trial, 1u);
      EXPECT_EQ(out.trajectory_sample->f3_reference, out.f3_reference);
      EXPECT_GT(out.f3_reference, 0.0);
    }
  }
  EXPECT_GT(records, 3u);
  EXPECT_EQ(session.stop(), "stopped in trial 1");
  EXPECT_EQ(session.start(), "trial 2");
  EXPECT_EQ(session.learning(), nullptr);
  EXPECT_THROW(session.learnedTables("2026-01-01"), std::logic_error);
  EXPECT_THROW(session.startEvaluation(), std::logic_error);
}

TEST(ServoSession, ALearningTrialEndsByItselfAndLearnsWhatOnlineLearningLearns)
{
  const std::shared_ptr<const ServoTables> t = tables();
  ServoSession session(t, parameters(), learningOptions(1));
  learning::OnlineLearning reference(t->trajectories.library, t->fmfnn.set, learningOptions(1));
  EXPECT_EQ(session.start(), "learning trial 1");
  reference.beginTrial();
  // A trial of a fixed class runs as experiment train runs it.
  EXPECT_EQ(session.controller().parameters().f3_at_d, t->trajectories.library.trajectory(1).f3_at_d);
  Plant plant;
  std::size_t ended = 0, samples = 0;
  for (int i = 0; i < 200 && session.controller().phase() != ServoPhase::Idle; ++i)
  {
    const auto [f, e] = view(plant.depth, 0.0, 0.0);
    const SessionSample out = plant.step(session);
    ended += out.trial_ended ? 1 : 0;
    if (!out.trajectory_sample)
      continue;
    // The session's record is the trainer's, for the area measured, with the session's trial.
    learning::TrajectorySample expected = reference.step(f.f3, out.command.status.delta_f3);
    expected.trial = 1;
    EXPECT_EQ(*out.trajectory_sample, expected) << "sample " << samples;
    EXPECT_EQ(out.command.status.approach_step, expected.commanded_dx3);
    ++samples;
  }
  EXPECT_EQ(ended, 1u);
  EXPECT_EQ(samples, reference.trialLength(1));
  EXPECT_FALSE(reference.inTrial());
  EXPECT_EQ(session.controller().phase(), ServoPhase::Idle);
  ASSERT_NE(session.learning(), nullptr);
  EXPECT_EQ(session.learning()->completedTrials(), 1u);
  EXPECT_EQ(session.learning()->networks(), reference.networks());
  EXPECT_NE(session.learning()->networks().network(1), t->fmfnn.set.network(1));
  EXPECT_EQ(session.learning()->networks().network(0), t->fmfnn.set.network(0));

  const learning::FmfnnSetFile file = session.learnedTables("2026-12-16");
  EXPECT_EQ(file.set, reference.networks());
  EXPECT_EQ(file.provenance.date, "2026-12-16");
  EXPECT_EQ(file.provenance.parameters.at("learning_trials"), "1");
  EXPECT_EQ(file.provenance.parameters.at("credit_delay"), "1");
  EXPECT_EQ(file.provenance.parameters.at("learning_rule"), "paper_sign");
}

TEST(ServoSession, AnEvaluationRunLearnsNothingAndChangesOneStepWhenAsked)
{
  const std::shared_ptr<const ServoTables> t = tables();
  const learning::Fmfnn network = t->fmfnn.set.network(0);
  for (double change : { 0.0, 0.002 })
  {
    ServoSession session(t, parameters(), learningOptions(0));
    EXPECT_EQ(session.startEvaluation({ 2, change }), "evaluation trial 1");
    Plant plant;
    std::size_t samples = 0;
    bool ended = false;
    for (int i = 0; i < 200 && !ended; ++i)
    {
      const SessionSample out = plant.step(session);
      ended = out.trial_ended;
      if (!out.trajectory_sample)
        continue;
      const double step = network.step(out.trajectory_sample->f3) + (samples == 2 ? change : 0.0);
      EXPECT_EQ(out.trajectory_sample->commanded_dx3, step) << "sample " << samples;
      ++samples;
    }
    EXPECT_TRUE(ended);
    EXPECT_EQ(session.learning()->completedTrials(), 0u);
    EXPECT_EQ(session.learning()->networks(), t->fmfnn.set);
  }
}

TEST(ServoSession, AServoUnderWayKeepsWhatItsStartGaveIt)
{
  ServoSession session(tables(), parameters());
  session.start();
  ServoParameters p = parameters();
  p.f3_at_d *= 1.1;
  p.kp = 0.5;
  session.setParameters(p);
  EXPECT_EQ(session.controller().parameters().f3_at_d, parameters().f3_at_d);
  EXPECT_EQ(session.controller().parameters().kp, 0.5);
  EXPECT_EQ(session.parameters().f3_at_d, p.f3_at_d);
  session.start();
  EXPECT_EQ(session.controller().parameters().f3_at_d, p.f3_at_d);
  // Nothing changes when the parameters are refused.
  ServoParameters bad = p;
  bad.kp = 2.0;
  EXPECT_THROW(session.setParameters(bad), std::invalid_argument);
  EXPECT_EQ(session.parameters().kp, 0.5);
}

TEST(ServoSession, TablesThatDoNotBelongTogetherAreRefusedNamingBoth)
{
  const learning::TrajectoryLibrary l = library();
  const learning::TrajectoryLibrary one(kSamplePeriod, { l.trajectory(0) });
  try
  {
    makeServoTables(learning::initialFmfnnSet(l, learning::FmfnnLayout()), one, test_support::rangeTable());
    ADD_FAILURE() << "two networks for one class were accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("do not belong together"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace control
}  // namespace fuzzy_visual_servo
