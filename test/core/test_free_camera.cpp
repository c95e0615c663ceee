// The six-DOF free camera (issue 12, config/scenario_free_camera.yaml): the pose's angles round
// trip, the simulator executes all six increments with the SCARA's lag and limits, and the fuzzy
// servo with pitch (Eq. 23) and roll (F6) active arrives from starts turned in all three angles,
// which it does not without them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/sim/scara_simulator.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "../support/paper_rig.h"

namespace fuzzy_visual_servo
{
namespace
{
const std::string kSource = FVS_SOURCE_DIR;
constexpr double kDegree = M_PI / 180.0;

sim::Scenario freeCameraScenario()
{
  return sim::loadScenario(kSource + "/config/scenario_free_camera.yaml");
}

/// The rotation angle between two rotations [rad].
double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b)
{
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(CameraPose, AnglesRoundTripThroughTheOpticalFrame)
{
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), pitch(-1.4, 1.4), roll(-M_PI, M_PI);
  for (int i = 0; i < 500; ++i)
  {
    sim::CameraPose p;
    p.position = Eigen::Vector3d(0.1 * i, -0.2, 0.3);
    p.yaw = yaw(rng);
    p.pitch = pitch(rng);
    p.roll = roll(rng);
    Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
    optical.linear() = p.rotation();
    optical.translation() = p.position;
    const sim::CameraPose back = sim::CameraPose::fromOptical(optical, p.yaw);
    EXPECT_NEAR(back.yaw, p.yaw, 1e-9);
    EXPECT_NEAR(back.pitch, p.pitch, 1e-9);
    EXPECT_NEAR(std::remainder(back.roll - p.roll, 2.0 * M_PI), 0.0, 1e-9);
    EXPECT_EQ(back.position, p.position);
    // Pitch is the elevation of the line of sight, yaw its heading.
    const Eigen::Vector3d z = p.rotation().col(2);
    EXPECT_NEAR(std::asin(z.z()), p.pitch, 1e-9);
    EXPECT_NEAR(std::remainder(std::atan2(z.y(), z.x()) - p.yaw, 2.0 * M_PI), 0.0, 1e-9);
  }
  // A heading near another is taken the same way round.
  sim::CameraPose p;
  p.yaw = 3.1;
  Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
  optical.linear() = p.rotation();
  EXPECT_NEAR(sim::CameraPose::fromOptical(optical, 3.1 + 4.0 * M_PI).yaw, 3.1 + 4.0 * M_PI, 1e-9);
}

TEST(CameraPose, ScaraPoseIsTheHeadingAlone)
{
  for (double yaw : { -2.0, 0.0, 0.7 })
  {
    sim::CameraPose p;
    p.yaw = yaw;
    EXPECT_EQ(p.rotation(), sim::ScaraModel::opticalRotation(yaw));
  }
}

TEST(FreeCameraScenario, ScaraRefusesPitchAndRoll)
{
  sim::Scenario s = sim::loadScenario(kSource + "/config/scenario_paper.yaml");
  EXPECT_EQ(s.robot.kind, sim::RobotKind::Scara);
  s.start.pitch = 0.1;
  try
  {
    sim::validateScenario(s);
    FAIL() << "a SCARA start with pitch was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("start.camera_pitch"), std::string::npos) << e.what();
  }
  s.start.pitch = 0.0;
  sim::ScaraSimulator scara(s, kSource + "/urdf/scara.urdf");
  sim::CameraPose tilted = s.start;
  tilted.roll = 0.05;
  EXPECT_THROW(scara.reset(tilted), std::invalid_argument);

  const sim::Scenario free = freeCameraScenario();
  EXPECT_EQ(free.robot.kind, sim::RobotKind::FreeCamera);
  EXPECT_EQ(free.points.test_start_angles.size(), 4u);
  EXPECT_THROW(sim::parseScenario("extends: " + kSource + "/config/scenario_free_camera.yaml\nrobot:\n  kind: drone\n",
                                  "drone.yaml"),
               std::invalid_argument);
}

class FreeCameraSim : public ::testing::Test
{
protected:
  FreeCameraSim() : scenario(freeCameraScenario()), sim(scenario, kSource + "/urdf/scara.urdf") {}

  /// Runs `samples` visual samples after one command, the camera starting at the scenario's start.
  void execute(const CameraIncrement& increment, int samples = 25)
  {
    sim.command(increment);
    for (int i = 0; i < samples; ++i)
      sim.stepVisualSample();
  }

  sim::Scenario scenario;
  sim::ScaraSimulator sim;
};

TEST_F(FreeCameraSim, ExecutesAllSixIncrements)
{
  const Eigen::Isometry3d before = sim.cameraOpticalPose();
  CameraIncrement c;
  c.translation = Eigen::Vector3d(0.006, -0.004, 0.009);
  c.rotation = Eigen::Vector3d(0.03, -0.05, 0.07);
  execute(c);
  const Eigen::Isometry3d after = sim.cameraOpticalPose();
  // In the camera frame of the image the command answers: the camera as it was.
  EXPECT_LT((after.translation() - (before * c.translation)).norm(), 2e-5);
  const Eigen::Matrix3d expected =
      before.linear() * Eigen::AngleAxisd(c.rotation.norm(), c.rotation.normalized()).toRotationMatrix();
  EXPECT_LT(angleBetween(after.linear(), expected), 1e-4);
  EXPECT_EQ(sim.commandStatistics().unactuated, 0u);
  EXPECT_EQ(sim.commandStatistics().saturated, 0u);
  EXPECT_TRUE(sim.jointNames().empty());
}

TEST_F(FreeCameraSim, SaturatesEachAxisAsTheScara)
{
  const sim::CameraPose before = sim.cameraPose();
  CameraIncrement c;
  c.translation = Eigen::Vector3d(0.0, 0.0, 0.05);
  c.rotation = Eigen::Vector3d(0.4, 0.0, 0.0);  // far beyond g_beta_m
  execute(c);
  const sim::CameraPose after = sim.cameraPose();
  EXPECT_EQ(sim.commandStatistics().saturated, 1u);
  EXPECT_NEAR((after.position - before.position).norm(), scenario.motion.max_translation_per_sample, 5e-5);
  // A turn about camera +x (right) raises the line of sight (image y is down).
  EXPECT_NEAR(after.pitch - before.pitch, scenario.motion.max_rotation_per_sample, 1e-4);
  EXPECT_NEAR(after.yaw, before.yaw, 1e-5);
  EXPECT_NEAR(after.roll, before.roll, 1e-5);
}

TEST_F(FreeCameraSim, FollowsTheSameLagAsTheScara)
{
  // Both robots, the same translation: the same first-order lag a/(s + a) on the same clocks,
  // up to what their servos leave (the SCARA's joints, the body's pose).
  sim::Scenario paper = sim::loadScenario(kSource + "/config/scenario_paper.yaml");
  sim::ScaraSimulator scara(paper, kSource + "/urdf/scara.urdf");
  CameraIncrement c;
  c.translation = Eigen::Vector3d(0.004, 0.002, 0.008);
  sim.command(c);
  scara.command(c);
  const Eigen::Vector3d free_start = sim.cameraPose().position, scara_start = scara.cameraPose().position;
  double largest_step = 0.0;
  for (int i = 0; i < 12; ++i)
  {
    sim.stepVisualSample();
    scara.stepVisualSample();
    const Eigen::Vector3d free_moved = sim.cameraPose().position - free_start;
    const Eigen::Vector3d scara_moved = scara.cameraPose().position - scara_start;
    EXPECT_LT((free_moved - scara_moved).norm(), 5e-5) << "sample " << i + 1;
    largest_step = std::max(largest_step, free_moved.norm());
  }
  EXPECT_GT(largest_step, 0.9 * c.translation.norm());
}

class FreeCameraServo : public ::testing::Test
{
protected:
  void SetUp() override
  {
    rig = test_support::makeFreeCameraRig();
    learned = learning::loadFmfnnSet(test_support::shippedRulesDir() + "fmfnn.yaml");
    library = learning::loadTrajectoryLibrary(test_support::shippedRulesDir() + "trajectories.yaml").library;
  }

  control::ServoParameters law(const char* name) const
  {
    return control::applyLawFile(kSource + "/config/law_" + std::string(name) + ".yaml",
                                 rig->servoParameters(library->fullSpeedF3AtD()));
  }

  experiments::ServoRun servo(const sim::CameraPose& start, const control::ServoParameters& parameters,
                              const char* network = "learned")
  {
    const learning::FmfnnSet networks =
        experiments::chooseNetworks(experiments::NetworkChoice::parse(network), *learned, *library);
    experiments::ServoRunner runner(*rig, networks, *library, parameters);
    experiments::ServoRunOptions options;
    options.library = &*library;  // for the F3 error along the desired trajectory
    return experiments::runServo(runner, start, options);
  }

  std::unique_ptr<experiments::ExperimentRig> rig;
  std::optional<learning::FmfnnSetFile> learned;
  std::optional<learning::TrajectoryLibrary> library;
};

TEST_F(FreeCameraServo, ArrivesFromStartsTurnedInAllThreeAngles)
{
  ASSERT_TRUE(law("predictive").pitch_and_roll_actuated);
  const std::vector<sim::CameraPose> starts = experiments::testStarts(rig->scenario());
  ASSERT_EQ(starts.size(), 4u);
  // The goal: 0.5 mm, 0.3 deg in each angle, from up to 15 deg and 0.5-3 cm of height.
  for (std::size_t i : { std::size_t(0), std::size_t(3) })
  {
    const experiments::ServoRun run = servo(starts[i], law("predictive"));
    const experiments::ServoMetrics& m = run.metrics;
    SCOPED_TRACE("start A" + std::to_string(i + 1) + " " + experiments::describePose(starts[i]));
    EXPECT_TRUE(m.arrived);
    EXPECT_LT(m.final_error, 5e-4);
    EXPECT_LT(m.final_yaw_error, 0.3 * kDegree);
    EXPECT_LT(m.final_pitch_error, 0.3 * kDegree);
    EXPECT_LT(m.final_roll_error, 0.3 * kDegree);
    EXPECT_GT(std::max(std::abs(starts[i].pitch), std::abs(starts[i].roll)), 10.0 * kDegree);
    EXPECT_EQ(rig->simulator().commandStatistics().unactuated, 0u);
  }
}

TEST_F(FreeCameraServo, ArrivesAtATiltedSquare)
{
  sim::Scenario s = rig->scenario();
  s.object.yaw = 0.1;
  s.object.pitch = 0.15;
  rig = test_support::makeRig(s);
  // Facing the square squarely: the camera's frame is the square's, so its angles are the square's.
  const sim::CameraPose desired = rig->desiredCameraPose();
  EXPECT_NEAR(desired.yaw, 0.1, 1e-9);
  EXPECT_NEAR(desired.pitch, 0.15, 1e-9);
  EXPECT_NEAR(desired.roll, 0.0, 1e-9);
  const experiments::ServoRun run = servo(experiments::testStarts(s)[1], law("predictive"));
  EXPECT_TRUE(run.metrics.arrived);
  EXPECT_LT(run.metrics.final_error, 5e-4);
  EXPECT_LT(run.metrics.finalAngleError(), 0.3 * kDegree);
}

TEST_F(FreeCameraServo, PitchAndRollControlIsWhatLevelsTheCamera)
{
  // Ablation: the same servo with pitch and roll computed but not commanded (the SCARA's law on
  // the free camera) leaves the start's roll and most of its pitch; the angle metric catches it.
  const sim::CameraPose start = experiments::testStarts(rig->scenario())[0];
  control::ServoParameters without = law("predictive");
  without.pitch_and_roll_actuated = false;
  const experiments::ServoRun run = servo(start, without);
  // (The Z-Y-X roll moves a little as the heading turns about the rolled camera's y axis.)
  EXPECT_GT(run.metrics.final_roll_error, 0.9 * std::abs(start.roll));
  EXPECT_GT(run.metrics.finalAngleError(), 10.0 * kDegree);
}

TEST_F(FreeCameraServo, TheLearntNetworksAreWhatApproachesOnTheFreeCameraToo)
{
  // The ablation of the SCARA's AblationTest on the free camera, whose pitch and roll loops run
  // beside the D->T approach: with Eq. (3)'s rules before learning, or a network that knows
  // nothing (every weight 11 mm), in place of the learnt FMFNN, the F3 error along the desired
  // trajectory, which the FMFNN is trained to minimise, is at least twice the learnt one's, from
  // A1..A4 on average.
  const std::vector<sim::CameraPose> starts = experiments::testStarts(rig->scenario());
  const auto meanF3Error = [&](const char* network) {
    double sum = 0.0;
    for (const sim::CameraPose& start : starts)
    {
      const experiments::ServoMetrics m = servo(start, law("predictive"), network).metrics;
      sum += std::isfinite(m.f3_rms_error_pct) ? m.f3_rms_error_pct : 1e9;
    }
    return sum / double(starts.size());
  };
  const double learnt = meanF3Error("learned");
  for (const char* ablated : { "initial", "constant:11" })
    EXPECT_LE(2.0 * learnt, meanF3Error(ablated)) << ablated << " against the learnt networks' " << learnt << " %";
}

TEST_F(FreeCameraServo, PendingPitchAndRollAreWhatLevelThePredictiveLaw)
{
  // Ablation of the predictive law's model of the pitch and roll under way: taking them as
  // executed at once, it declares arrival while the pitch still moves. Before an arrival the
  // images contradict was taken back, it ended 0.17-0.93 deg off (measured); now the images
  // take those arrivals back, and it arrives for good later than the model does, from every
  // start (measured: 29-43 samples against 21-34).
  const std::vector<sim::CameraPose> starts = experiments::testStarts(rig->scenario());
  control::ServoParameters without = law("predictive");
  without.model_pending_pitch_and_roll = false;
  for (std::size_t i = 0; i < starts.size(); ++i)
  {
    SCOPED_TRACE("start A" + std::to_string(i + 1));
    const experiments::ServoMetrics modelled = servo(starts[i], law("predictive")).metrics;
    const experiments::ServoMetrics ablated = servo(starts[i], without).metrics;
    EXPECT_LT(modelled.finalAngleError(), 0.3 * kDegree);
    ASSERT_TRUE(modelled.arrived && ablated.arrived);
    EXPECT_GT(ablated.samples_to_arrive, modelled.samples_to_arrive);
  }
}

TEST_F(FreeCameraServo, PredictiveLawLevelsSoonerThanThePapers)
{
  // The predictive law counts the pitch and roll still under way (as it does the heading); the
  // paper's law, which knows no robot model, rings and takes longer from the same start.
  const sim::CameraPose start = experiments::testStarts(rig->scenario())[1];
  const experiments::ServoRun predictive = servo(start, law("predictive"));
  const experiments::ServoRun paper = servo(start, law("paper"));
  ASSERT_TRUE(predictive.metrics.arrived);
  ASSERT_TRUE(paper.metrics.arrived);
  EXPECT_LT(predictive.metrics.samples_to_arrive, paper.metrics.samples_to_arrive);
  EXPECT_LT(predictive.metrics.finalAngleError(), paper.metrics.finalAngleError());
}

}  // namespace
}  // namespace fuzzy_visual_servo
