#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "fuzzy_visual_servo/sim/scara_simulator.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr double EPS = 1e-4;  ///< path and arrival accuracy [m]

class ScaraSimulatorTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    urdf_ = std::string(FVS_SOURCE_DIR) + "/urdf/scara.urdf";
    scenario_ = loadScenario(std::string(FVS_SOURCE_DIR) + "/config/scenario_paper.yaml");
    sim_.reset(new ScaraSimulator(scenario_, urdf_));
    visual_period_ = scenario_.timing.visual_period;
    tau_ = 1.0 / scenario_.motion.lag_pole;
  }

  /// Runs physics steps until sim time t, calling `each` after every step.
  void runUntil(double t, const std::function<void()>& each = [] {})
  {
    while (sim_->time() < t - 1e-12)
    {
      sim_->advance();
      each();
    }
  }

  /// Time constant of a step response y(t) -> final that starts at t0, fitted as
  /// ln(1 - y/final) = c - (t - t0)/tau from one control period after t0 until 98 % of the way.
  static double fitTimeConstant(const std::vector<double>& t, const std::vector<double>& y, double final, double t0)
  {
    double n = 0, st = 0, sl = 0, stt = 0, stl = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
    {
      const double remaining = 1.0 - y[i] / final;
      if (t[i] < t0 + 0.04 || remaining < 0.02)
        continue;
      const double l = std::log(remaining);
      const double dt = t[i] - t0;
      n += 1;
      st += dt;
      sl += l;
      stt += dt * dt;
      stl += dt * l;
    }
    const double slope = (n * stl - st * sl) / (n * stt - st * st);
    return -1.0 / slope;
  }

  std::string urdf_;
  Scenario scenario_;
  std::unique_ptr<ScaraSimulator> sim_;
  double visual_period_ = 0.0;
  double tau_ = 0.0;
};

TEST_F(ScaraSimulatorTest, StartsAtTheScenarioStartAndHoldsStillWithoutCommands)
{
  const CameraPose start = sim_->cameraPose();
  EXPECT_LT((start.position - scenario_.start.position).norm(), 1e-6);
  EXPECT_NEAR(start.yaw, scenario_.start.yaw, 1e-6);
  double drift = 0.0;
  runUntil(2.0, [&] { drift = std::max(drift, (sim_->cameraPose().position - start.position).norm()); });
  EXPECT_LT(drift, 1e-6);
}

TEST_F(ScaraSimulatorTest, EachActuatedAxisFollowsTheFirstOrderLag)
{
  const double step = 0.008;  // [m], below the 11 mm saturation
  const double turn = 0.05;   // [rad], below g_βm
  for (int axis = 0; axis < 4; ++axis)
  {
    sim_->reset(scenario_.start.position, 0.0);
    const CameraPose start = sim_->cameraPose();
    const Eigen::Matrix3d camera = ScaraModel::opticalRotation(start.yaw);
    CameraIncrement increment;
    if (axis < 3)
      increment.translation[axis] = step;
    else
      increment.rotation.y() = turn;
    sim_->command(increment);
    const double applied = scenario_.timing.command_delay_samples * visual_period_;
    std::vector<double> t, along, across;
    runUntil(applied + 1.0, [&] {
      const CameraPose p = sim_->cameraPose();
      const Eigen::Vector3d moved = camera.transpose() * (p.position - start.position);
      t.push_back(sim_->time());
      if (axis < 3)
      {
        along.push_back(moved[axis]);
        across.push_back((moved - moved[axis] * Eigen::Vector3d::Unit(axis)).norm());
      }
      else
      {
        along.push_back(start.yaw - p.yaw);
        across.push_back(moved.norm());
      }
    });
    const double final = axis < 3 ? step : turn;
    EXPECT_NEAR(fitTimeConstant(t, along, final, applied), tau_, 0.05 * tau_) << "axis " << axis;
    EXPECT_NEAR(along.back(), final, 0.01 * final) << "axis " << axis;
    EXPECT_LT(*std::max_element(across.begin(), across.end()), 1e-5) << "axis " << axis;
    // Nothing moves before the command's sample.
    for (std::size_t i = 0; i < t.size() && t[i] < applied - 1e-9; ++i)
      ASSERT_LT(std::fabs(along[i]), 1e-6) << "axis " << axis << " at " << t[i];
  }
}

TEST_F(ScaraSimulatorTest, CameraFrameIncrementsMoveTheRobotAsDocumented)
{
  // Heading 0 looks along robot +x, so camera x (right) is robot -y and camera y (down) robot -z.
  const Eigen::Vector3d start = sim_->cameraPose().position;
  CameraIncrement increment;
  increment.translation = Eigen::Vector3d(0.005, 0.004, 0.003);
  increment.rotation.y() = 0.02;
  sim_->command(increment);
  runUntil(3.0);
  const CameraPose end = sim_->cameraPose();
  EXPECT_NEAR(end.position.x() - start.x(), 0.003, 1e-5);
  EXPECT_NEAR(end.position.y() - start.y(), -0.005, 1e-5);
  EXPECT_NEAR(end.position.z() - start.z(), -0.004, 1e-5);
  EXPECT_NEAR(end.yaw, -0.02, 1e-5);
}

TEST_F(ScaraSimulatorTest, LinearMoveFollowsTheStraightLineAndEndsAtItsTarget)
{
  const Eigen::Vector3d from = scenario_.points.learning_starts[0];
  const Eigen::Vector3d to = scenario_.points.target;
  sim_->reset(from, 0.0);
  const LinearMoveInfo info = sim_->startLinearMove(to);
  const Eigen::Vector3d direction = (to - from).normalized();
  EXPECT_LT(info.start_time, info.acceleration_end_time);
  EXPECT_LT(info.acceleration_end_time, info.deceleration_start_time);
  EXPECT_LT(info.deceleration_start_time, info.reference_end_time);

  double off_line = 0.0;
  Eigen::Vector3d at_d = Eigen::Vector3d::Zero();
  runUntil(info.reference_end_time + 3.0, [&] {
    const Eigen::Vector3d p = sim_->cameraPose().position - from;
    off_line = std::max(off_line, (p - p.dot(direction) * direction).norm());
    if (std::fabs(sim_->time() - info.deceleration_start_time) < 0.5 * scenario_.timing.physics_step)
      at_d = sim_->cameraPose().position;
  });
  EXPECT_LT(off_line, EPS);
  ASSERT_TRUE(sim_->linearMove());
  EXPECT_TRUE(sim_->linearMove()->done);
  EXPECT_LT((sim_->cameraPose().position - to).norm(), EPS);
  // The predicted D is where the camera actually was at t_D, and it lags the reference there.
  EXPECT_LT((at_d - info.d).norm(), EPS);
  EXPECT_GT((info.reference_d - from).norm(), (info.d - from).norm());
}

TEST_F(ScaraSimulatorTest, LinearMoveCruisesAtTheMaximumSpeed)
{
  // Corner to corner of the workspace box: long enough to cruise at the scenario's acceleration
  // (L1 -> T is chosen to only just reach the maximum speed, see the scenario).
  sim_->reset(Eigen::Vector3d(0.085, 0.46, 0.108), 0.0);
  const LinearMoveInfo info = sim_->startLinearMove(Eigen::Vector3d(0.395, 0.71, 0.108));
  const double v_max = scenario_.motion.max_translation_per_sample / visual_period_;
  // After five time constants of cruising, the lagged camera moves at the reference's speed.
  const double t1 = info.acceleration_end_time + 5.0 * tau_;
  runUntil(t1);
  const Eigen::Vector3d p1 = sim_->cameraPose().position;
  runUntil(t1 + 0.4);
  const double speed = (sim_->cameraPose().position - p1).norm() / 0.4;
  ASSERT_LT(t1 + 0.4, info.deceleration_start_time);
  EXPECT_NEAR(speed, v_max, 0.01 * v_max);
}

TEST_F(ScaraSimulatorTest, IncrementsBeyondTheLimitsSaturate)
{
  const Eigen::Vector3d start = sim_->cameraPose().position;
  CameraIncrement increment;
  increment.translation = Eigen::Vector3d(0.0, 0.0, 0.030);
  increment.rotation.y() = 0.5;
  sim_->command(increment);
  runUntil(3.0);
  EXPECT_NEAR(sim_->cameraPose().position.x() - start.x(), scenario_.motion.max_translation_per_sample, EPS);
  EXPECT_NEAR(sim_->cameraPose().yaw, -scenario_.motion.max_rotation_per_sample, 1e-4);
  EXPECT_EQ(sim_->commandStatistics().saturated, 1u);
  EXPECT_EQ(sim_->commandStatistics().applied, 1u);
}

TEST_F(ScaraSimulatorTest, JointLimitsHoldWhenCommandedBeyondThem)
{
  const JointInfo& quill = sim_->model().joints()[2];
  CameraIncrement down;
  down.translation.y() = scenario_.motion.max_translation_per_sample;
  double deepest = -std::numeric_limits<double>::infinity();
  for (int sample = 0; sample < 40; ++sample)
  {
    sim_->command(down);
    runUntil(sim_->time() + visual_period_, [&] { deepest = std::max(deepest, sim_->jointPositions()[2]); });
  }
  EXPECT_LE(deepest, quill.upper + 1e-6);
  EXPECT_NEAR(sim_->jointPositions()[2], quill.upper, 1e-4);
  EXPECT_GT(sim_->commandStatistics().workspace_limited, 0u);
  EXPECT_TRUE(sim_->model().withinLimits(sim_->jointPositions(), 1e-6));
  // Stopped at the limit, the camera answers a command back at once.
  const double z = sim_->cameraPose().position.z();
  CameraIncrement up;
  up.translation.y() = -0.005;
  sim_->command(up);
  runUntil(sim_->time() + 3.0);
  EXPECT_NEAR(sim_->cameraPose().position.z() - z, 0.005, EPS);
}

TEST_F(ScaraSimulatorTest, ReachLimitStopsTheCameraInsideTheWorkspace)
{
  CameraIncrement forward;
  forward.translation.z() = scenario_.motion.max_translation_per_sample;
  bool within_limits = true;
  for (int sample = 0; sample < 90; ++sample)
  {
    sim_->command(forward);
    runUntil(sim_->time() + visual_period_,
             [&] { within_limits = within_limits && sim_->model().withinLimits(sim_->jointPositions(), 1e-6); });
  }
  EXPECT_TRUE(within_limits);
  EXPECT_GT(sim_->commandStatistics().workspace_limited, 0u);
  JointVector q;
  EXPECT_TRUE(sim_->model().inverse(sim_->cameraPose(), sim_->jointPositions(), &q));
}

TEST_F(ScaraSimulatorTest, NonFiniteCommandsAreRejectedAndTheRobotHoldsStill)
{
  const JointVector before = sim_->jointPositions();
  CameraIncrement bad;
  bad.translation.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sim_->command(bad));
  bad = CameraIncrement();
  bad.rotation.y() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(sim_->command(bad));
  runUntil(2.0);
  EXPECT_EQ(sim_->commandStatistics().rejected_non_finite, 2u);
  EXPECT_EQ(sim_->commandStatistics().applied, 0u);
  EXPECT_LT((sim_->jointPositions() - before).norm(), 1e-6);

  // While moving, a refused command stops the camera where its reference then is.
  CameraIncrement go;
  go.translation.z() = 0.010;
  sim_->command(go);
  runUntil(sim_->time() + visual_period_);
  bad.rotation.y() = std::numeric_limits<double>::quiet_NaN();
  sim_->command(bad);
  runUntil(sim_->time() + 2.0 * visual_period_);
  const Eigen::Vector3d stopped = sim_->cameraPose().position;
  runUntil(sim_->time() + 2.0);
  EXPECT_LT((sim_->cameraPose().position - stopped).norm(), 1e-5);
  EXPECT_LT(stopped.x() - scenario_.start.position.x(), 0.009);
}

TEST_F(ScaraSimulatorTest, UnactuatedRotationsAreCountedAndNotExecuted)
{
  const CameraPose before = sim_->cameraPose();
  CameraIncrement pitch_and_roll;
  pitch_and_roll.rotation = Eigen::Vector3d(0.1, 0.0, -0.1);
  EXPECT_TRUE(sim_->command(pitch_and_roll));
  runUntil(2.0);
  EXPECT_EQ(sim_->commandStatistics().unactuated, 1u);
  EXPECT_LT((sim_->cameraPose().position - before.position).norm(), 1e-6);
  EXPECT_NEAR(sim_->cameraPose().yaw, before.yaw, 1e-6);
}

TEST_F(ScaraSimulatorTest, CommandsWaitForTheConfiguredNumberOfSamples)
{
  for (int delay : { 0, 1, 2 })
  {
    Scenario scenario = scenario_;
    scenario.timing.command_delay_samples = delay;
    ScaraSimulator sim(scenario, urdf_);
    sim.stepVisualSample();
    const double issued = sim.time();
    const Eigen::Vector3d start = sim.cameraPose().position;
    CameraIncrement increment;
    increment.translation.z() = 0.005;
    sim.command(increment);
    double first_motion = -1.0;
    while (sim.time() < issued + 4.0 * visual_period_)
    {
      sim.advance();
      if (first_motion < 0.0 && (sim.cameraPose().position - start).norm() > 1e-5)
        first_motion = sim.time();
    }
    const double applied = issued + delay * visual_period_;
    EXPECT_GT(first_motion, applied) << "delay " << delay;
    EXPECT_LT(first_motion, applied + 0.01) << "delay " << delay;
  }
}

TEST_F(ScaraSimulatorTest, SameSeedGivesIdenticalImages)
{
  ScaraSimulator other(scenario_, urdf_);
  sim_->reset(scenario_.points.target, 0.0);
  other.reset(scenario_.points.target, 0.0);
  CameraIncrement increment;
  increment.translation = Eigen::Vector3d(0.002, -0.001, 0.004);
  for (int i = 0; i < 4; ++i)
  {
    sim_->command(increment);
    other.command(increment);
    const VisualSample a = sim_->stepVisualSample();
    const VisualSample b = other.stepVisualSample();
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  }
}

TEST_F(ScaraSimulatorTest, SquareAtTheTargetIsCentredWithTheExpectedSize)
{
  sim_->reset(scenario_.points.target, 0.0);
  sim_->renderer().setSettings(RenderSettings{ 20.0, 235.0, 0.0, 0.0 });
  const VisualSample sample = sim_->stepVisualSample();
  cv::Mat coverage;
  sample.image.convertTo(coverage, CV_64FC1, 1.0 / 215.0, -20.0 / 215.0);
  const cv::Moments m = cv::moments(coverage);
  const CameraIntrinsics& k = sim_->intrinsics();
  EXPECT_NEAR(m.m10 / m.m00, k.cx, 0.01);
  EXPECT_NEAR(m.m01 / m.m00, k.cy, 0.01);
  const double depth = scenario_.object.centre.x() - scenario_.points.target.x();
  const double side = scenario_.object.side * k.fx / depth;
  EXPECT_NEAR(m.m00, side * side, 1e-3 * side * side);
  // Corner order: top-left, top-right, bottom-right, bottom-left in the image.
  const auto corners = sim_->objectCornersInCamera();
  EXPECT_LT(corners[0].x(), 0.0);
  EXPECT_LT(corners[0].y(), 0.0);
  EXPECT_GT(corners[2].x(), 0.0);
  EXPECT_GT(corners[2].y(), 0.0);
  EXPECT_NEAR(corners[0].z(), depth, 1e-6);
}

TEST_F(ScaraSimulatorTest, ObjectMovesAlongItsLineAtItsSpeed)
{
  const TrackingConfig& tr = scenario_.tracking;
  sim_->setObjectOrientation(tr.object_yaw, 0.0);
  sim_->setObjectMotion(tr.object_start, tr.object_end, tr.object_speed);
  runUntil(1.0);
  const Eigen::Vector3d direction = (tr.object_end - tr.object_start).normalized();
  EXPECT_LT((sim_->objectPose().translation() - (tr.object_start + tr.object_speed * 1.0 * direction)).norm(), 1e-9);
  runUntil(20.0);
  EXPECT_LT((sim_->objectPose().translation() - tr.object_end).norm(), 1e-9);
  // The yawed face looks back toward the tracking camera start.
  const Eigen::Vector3d normal = -sim_->objectPose().linear().col(2);
  const Eigen::Vector3d to_camera = (tr.camera_start - tr.object_end).normalized();
  EXPECT_GT(normal.head<2>().normalized().dot(to_camera.head<2>().normalized()), 0.99);
}

TEST_F(ScaraSimulatorTest, ResetToAHugeHeadingIsTheResetToItsReducedHeading)
{
  // Issue 26: reset (the scenario's start, --start, ScaraSim's reset service) with a heading of
  // 1e300 or +-1e17 rad hung the simulator; it now resets to the same heading reduced to [-pi, pi].
  for (double yaw : { 1e300, 1e17, -1e17 })
  {
    const CameraPose asked = CameraPose::heading(scenario_.start.position, yaw);
    sim_->reset(asked);
    const CameraPose huge = sim_->cameraPose();
    sim_->reset(asked.reduced());
    const CameraPose reduced = sim_->cameraPose();
    EXPECT_LT((huge.position - reduced.position).norm(), 1e-9) << "yaw " << yaw;
    EXPECT_NEAR(huge.yaw, reduced.yaw, 1e-9) << "yaw " << yaw;
    EXPECT_LE(std::fabs(huge.yaw), M_PI) << "yaw " << yaw;
    sim_->advance();  // and it simulates on from there
  }
}

TEST_F(ScaraSimulatorTest, RejectsUnreachablePosesAndBadScenarios)
{
  EXPECT_THROW(sim_->reset(Eigen::Vector3d(2.0, 0.0, 0.1), 0.0), std::invalid_argument);
  // Issue 24: a pitch on the SCARA was answered "out of reach".
  CameraPose pitched = CameraPose::heading(scenario_.start.position, 0.0);
  pitched.pitch = 0.1;
  try
  {
    sim_->reset(pitched);
    ADD_FAILURE() << "a pitch accepted on the SCARA";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("no pitch or roll axis"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("out of reach"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim_->startLinearMove(Eigen::Vector3d(0.2, 0.5, -1.0)), std::invalid_argument);
  Scenario bad = scenario_;
  bad.timing.visual_period = 0.15;
  EXPECT_THROW(ScaraSimulator(bad, urdf_), std::invalid_argument);
  EXPECT_THROW(ScaraSimulator(scenario_, urdf_ + ".missing"), std::runtime_error);
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
