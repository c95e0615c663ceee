// The two-phase control law on synthetic estimates: phases, limits, a lost target, arrival.
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "fuzzy_visual_servo/common/camera_increment.h"
#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/control/rest_views.h"
#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/control/trajectory_sample_recorder.h"
#include "../support/synthetic_approach.h"

namespace fvs = fuzzy_visual_servo;
using fvs::control::ServoController;
using fvs::control::ServoPhase;
using fvs::control::ControlLaw;
using fvs::control::ServoParameters;
using fvs::CameraIncrement;

namespace
{
constexpr double kArea = fvs::test_support::kAreaTimesDepthSquared;  // F3 * Z^2 of the 4 cm square [px^2 m^2]
constexpr double kTarget = fvs::test_support::kTargetDepth;
using fvs::test_support::rangeTable;
using fvs::test_support::view;

fvs::learning::FmfnnSet networks()
{
  const double f3_d = kArea / (0.267 * 0.267), f3_t = kArea / (kTarget * kTarget);
  return fvs::learning::FmfnnSet({ 500.0 }, { fvs::learning::Fmfnn::initial(f3_d, f3_t, 0.011, {}) });
}

/// Feeds the same image until ARRIVED, at most 20 times; the phase reached.
ServoPhase updateUntilArrived(ServoController& c, const fvs::features::QuadFeatures& f,
                              const fvs::estimation::FuzzyEstimate& e)
{
  ServoPhase phase = c.phase();
  for (int i = 0; i < 20 && phase != ServoPhase::Arrived; ++i)
    phase = c.update(f, e).status.phase;
  return phase;
}

class ControlTest : public ::testing::Test
{
protected:
  fvs::control::ServoParameters parameters()
  {
    fvs::control::ServoParameters p;
    p.f3_at_d = kArea / (0.267 * 0.267);
    return p;
  }
  ServoController controller_{ networks(), rangeTable(), parameters() };
};

TEST_F(ControlTest, IdleUntilStartedAndPhasesFollowTheArea)
{
  auto [far_f, far_e] = view(0.35, 0.0, 0.0);
  EXPECT_EQ(controller_.update(far_f, far_e).increment.translation.norm(), 0.0);
  EXPECT_EQ(controller_.phase(), ServoPhase::Idle);
  controller_.start();
  const auto a_to_d = controller_.update(far_f, far_e);
  EXPECT_EQ(a_to_d.status.phase, ServoPhase::AToD);
  // Along the line of sight at full speed (Fig. 1, A -> D).
  EXPECT_NEAR(a_to_d.increment.translation.z(), 0.011, 1e-12);
  auto [near_f, near_e] = view(0.26, 0.0, 0.0);
  EXPECT_EQ(controller_.update(near_f, near_e).status.phase, ServoPhase::DToT);
}

TEST_F(ControlTest, CommandsStayWithinTheRobotsLimits)
{
  std::mt19937 rng(5);
  const auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  controller_.start();
  for (int i = 0; i < 500; ++i)
  {
    auto [f, e] = view(u(0.2, 0.4), u(-0.5, 0.5), u(-0.4, 0.4));
    e.g_alpha = u(-0.2, 0.2);
    e.gamma = u(-0.3, 0.3);
    const auto c = controller_.update(f, e).increment;
    EXPECT_LE(c.translation.cwiseAbs().maxCoeff(), 0.011 + 1e-15);
    EXPECT_LE(std::abs(c.rotation.y()), controller_.parameters().max_rotation + 1e-15);
    // Pitch and roll cannot be executed by the SCARA: never commanded.
    EXPECT_EQ(c.rotation.x(), 0.0);
    EXPECT_EQ(c.rotation.z(), 0.0);
  }
}

TEST_F(ControlTest, LostTargetStopsAndResumesThePhaseItLeft)
{
  // The predictive law's first command on losing the square takes back what its robot model
  // still has under way, so the camera stops within the sample the command delay gives it; the
  // paper's law has no such model and commands nothing. Both command nothing more while lost.
  for (const ControlLaw law : { ControlLaw::Predictive, ControlLaw::Paper })
  {
    ServoParameters p = controller_.parameters();
    p.law = law;
    controller_.setParameters(p);
    controller_.start();
    auto [f, e] = view(0.26, 0.05, 0.02);
    const CameraIncrement moving = controller_.update(f, e).increment;
    ASSERT_EQ(controller_.phase(), ServoPhase::DToT);
    ASSERT_GT(moving.translation.norm(), 1e-4);
    fvs::features::QuadFeatures lost;
    lost.reason = "cut_by_border";
    for (int i = 0; i < 3; ++i)
    {
      const auto c = controller_.update(lost, fvs::estimation::FuzzyEstimate());
      EXPECT_EQ(c.status.phase, ServoPhase::Lost);
      if (i == 0 && law == ControlLaw::Predictive)
      {
        // Against the motion, no longer than it (the lag has executed part of it by then).
        EXPECT_LT(c.increment.translation.dot(moving.translation), 0.0);
        EXPECT_LT(c.increment.translation.norm(), moving.translation.norm());
        continue;
      }
      EXPECT_EQ(c.increment.translation.norm(), 0.0) << fvs::control::toString(law) << ", lost image " << i;
      EXPECT_EQ(c.increment.rotation.norm(), 0.0) << fvs::control::toString(law) << ", lost image " << i;
    }
    EXPECT_EQ(controller_.update(f, e).status.phase, ServoPhase::DToT);
  }
}

TEST_F(ControlTest, GazeTurnsTowardTheSquareAtMostOneStepPerSample)
{
  controller_.start();
  // Far off to the right: turn in place first (Eq. 14 with g_beta_m), positive = to the right.
  auto [f, e] = view(0.35, 0.3, 0.0);
  const auto c = controller_.update(f, e).increment;
  EXPECT_EQ(c.translation.norm(), 0.0);
  EXPECT_DOUBLE_EQ(c.rotation.y(), controller_.parameters().max_rotation);
}

TEST_F(ControlTest, AtTheTargetItArrivesAndStops)
{
  controller_.start();
  auto [f, e] = view(kTarget, 0.0, 0.0);
  EXPECT_EQ(updateUntilArrived(controller_, f, e), ServoPhase::Arrived);
  EXPECT_EQ(controller_.update(f, e).increment.translation.norm(), 0.0);
}

TEST_F(ControlTest, TheStepIsTheNetworksAloneWithNoCapAtT)
{
  // 2 mm before T in D->T: both laws command what the network gives for the area, which for a
  // network that knows nothing (every weight 11 mm) is 11 mm, far past T. Only the networks can
  // stop the camera at T (issue 11: a cap at the distance left made them irrelevant).
  for (const fvs::control::ControlLaw law : { fvs::control::ControlLaw::Paper, fvs::control::ControlLaw::Predictive })
  {
    fvs::control::ServoParameters p = parameters();
    p.law = law;
    ServoController constant(fvs::learning::constantFmfnnSet(networks(), 0.011), rangeTable(), p);
    ServoController learnt(networks(), rangeTable(), p);
    p.credit_learnt_motion = false;
    ServoController uncredited(networks(), rangeTable(), p);
    auto [f, e] = view(kTarget + 0.002, 0.0, 0.0);
    constant.start();
    learnt.start();
    uncredited.start();
    // At rest within 3 mm of T the predictive law takes a second image before it acts (its
    // images at rest, AtRestNearTTheServoDecidesOnTheMeanOfItsImagesAtRest); the paper's acts.
    const bool holds = law == fvs::control::ControlLaw::Predictive;
    if (holds)
    {
      for (ServoController* held : { &constant, &learnt, &uncredited })
        EXPECT_EQ(held->update(f, e).increment.translation.norm(), 0.0);
    }
    const auto c = constant.update(f, e);
    EXPECT_EQ(c.status.phase, ServoPhase::DToT);
    EXPECT_NEAR(c.increment.translation.z(), 0.011, 1e-12) << fvs::control::toString(law);
    // At rest the predictive law adds the motion the networks' plant had under way 2 mm before
    // T (for these untrained networks, which overshoot on their plant, more than 2 mm); the
    // paper's law, and the predictive law without that credit, command the network's step.
    const double step = learnt.update(f, e).increment.translation.z();
    if (law == fvs::control::ControlLaw::Paper)
      EXPECT_NEAR(step, networks().step(f.f3, 0.0), 1e-9);
    else
      EXPECT_GT(step, networks().step(f.f3, 0.0) + 1e-3);
    EXPECT_NEAR(uncredited.update(f, e).increment.translation.z(), networks().step(f.f3, 0.0), 1e-9)
        << fvs::control::toString(law);
  }
}

TEST_F(ControlTest, AnArrivalTheImagesContradictIsTakenBack)
{
  // The predictive law's ARRIVED holds while the mean of the last three images since it is
  // within 1.5 times the tolerances: one image off T is noise; images that stay off mean the camera moved
  // on (a robot slower than the model): D->T again, and it commands a motion. The paper's law
  // keeps the paper's arrival.
  for (const fvs::control::ControlLaw law : { fvs::control::ControlLaw::Paper, fvs::control::ControlLaw::Predictive })
  {
    SCOPED_TRACE(fvs::control::toString(law));
    fvs::control::ServoParameters p = parameters();
    p.law = law;
    ServoController c(networks(), rangeTable(), p);
    c.start();
    auto [at_f, at_e] = view(kTarget, 0.0, 0.0);
    ASSERT_EQ(updateUntilArrived(c, at_f, at_e), ServoPhase::Arrived);
    auto [off_f, off_e] = view(kTarget + 0.0009, 0.0, 0.0);  // three times the 0.3 mm tolerance
    EXPECT_EQ(c.update(off_f, off_e).status.phase, ServoPhase::Arrived) << "one image off";
    EXPECT_EQ(c.update(at_f, at_e).status.phase, ServoPhase::Arrived) << "back within";
    EXPECT_EQ(c.update(at_f, at_e).status.phase, ServoPhase::Arrived) << "a mean of 0.3 mm over three";
    EXPECT_EQ(c.update(at_f, at_e).status.phase, ServoPhase::Arrived) << "at T over three";
    // (the mean of the images at rest, two of seven off, 0.26 mm, plus its standard error,
    // 0.17 mm, within 1.5 times the tolerance still)
    EXPECT_EQ(c.update(off_f, off_e).status.phase, ServoPhase::Arrived) << "a mean of 0.3 mm over three";
    const auto last = c.update(off_f, off_e);
    if (law == fvs::control::ControlLaw::Paper)
    {
      EXPECT_EQ(last.status.phase, ServoPhase::Arrived);
      EXPECT_EQ(last.increment.translation.norm(), 0.0);
    }
    else
    {
      EXPECT_EQ(last.status.phase, ServoPhase::DToT) << "a mean of 0.6 mm over three";
      // At rest, it takes images until their mean shows T beyond the tolerance (here about
      // half of them 0.9 mm off), then corrects toward T.
      double toward = last.increment.translation.z();
      for (int i = 0; i < 40 && toward == 0.0; ++i)
        toward = c.update(off_f, off_e).increment.translation.z();
      EXPECT_GT(toward, 0.0);
    }
  }
}

TEST(RestViews, TheMeanAndItsStandardErrorOfGeneratedViews)
{
  // Views of one pose with seeded noise: the mean is within a few standard errors of the pose,
  // the error falls as 1/sqrt(n), the bound is |mean| + error, and the capacity keeps the last.
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 3e-4);
  const Eigen::Vector3d truth(4e-4, -2e-4, 1e-4);
  const auto viewsOf = [&](std::size_t n) {
    fvs::control::RestViews views(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      fvs::estimation::FuzzyEstimate e;
      e.valid = true;
      e.beta = 0.01 + noise(random) * 10.0;
      e.z = 0.25;
      views.add(e, truth + Eigen::Vector3d(noise(random), noise(random), noise(random)));
    }
    return views;
  };
  const fvs::control::RestViews few = viewsOf(4), many = viewsOf(400);
  EXPECT_LT((many.meanTarget() - truth).norm(), 4.0 * many.targetError());
  // sqrt(3) * 3e-4 / sqrt(n), within 20 % for the many
  EXPECT_NEAR(many.targetError(), std::sqrt(3.0) * 3e-4 / 20.0, 0.2 * std::sqrt(3.0) * 3e-4 / 20.0);
  EXPECT_GT(few.targetError(), 3.0 * many.targetError());
  const fvs::control::RestViews::Bound b = many.bound(1.0);
  EXPECT_NEAR(b.distance, many.meanTarget().norm() + many.targetError(), 1e-15);
  EXPECT_GT(b.angles.beta, std::abs(many.meanEstimate().beta));
  EXPECT_NEAR(many.bound(-1.0).distance, many.meanTarget().norm() - many.targetError(), 1e-15);
  EXPECT_LT(many.bound(-1.0).angles.beta, std::abs(many.meanEstimate().beta));
  EXPECT_NEAR(many.meanEstimate().beta, 0.01, 4.0 * 3e-3 / 20.0);
  EXPECT_NEAR(many.meanEstimate().z, 0.25, 1e-12);

  // One view: itself, no error; identical views: no error.
  fvs::control::RestViews two(2);
  fvs::estimation::FuzzyEstimate e;
  e.beta = -0.02;
  two.add(e, truth);
  EXPECT_EQ(two.targetError(), 0.0);
  EXPECT_EQ(two.bound(1.0).distance, truth.norm());
  EXPECT_EQ(two.bound(1.0).angles.beta, 0.02);
  EXPECT_EQ(two.bound(-1.0).angles.beta, 0.02);
  two.add(e, truth);
  EXPECT_EQ(two.targetError(), 0.0);
  // The capacity: a third view pushes out the first.
  two.add(e, -truth);
  EXPECT_EQ(two.size(), 2u);
  EXPECT_NEAR(two.meanTarget().norm(), 0.0, 1e-18);
  EXPECT_THROW(fvs::control::RestViews(0), std::invalid_argument);
  EXPECT_THROW(fvs::control::RestViews(3).meanEstimate(), std::logic_error);
}

TEST(RestViews, ViewsMovedIntoANewFrameDescribeTheSamePosesThere)
{
  // Generated estimates of a square in front of the camera and generated camera motions (a
  // translation of up to 2 mm and a yaw of up to 5 mrad, the size of a correction near T, and a
  // large one too): each moved view is the pose the unmoved one describes, seen from the moved
  // camera; T moves with it; the scatter is a property of the views, not of the frame.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double scale : { 1.0, 100.0 })
    for (int trial = 0; trial < 20; ++trial)
    {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", motion scale " + std::to_string(scale));
      fvs::control::RestViews views(8);
      std::vector<Eigen::Isometry3d> poses;
      std::vector<Eigen::Vector3d> targets;
      for (int i = 0; i < 5; ++i)
      {
        fvs::estimation::FuzzyEstimate e;
        e.valid = true;
        e.alpha = 0.3 * unit(random);
        e.beta = 0.3 * unit(random);
        e.gamma = 0.5 * unit(random);
        e.z = 0.25 + 0.05 * unit(random);
        e.g_alpha = 0.1 * unit(random);
        e.g_beta = 0.1 * unit(random);
        e.f3_hat = 15000.0;
        poses.push_back(fvs::estimation::objectPoseInCamera(e));
        targets.push_back(poses.back() * Eigen::Vector3d(0.0, 0.0, -0.247));
        // The inverse: an estimate describes its own pose.
        const fvs::estimation::FuzzyEstimate back = fvs::estimation::estimateOfPose(poses.back(), e);
        EXPECT_NEAR(back.alpha, e.alpha, 1e-12);
        EXPECT_NEAR(back.beta, e.beta, 1e-12);
        EXPECT_NEAR(back.gamma, e.gamma, 1e-12);
        EXPECT_NEAR(back.z, e.z, 1e-15);
        EXPECT_NEAR(back.g_alpha, e.g_alpha, 1e-12);
        EXPECT_NEAR(back.g_beta, e.g_beta, 1e-12);
        EXPECT_NEAR(back.f3_hat, e.f3_hat, 1e-9);
        views.add(e, targets.back());
      }
      const fvs::control::RestViews::Bound scatter = views.errors(1.0);
      Eigen::Isometry3d to_new = Eigen::Isometry3d::Identity();
      to_new.linear() = Eigen::AngleAxisd(scale * 0.005 * unit(random), Eigen::Vector3d::UnitY()).toRotationMatrix();
      to_new.translation() = scale * 0.002 * Eigen::Vector3d(unit(random), unit(random), unit(random));
      const double depth_before = views.meanEstimate().z;
      views.moveFrame(to_new);
      Eigen::Vector3d mean_target = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < poses.size(); ++i)
        mean_target += to_new * targets[i] / double(poses.size());
      EXPECT_LT((views.meanTarget() - mean_target).norm(), 1e-14);
      double mean_depth = 0.0;
      for (const Eigen::Isometry3d& pose : poses)
        mean_depth += (to_new * pose).translation().z() / double(poses.size());
      EXPECT_NEAR(views.meanEstimate().z, mean_depth, 1e-14);
      EXPECT_GT(std::abs(views.meanEstimate().z - depth_before), 0.0) << "the move changed no depth";
      // sqrt(trace of T's covariance / n): the same after a rotation and a translation
      EXPECT_NEAR(views.errors(1.0).distance, scatter.distance, 1e-12 * scatter.distance)
          << "a move changed the scatter of T";
    }
  fvs::estimation::FuzzyEstimate e;
  e.z = 0.25;
  Eigen::Isometry3d behind = fvs::estimation::objectPoseInCamera(e);
  behind.translation().z() = -0.1;
  EXPECT_THROW(fvs::estimation::estimateOfPose(behind, e), std::invalid_argument);
}

TEST_F(ControlTest, AtRestNearTTheServoDecidesOnTheMeanOfItsImagesAtRest)
{
  // The camera at rest 0.55 mm short of T, images with seeded noise of 0.3 mm (about what
  // sigma = 6 grey levels give there). The predictive law holds still for a second image before
  // it arrives or corrects, and arrives only where the mean of the images at rest plus its
  // standard error (computed here on its own) is within the 0.3 mm tolerance; an arrival that
  // two lucky images made, the images after it take back before a run would end on it (seven
  // ARRIVED in a row, experiments::ServoRunOptions). The ablation (average_at_rest off)
  // decides on each image: it arrives on one noisy image, and some of those arrivals hold.
  const double tolerance = parameters().position_tolerance;
  std::size_t single_image_arrivals[2] = { 0, 0 }, held[2] = { 0, 0 }, arrivals = 0, corrections = 0;
  for (const bool average : { true, false })
    for (unsigned seed = 1; seed <= 100; ++seed)
    {
      SCOPED_TRACE("seed " + std::to_string(seed) + (average ? "" : ", not averaged"));
      fvs::control::ServoParameters p = parameters();
      p.average_at_rest = average;
      ServoController c(networks(), rangeTable(), p);
      c.start();
      std::mt19937 random(seed);
      std::normal_distribution<double> noise(0.0, 3e-4);
      std::vector<double> distances;  // the images' distances to T, all at rest
      std::size_t in_a_row = 0;
      for (int i = 0; i < 30 && in_a_row < 7; ++i)
      {
        const double distance = 0.00055 + noise(random);
        distances.push_back(distance);
        auto [f, e] = view(kTarget + distance, 0.0, 0.0);
        const fvs::control::ServoCommand out = c.update(f, e);
        const bool arrived = out.status.phase == ServoPhase::Arrived;
        if (arrived && in_a_row == 0)
        {
          single_image_arrivals[average ? 0 : 1] += distances.size() == 1 ? 1 : 0;
          if (average)
          {
            ++arrivals;
            const double n = double(distances.size());
            const double mean = std::accumulate(distances.begin(), distances.end(), 0.0) / n;
            double squares = 0.0;
            for (const double d : distances)
              squares += (d - mean) * (d - mean);
            EXPECT_LT(std::abs(mean) + std::sqrt(squares / (n - 1.0) / n), tolerance);
          }
        }
        in_a_row = arrived ? in_a_row + 1 : 0;
        if (out.increment.translation.norm() > 0.0)
        {
          if (average)
          {
            ++corrections;
            EXPECT_GE(distances.size(), 2u) << "a correction on one image at rest near T";
          }
          break;  // the camera moves: these images no longer show where it is
        }
      }
      held[average ? 0 : 1] += in_a_row >= 7 ? 1 : 0;
    }
  EXPECT_EQ(single_image_arrivals[0], 0u);
  EXPECT_EQ(held[0], 0u) << "averaged, an arrival 0.55 mm from T held";
  EXPECT_GT(single_image_arrivals[1], 0u) << "without the averaging one noisy image should make it arrive (the ablation)";
  EXPECT_GT(held[1], 0u) << "and some of those arrivals should hold";
  EXPECT_GT(corrections, 80u) << "0.55 mm short of T it should correct, mostly";
  RecordProperty("averaged_arrivals_of_100", int(arrivals));
  RecordProperty("held_arrivals_of_100", int(held[0]));
  RecordProperty("held_arrivals_of_100_not_averaged", int(held[1]));
}

TEST_F(ControlTest, ThePapersLawStepsAlongTheLineToTByTheNetworksStep)
{
  fvs::control::ServoParameters p = parameters();
  p.law = fvs::control::ControlLaw::Paper;
  ServoController c(networks(), rangeTable(), p);
  c.start();
  // The square 1 cm to the right, 1.5 cm before T's depth (past F3^D): T lies ahead to the right.
  auto [f, e] = view(kTarget + 0.015, 0.0, 0.0);
  e.g_beta = std::atan(0.01 / (kTarget + 0.015));
  f.f1 = 750.0 * std::tan(e.g_beta);
  const auto out = c.update(f, e);
  ASSERT_EQ(out.status.phase, ServoPhase::DToT);
  const Eigen::Vector3d to_target =
      fvs::estimation::objectPoseInCamera(e) * Eigen::Vector3d(0.0, 0.0, -kTarget);
  // Eq. (20): Psi u_c, u_c the unit vector toward T; nothing else is added.
  EXPECT_NEAR(out.increment.translation.norm(), out.status.approach_step, 1e-12);
  EXPECT_NEAR(out.increment.translation.normalized().dot(to_target.normalized()), 1.0, 1e-12);
  EXPECT_NEAR(out.status.position_error, to_target.norm(), 1e-12);
}

TEST_F(ControlTest, ThePredictiveLawTakesBackTheMotionUnderWayAcrossTheLine)
{
  // The same image after the same command: the paper's law repeats Psi u_c, the predictive law
  // also takes back the sideways part of what it commanded before and has not yet been executed.
  auto [f0, e0] = view(0.35, 0.0, 0.0);
  auto [f, e] = view(kTarget + 0.015, 0.0, 0.0);
  e.g_beta = std::atan(0.01 / (kTarget + 0.015));
  f.f1 = 750.0 * std::tan(e.g_beta);
  std::map<fvs::control::ControlLaw, fvs::CameraIncrement> command;
  for (const fvs::control::ControlLaw law : { fvs::control::ControlLaw::Paper, fvs::control::ControlLaw::Predictive })
  {
    fvs::control::ServoParameters p = parameters();
    p.law = law;
    ServoController c(networks(), rangeTable(), p);
    c.start();
    c.update(f0, e0);  // A->D: 11 mm along the line of sight, not yet executed
    command[law] = c.update(f, e).increment;
  }
  const fvs::CameraIncrement& paper = command[fvs::control::ControlLaw::Paper];
  const fvs::CameraIncrement& predictive = command[fvs::control::ControlLaw::Predictive];
  // The pending A->D step runs along camera z; toward T is right of it: the predictive law
  // steers further right to cancel the pending motion's part across the line.
  EXPECT_GT(predictive.translation.x(), paper.translation.x() + 1e-4);
}

TEST_F(ControlTest, TheApproachIsIdentifiedByItsSpeedTowardT)
{
  // Eq. (12)'s delta F3 at D is the L path's area change at D for the closing distance of the
  // last sample: a servo closing in at s per sample is taken for the class passing D at s.
  const double f3_at_d = parameters().f3_at_d;
  for (const double s : { 0.002, 0.005, 0.011 })
  {
    const double key = fvs::control::deltaF3ForClosing(rangeTable(), f3_at_d, s);
    EXPECT_GT(key, 0.0);
    EXPECT_NEAR(fvs::control::closingForDeltaF3(rangeTable(), f3_at_d, key), s, 1e-9);
  }
  EXPECT_LT(fvs::control::deltaF3ForClosing(rangeTable(), f3_at_d, 0.005),
            fvs::control::deltaF3ForClosing(rangeTable(), f3_at_d, 0.006));
  EXPECT_THROW(fvs::control::closingForDeltaF3(rangeTable(), f3_at_d, 1e9), std::invalid_argument);

  controller_.start();
  auto [f1, e1] = view(0.40, 0.0, 0.0);
  auto [f2, e2] = view(0.40 - 0.006, 0.0, 0.0);
  controller_.update(f1, e1);
  const auto out = controller_.update(f2, e2);
  EXPECT_NEAR(out.status.delta_f3, fvs::control::deltaF3ForClosing(rangeTable(), f3_at_d, 0.006), 1e-6);
}

TEST_F(ControlTest, BeforeTheLearntRangeTheStepIsTheSpeedTheClassPassesDWith)
{
  // Off the L path the line to T can be longer than the L path's D -> T: where the area the L
  // path would show is still below F3^D, the step is the class's speed at D.
  fvs::control::ServoParameters p = parameters();
  p.law = fvs::control::ControlLaw::Paper;
  ServoController c(networks(), rangeTable(), p);
  c.start();
  // Square at 26 cm (past F3^D) but 8 cm to the side: 8 cm from T.
  auto [f, e] = view(0.26, 0.0, 0.0);
  e.g_beta = std::atan(0.08 / 0.26);
  f.f1 = 750.0 * std::tan(e.g_beta);
  const auto out = c.update(f, e);
  ASSERT_EQ(out.status.phase, ServoPhase::DToT);
  EXPECT_LT(out.status.f3_equivalent, p.f3_at_d);
  EXPECT_NEAR(out.status.approach_step,
              std::min(p.approach_step, fvs::control::closingForDeltaF3(rangeTable(), p.f3_at_d, 500.0)), 1e-9);
}

TEST_F(ControlTest, ThePapersLawArrivesOnTwoImagesWithinTheTolerance)
{
  // It knows nothing of the motion under way; only a second image at T tells it the camera stopped.
  fvs::control::ServoParameters p = parameters();
  p.law = fvs::control::ControlLaw::Paper;
  ServoController c(networks(), rangeTable(), p);
  c.start();
  auto [f, e] = view(kTarget, 0.0, 0.0);
  EXPECT_EQ(c.update(f, e).status.phase, ServoPhase::DToT);
  EXPECT_EQ(c.update(f, e).status.phase, ServoPhase::Arrived);
}

TEST_F(ControlTest, PitchOfEquationTwentyThreeIsComputedButNotCommandedOnTheScara)
{
  auto [f, e] = view(kTarget + 0.01, 0.0, 0.0);
  e.g_alpha = 0.02;  // the square's centre below the optical axis
  // The translation is the network's step alone here: these untrained networks' credited
  // motion reaches the 11 mm limit, past T, where Eq. (23) turns the other way.
  fvs::control::ServoParameters network_only = parameters();
  network_only.credit_learnt_motion = false;
  ServoController controller(networks(), rangeTable(), network_only);
  controller.start();
  const auto scara = controller.update(f, e);
  ASSERT_EQ(scara.status.phase, ServoPhase::DToT);
  // Eq. (23): turn the line of sight down toward it, a negative rotation about camera x.
  EXPECT_LT(scara.status.pitch_increment, 0.0);
  EXPECT_EQ(scara.increment.rotation.x(), 0.0);
  fvs::control::ServoParameters p = parameters();
  p.pitch_and_roll_actuated = true;
  ServoController six_dof(networks(), rangeTable(), p);
  six_dof.start();
  const auto free = six_dof.update(f, e);
  EXPECT_DOUBLE_EQ(free.increment.rotation.x(), free.status.pitch_increment);
}

TEST_F(ControlTest, ALearningTrialTakesItsStepAlongTheLineOfSightAndNeverArrives)
{
  fvs::control::ServoParameters p = parameters();
  p.law = fvs::control::ControlLaw::Paper;
  controller_.setParameters(p);
  controller_.startTrial();
  EXPECT_TRUE(controller_.inTrial());
  // At T itself, where a servo arrives (AtTheTargetItArrivesAndStops), a trial goes on with the
  // step it is given, toward the square along the line of sight (here off the optical axis).
  const double g_beta = 0.02;
  auto [f, e] = view(kTarget, g_beta, 0.0);
  for (int i = 0; i < 10; ++i)
  {
    const fvs::control::ServoStatus& status = controller_.observe(f, e);
    EXPECT_EQ(status.phase, ServoPhase::DToT);
    ASSERT_TRUE(controller_.needsTrialStep());
    const double step = 0.001 * (i + 1);
    const fvs::control::ServoCommand c = controller_.act(step);
    EXPECT_EQ(c.status.approach_step, step);
    EXPECT_NEAR(c.increment.translation.norm(), step, 1e-12);
    EXPECT_NEAR(std::atan2(c.increment.translation.x(), c.increment.translation.z()), g_beta, 1e-9);
  }
  controller_.stop();
  EXPECT_FALSE(controller_.inTrial());
}

TEST_F(ControlTest, ASampleIsObserveThenActAndOnlyATrialTakesAStep)
{
  auto [f, e] = view(kTarget + 0.005, 0.0, 0.0);
  controller_.start();
  EXPECT_THROW(controller_.act(), std::logic_error);  // nothing observed
  controller_.observe(f, e);
  EXPECT_THROW(controller_.observe(f, e), std::logic_error);  // the last image not acted on
  EXPECT_FALSE(controller_.needsTrialStep());
  EXPECT_THROW(controller_.act(0.001), std::logic_error);  // a servo's step is the networks'
  EXPECT_NO_THROW(controller_.act());
  controller_.startTrial();
  controller_.observe(f, e);
  ASSERT_TRUE(controller_.needsTrialStep());
  EXPECT_THROW(controller_.act(), std::logic_error);  // a trial's D->T sample needs its step
  EXPECT_THROW(controller_.act(std::nan("")), std::invalid_argument);
  EXPECT_NO_THROW(controller_.act(0.001));
  // update() is observe() then act(): in a trial's D->T it cannot be used.
  EXPECT_THROW(controller_.update(f, e), std::logic_error);
}

TEST(TrajectorySampleRecorder, RecordsBeginWhereTheNetworksAreaCrossesFThreeDAndCarryTheTimeSinceIt)
{
  fvs::learning::DesiredTrajectory t;
  t.delta_f3_at_d = 500.0;
  t.f3_at_d = 10000.0;
  t.crossing_offset = 0.5;
  t.f3 = { 10250.0, 10800.0, 11300.0 };
  t.f3_at_t = 11300.0;
  const fvs::learning::TrajectoryLibrary library(0.16, { t });
  fvs::control::TrajectorySampleRecorder recorder(library, 0.16);
  const auto status = [](ServoPhase phase, double area) {
    fvs::control::ServoStatus s;
    s.phase = phase;
    s.f3_equivalent = area;
    s.delta_f3 = 480.0;
    s.approach_step = 0.004;
    return s;
  };
  EXPECT_FALSE(recorder.observe(status(ServoPhase::AToD, 9000.0), 1.00, 1).sample);
  // D->T off the L path: the networks' area is still below F3^D, the step is not theirs.
  const auto cruise = recorder.observe(status(ServoPhase::DToT, 9700.0), 1.16, 1);
  EXPECT_FALSE(cruise.sample);
  EXPECT_EQ(cruise.f3_reference, 0.0);
  // Crossed F3^D 0.25 samples before this image (9700 -> 10100).
  const auto first = recorder.observe(status(ServoPhase::DToT, 10100.0), 1.32, 1);
  ASSERT_TRUE(first.sample);
  EXPECT_EQ(first.sample->t, 0u);
  EXPECT_NEAR(first.sample->time_since_d, 0.25 * 0.16, 1e-12);
  EXPECT_EQ(first.sample->f3, 10100.0);
  EXPECT_NEAR(first.sample->f3_reference, t.referenceSinceCrossing(0.25), 1e-9);
  EXPECT_EQ(first.sample->commanded_dx3, 0.004);
  // A lost image leaves a gap in t.
  recorder.observe(status(ServoPhase::Lost, 0.0), 1.48, 1);
  const auto after_gap = recorder.observe(status(ServoPhase::DToT, 11000.0), 1.64, 1);
  ASSERT_TRUE(after_gap.sample);
  EXPECT_EQ(after_gap.sample->t, 2u);
  EXPECT_NEAR(after_gap.sample->f3_reference, t.referenceSinceCrossing(2.25), 1e-9);
  // ARRIVED records nothing; an arrival the images take back resumes the same approach on its
  // clock since D (not a second D at t = 0, which the retraining would refuse).
  EXPECT_FALSE(recorder.observe(status(ServoPhase::Arrived, 11300.0), 1.80, 1).sample);
  const auto resumed = recorder.observe(status(ServoPhase::DToT, 11250.0), 1.96, 1);
  ASSERT_TRUE(resumed.sample);
  EXPECT_EQ(resumed.sample->t, 4u);
  // A new servo (A->D first) finds a new D.
  recorder.observe(status(ServoPhase::AToD, 9000.0), 2.12, 2);
  recorder.observe(status(ServoPhase::DToT, 9700.0), 2.28, 2);
  const auto again = recorder.observe(status(ServoPhase::DToT, 10100.0), 2.44, 2);
  ASSERT_TRUE(again.sample);
  EXPECT_EQ(again.sample->t, 0u);
}

TEST(ControlLaw, NamesParseBackAndOthersAreRefused)
{
  for (const fvs::control::ControlLaw law : { fvs::control::ControlLaw::Paper, fvs::control::ControlLaw::Predictive })
    EXPECT_EQ(fvs::control::parseControlLaw(fvs::control::toString(law)), law);
  EXPECT_THROW(fvs::control::parseControlLaw("Paper"), std::invalid_argument);
  EXPECT_THROW(fvs::control::parseControlLaw(""), std::invalid_argument);
  fvs::control::ServoParameters p;
  p.law = fvs::control::ControlLaw::Paper;
  p.predict_target_motion = true;  // the paper's law has no model of the square's motion
  EXPECT_THROW(ServoController(networks(), rangeTable(), p), std::invalid_argument);
}

TEST(ControlLaw, TheShippedLawFilesSetTheirLaws)
{
  const std::string dir = std::string(FVS_SOURCE_DIR) + "/config/";
  const fvs::control::ServoParameters base;
  EXPECT_EQ(fvs::control::applyLawFile(dir + "law_paper.yaml", base).law, fvs::control::ControlLaw::Paper);
  EXPECT_FALSE(fvs::control::applyLawFile(dir + "law_paper.yaml", base).predict_target_motion);
  const fvs::control::ServoParameters predictive = fvs::control::applyLawFile(dir + "law_predictive.yaml", base);
  EXPECT_EQ(predictive.law, fvs::control::ControlLaw::Predictive);
  EXPECT_TRUE(predictive.predict_target_motion);
  EXPECT_EQ(predictive.kp, base.kp);
}

TEST(ControlLaw, BadLawFilesAreRefusedNamingFileAndField)
{
  const std::string path = testing::TempDir() + "/law_bad.yaml";
  const auto refused = [&](const std::string& text, const std::string& field) {
    std::ofstream(path) << text;
    try
    {
      fvs::control::applyLawFile(path, fvs::control::ServoParameters());
      ADD_FAILURE() << "accepted: " << text;
    }
    catch (const std::exception& e)
    {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused("law: fuzzy\n", "law");
  refused("kp: 0.5\n", "law");
  refused("law: paper\npredict: true\n", "predict");
  refused("law: paper\nkp: fast\n", "kp");
  refused("law: predictive\npredict_target_motion: maybe\n", "predict_target_motion");
}

TEST(ControlParameters, GainOutsideTheUnitIntervalIsRefused)
{
  fvs::control::ServoParameters p;
  p.kp = 1.5;
  EXPECT_THROW(ServoController(networks(), rangeTable(), p), std::invalid_argument);
}

}  // namespace

namespace
{
Eigen::Isometry3d randomPose(std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  pose.translation() = 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return pose;
}
}  // namespace

// The camera's command in a tool frame (a robot driver's): what F's origin moves is the rigid
// body's point velocity there, and the map back to the camera frame undoes it.
TEST(CameraIncrementInAnotherFrame, IsThePointVelocityOfTheFramesOriginAndMapsBackExactly)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  for (int k = 0; k < 200; ++k)
  {
    const Eigen::Isometry3d camera_in_frame = randomPose(rng);
    fvs::CameraIncrement c;
    c.translation = Eigen::Vector3d(u(rng), u(rng), u(rng));
    c.rotation = 10.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const fvs::CameraIncrement f = fvs::expressedIn(c, camera_in_frame);
    // F's origin in camera coordinates moves by v + w x q; the same in F's axes.
    const Eigen::Vector3d q = camera_in_frame.inverse().translation();
    EXPECT_LT((f.translation - camera_in_frame.linear() * (c.translation + c.rotation.cross(q))).norm(), 1e-15);
    EXPECT_LT((f.rotation - camera_in_frame.linear() * c.rotation).norm(), 1e-15);
    const fvs::CameraIncrement back = fvs::expressedIn(f, camera_in_frame.inverse());
    EXPECT_LT((back.translation - c.translation).norm(), 1e-15);
    EXPECT_LT((back.rotation - c.rotation).norm(), 1e-15);
  }
  // The camera frame itself: nothing changes.
  fvs::CameraIncrement c;
  c.translation = Eigen::Vector3d(0.01, -0.002, 0.003);
  c.rotation = Eigen::Vector3d(0.0, 0.05, 0.0);
  const fvs::CameraIncrement same = fvs::expressedIn(c, Eigen::Isometry3d::Identity());
  EXPECT_EQ(same.translation, c.translation);
  EXPECT_EQ(same.rotation, c.rotation);
}
