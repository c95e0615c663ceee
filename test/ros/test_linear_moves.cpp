// record_sweep.launch with linear moves -> retrain --identify -> retrain --linear-moves -> retrain
// closed loop -> experiment servo (test/ros/linear_moves.test): the robot's workflow from one
// recording made through camera_twist on a plant that is not the paper's (two samples of command
// delay, a 3 1/s lag), with nothing of the simulator's truth but what TF and the images carry.
// The desired trajectories made from the recording describe the same moves as the simulator's own
// linear moves on that plant, and the networks learnt along them arrive from A1..A4.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "../support/run_command.h"
#include "recorded_sweep_test.h"

namespace fs = std::filesystem;
namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;

namespace
{
constexpr double kTolerance = 0.5e-3;  // [m] the package's arrival bound (issue 22)

class LinearMoves : public fvs::test_support::RecordedSweepTest
{
protected:
  LinearMoves() : RecordedSweepTest("fvs_linear_moves") {}

  fvs::test_support::CommandResult run(const std::string& arguments)
  {
    const auto r = fvs::test_support::runCommand(arguments);
    std::cout << r.output;
    return r;
  }
};

TEST_F(LinearMoves, TheRobotsWorkflowFromOneRecordingGivesAServoThatArrivesOnASlowLatePlant)
{
  const std::string scenario_file = pnh.param<std::string>("scenario_file", "");
  const std::string urdf = pnh.param<std::string>("urdf", "");
  const std::string rules = pnh.param<std::string>("rules_dir", "");
  const std::string other_bag = pnh.param<std::string>("other_bag", "");
  awaitClosedBag("identification and linear moves");
  if (HasFatalFailure())
    return;
  const fs::path dir = directory;
  const std::string identified = (dir / "identified.yaml").string();
  const std::string library_path = (dir / "trajectories.yaml").string();
  const std::string initial = (dir / "initial_fmfnn.yaml").string();
  const std::string trained = (dir / "fmfnn.yaml").string();
  const std::string retrain = std::string(RETRAIN_TOOL) + " --date 2026-01-01 --bag " + bag;

  ASSERT_EQ(run(retrain + " --identify --trajectories " + rules + "/trajectories.yaml --out " + identified).status, 0);
  ASSERT_EQ(run(retrain + " --linear-moves --trajectories " + identified + " --out " + library_path + " --table " +
                rules + "/fmfnn.yaml --table-out " + initial)
                .status,
            0);
  const fvs::learning::TrajectoryLibraryFile robot = fvs::learning::loadTrajectoryLibrary(library_path);
  const fvs::learning::TrajectoryLibraryFile plant_file = fvs::learning::loadTrajectoryLibrary(identified);
  ASSERT_TRUE(robot.plant.has_value());
  EXPECT_TRUE(robot.plant == plant_file.plant) << "the library keeps the plant it was given";
  EXPECT_EQ(robot.plant->command_delay_samples, 2);
  ASSERT_EQ(robot.library.size(), 4u);
  EXPECT_EQ(robot.provenance.parameters.at("linear_move_bags"), fs::path(bag).filename().string());
  // The learning trials start where the classes' moves did (§5): L4, the slowest at D, is class 0.
  const std::vector<std::optional<Eigen::Vector3d>> trial_starts =
      fvs::learning::recordedStarts(robot.provenance, robot.library.size(), library_path);
  ASSERT_TRUE(trial_starts.front() && trial_starts.back());
  EXPECT_NEAR(trial_starts.front()->x(), 0.190, 2e-5);  // sweep_driver's position tolerance
  EXPECT_NEAR(trial_starts.back()->x(), 0.130, 2e-5);
  EXPECT_EQ(robot.provenance.parameters.at("starts"), "linear_move_starts");

  // The simulator's own linear moves on the same plant (the robot's controller executing the
  // trapezoid without a command delay), cut with one D as experiment train cuts them.
  const fvs::sim::Scenario scenario = fvs::sim::loadScenario(scenario_file);
  ex::ExperimentRig rig(scenario, urdf,
                        fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(rules)));
  const fvs::learning::TrajectoryLibrary simulated = ex::makeLibrary(
      ex::sortByDeltaF3(ex::recordLinearMoves(rig, scenario.points.learning_starts)), scenario.timing.visual_period);
  ASSERT_EQ(simulated.size(), robot.library.size());
  const double top_step = scenario.motion.max_translation_per_sample;
  for (std::size_t c = 0; c < simulated.size(); ++c)
  {
    const fvs::learning::DesiredTrajectory& a = robot.library.trajectory(c);
    const fvs::learning::DesiredTrajectory& b = simulated.trajectory(c);
    std::printf("linear_moves: class %zu: delta_F3 at D %.1f (simulator %.1f) px^2, F3^D %.1f (%.1f) px^2, D %.1f "
                "(%.1f) mm before T, F3^T %.1f (%.1f) px^2, %zu (%zu) samples\n",
                c, a.delta_f3_at_d, b.delta_f3_at_d, a.f3_at_d, b.f3_at_d, 1e3 * a.distance_to_target.front(),
                1e3 * b.distance_to_target.front(), a.f3_at_t, b.f3_at_t, a.size(), b.size());
    // At rest at T both see the same square.
    EXPECT_NEAR(a.f3_at_t, b.f3_at_t, 2e-3 * b.f3_at_t) << "class " << c;
    // F3^R rises from F3^D to F3^T, both measured by the recording.
    EXPECT_GE(a.f3.front(), a.f3_at_d);
    EXPECT_EQ(a.f3.back(), a.f3_at_t);
  }
  // One D for all: both take it at an image of L1's move, which crosses it at top speed, and the
  // phase of the images to the plan differs by up to a visual sample: the same D within one
  // image's travel at top speed, and so F3^D within one image's area change there.
  const fvs::learning::DesiredTrajectory& l1 = robot.library.trajectory(robot.library.size() - 1);
  const fvs::learning::DesiredTrajectory& sim_l1 = simulated.trajectory(simulated.size() - 1);
  EXPECT_NEAR(l1.distance_to_target.front(), sim_l1.distance_to_target.front(), top_step);
  EXPECT_NEAR(robot.library.fullSpeedF3AtD(), simulated.fullSpeedF3AtD(), sim_l1.delta_f3_at_d);
  // The moves are told apart as in the simulator: the fastest at D (L1) and the slowest (L4)
  // each the same class, with keys that far apart.
  EXPECT_GT(robot.library.deltaF3Keys().back(), 3.0 * robot.library.deltaF3Keys().front());

  // Learnt on that plant in the simulator along the recorded trajectories, from the moves' starts
  // and the initial networks with the plant's learning parameters, the servo arrives from A1..A4.
  ASSERT_EQ(run(retrain + " --mode closed-loop --table " + initial + " --trajectories " + library_path + " --out " +
                trained + " --scenario " + scenario_file + " --urdf " + urdf + " --rules-dir " + rules)
                .status,
            0);
  const std::string servo_out = (dir / "servo").string();
  ASSERT_EQ(run(std::string(EXPERIMENT_TOOL) + " servo --fmfnn " + trained + " --trajectories " + library_path +
                " --scenario " + scenario_file + " --urdf " + urdf + " --rules-dir " + rules + " --out " + servo_out)
                .status,
            0);
  const YAML::Node summary = YAML::LoadFile(servo_out + "/summary.json");
  ASSERT_EQ(summary["runs"].size(), 4u);
  for (const YAML::Node& r : summary["runs"])
  {
    EXPECT_TRUE(r["arrived"].as<bool>()) << r["start"];
    EXPECT_LE(r["final_error_mm"].as<double>(), 1e3 * kTolerance) << r["start"];
  }

  // A recording without linear moves is refused, naming the bag and the topic, and nothing is
  // written.
  const std::string refused_out = (dir / "refused.yaml").string();
  const auto refused = run(std::string(RETRAIN_TOOL) + " --linear-moves --bag " + other_bag + " --trajectories " +
                           identified + " --out " + refused_out);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.output.find(other_bag + ": no linear_move_image message"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(refused_out));
  // So is a recording where a start's only move never came to rest at T (its last image cut out
  // with rosbag filter): the library would lack that class.
  const std::string cut_bag = (dir / "cut.bag").string();
  ASSERT_EQ(run("rosbag filter " + bag + " " + cut_bag +
                " \"not (topic == 'linear_move_image' and m.last and m.start.x > 0.185)\" > /dev/null")
                .status,
            0);
  const auto unfinished = run(std::string(RETRAIN_TOOL) + " --linear-moves --bag " + cut_bag + " --trajectories " +
                              identified + " --out " + refused_out);
  EXPECT_NE(unfinished.status, 0);
  EXPECT_NE(unfinished.output.find("no move from this start ends at rest at T"), std::string::npos)
      << unfinished.output;
  EXPECT_FALSE(fs::exists(refused_out));
  // So is the recording against a library of another visual period (the moves are its samples).
  fvs::learning::TrajectoryLibraryFile other_period = plant_file;
  other_period.plant->visual_period = 0.08;
  other_period.library = fvs::learning::TrajectoryLibrary(0.08, plant_file.library.trajectories());
  const std::string other_period_path = (dir / "other_period.yaml").string();
  fvs::learning::saveTrajectoryLibrary(other_period, other_period_path);
  const auto wrong_period =
      run(retrain + " --linear-moves --trajectories " + other_period_path + " --out " + refused_out);
  EXPECT_NE(wrong_period.status, 0);
  EXPECT_NE(wrong_period.output.find("images every 0.1600 s"), std::string::npos) << wrong_period.output;
  EXPECT_FALSE(fs::exists(refused_out));
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_linear_moves");
  return RUN_ALL_TESTS();
}
