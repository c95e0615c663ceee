// Closed-loop retraining from a bag of reference trajectories: the retrain tool trains in the
// headless simulator along the trajectories of the bag and reproduces `experiment train` with
// the same scenario, seed and options. Also: the committed recording of the playback rostest is
// what its generator makes with the code as it is. No ROS master needed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "../support/run_command.h"

namespace fvs = fuzzy_visual_servo;
namespace fs = std::filesystem;

namespace
{
constexpr double EPS = 1e-12;  // [m / k], weights after the same arithmetic on the same images
const std::string kSource = FVS_SOURCE_DIR;

using fvs::test_support::CommandResult;
using fvs::test_support::runCommand;

class RetrainClosedLoopTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir = fs::temp_directory_path() / ("fvs_retrain_closed_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    common = " --scenario " + kSource + "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf" +
             " --rules-dir " + kSource + "/config/rules";
    const CommandResult trained = runCommand(std::string(EXPERIMENT_TOOL) + " train --trials 2 --date 2026-02-03 --tables-out " +
                                      (dir / "trained").string() + " --out " + (dir / "run").string() + common);
    ASSERT_EQ(trained.status, 0) << trained.output;
  }

  void TearDown() override { fs::remove_all(dir); }

  /// Where each class's learning trials start, in class order, as experiment train finds them.
  std::vector<std::optional<Eigen::Vector3d>> classStarts(const fvs::learning::TrajectoryLibrary& library) const
  {
    const fvs::sim::Scenario scenario = fvs::sim::loadScenario(kSource + "/config/scenario_paper.yaml");
    const auto tables = fvs::estimation::loadEstimatorTables({ kSource + "/config/rules/yaw.yaml",
                                                                kSource + "/config/rules/pitch.yaml",
                                                                kSource + "/config/rules/range.yaml" });
    fvs::experiments::ExperimentRig rig(scenario, kSource + "/urdf/scara.urdf", tables);
    const auto moves =
        fvs::experiments::sortByDeltaF3(fvs::experiments::recordLinearMoves(rig, scenario.points.learning_starts));
    EXPECT_EQ(fvs::experiments::makeLibrary(moves, scenario.timing.visual_period), library);
    std::vector<std::optional<Eigen::Vector3d>> starts;
    for (const Eigen::Vector3d& s :
         fvs::experiments::trainingStarts(rig, library, scenario.points.learning_starts.front()))
      starts.emplace_back(s);
    return starts;
  }

  std::string writeReferenceBag(const fvs::learning::TrajectoryLibraryFile& file,
                                const std::vector<std::optional<Eigen::Vector3d>>& starts) const
  {
    const std::string path = (dir / "reference.bag").string();
    fvs::bag_io::BagWriter writer(path);
    std_msgs::Header header;
    header.stamp = ros::Time(1.0);
    writer.write("/reference_trajectories", header.stamp,
                 fvs::toMsg(file.library, starts, file.name, "trajectories.yaml", header));
    writer.close();
    return path;
  }

  fs::path dir;
  std::string common;
};

TEST_F(RetrainClosedLoopTest, ClosedLoopRetrainingFromABagReproducesExperimentTrain)
{
  const fvs::learning::TrajectoryLibraryFile library =
      fvs::learning::loadTrajectoryLibrary((dir / "trained" / "trajectories.yaml").string());
  const std::string bag = writeReferenceBag(library, classStarts(library.library));
  const std::string table = (dir / "trained" / "fmfnn.yaml").string();
  const std::string out = (dir / "retrained.yaml").string();

  const CommandResult r = runCommand(std::string(RETRAIN_TOOL) + " --bag " + bag + " --table " + table + " --out " + out +
                              " --trials 2 --date 2026-02-03" + common);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("closed-loop"), std::string::npos) << r.output;  // the default without samples
  EXPECT_NE(r.output.find("class 3 trial 2/2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("RMS F3 error, trial 1 -> trial 2"), std::string::npos) << r.output;

  const fvs::learning::FmfnnSet expected = fvs::learning::loadFmfnnSet(table).set;
  const fvs::learning::FmfnnSet retrained = fvs::learning::loadFmfnnSet(out).set;
  ASSERT_EQ(retrained.size(), expected.size());
  for (std::size_t c = 0; c < expected.size(); ++c)
    for (std::size_t i = 0; i < expected.network(c).size(); ++i)
      EXPECT_NEAR(retrained.network(c).weights()[i], expected.network(c).weights()[i], EPS);
  EXPECT_EQ(retrained, expected);  // bit for bit
  EXPECT_EQ(fvs::learning::loadFmfnnSet(out).provenance.parameters.at("retrain_mode"), "closed-loop");
}

TEST_F(RetrainClosedLoopTest, OnlineTrainingInABagRetrainsOpenLoopToTheSameNetworks)
{
  // experiment train --bag records its learning trials; replaying them through Eq. (11) from the
  // networks it started with must give the networks it learned online.
  const fs::path bag = dir / "online.bag";
  const CommandResult trained = runCommand(std::string(EXPERIMENT_TOOL) + " train --trials 2 --date 2026-02-03 --tables-out " +
                                    (dir / "online").string() + " --out " + (dir / "online_run").string() +
                                    " --bag " + bag.string() + common);
  ASSERT_EQ(trained.status, 0) << trained.output;
  const std::string out = (dir / "replayed.yaml").string();
  const CommandResult r = runCommand(std::string(RETRAIN_TOOL) + " --bag " + bag.string() + " --table " +
                              (dir / "online_run" / "initial_fmfnn.yaml").string() + " --out " + out +
                              " --mode open-loop --date 2026-02-03");
  ASSERT_EQ(r.status, 0) << r.output;
  const fvs::learning::FmfnnSet online = fvs::learning::loadFmfnnSet((dir / "online" / "fmfnn.yaml").string()).set;
  const fvs::learning::FmfnnSet replayed = fvs::learning::loadFmfnnSet(out).set;
  ASSERT_EQ(replayed.size(), online.size());
  for (std::size_t c = 0; c < online.size(); ++c)
    for (std::size_t i = 0; i < online.network(c).size(); ++i)
      EXPECT_NEAR(replayed.network(c).weights()[i], online.network(c).weights()[i], EPS);
  EXPECT_EQ(replayed, online);  // bit for bit
  EXPECT_EQ(runCommand("/usr/bin/rosbag info " + bag.string()).status, 0);
}

TEST_F(RetrainClosedLoopTest, ReferenceTrajectoriesWithoutStartsNeedStartsGiven)
{
  const fvs::learning::TrajectoryLibraryFile library =
      fvs::learning::loadTrajectoryLibrary((dir / "trained" / "trajectories.yaml").string());
  const std::string bag = writeReferenceBag(library, {});
  const std::string out = (dir / "retrained.yaml").string();
  const CommandResult r = runCommand(std::string(RETRAIN_TOOL) + " --bag " + bag + " --table " +
                              (dir / "trained" / "fmfnn.yaml").string() + " --out " + out + " --trials 1" + common);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("trajectories[0].start: unknown"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--start"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

std::string readBytes(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A failure here means the estimator, the controller or the scenario changed since the bag was
// made: regenerate it (docs/record_retrain.md, section 4).
TEST(CommittedRecording, PlaybackBagIsWhatItsGeneratorMakes)
{
  const fs::path dir = fs::temp_directory_path() / ("fvs_playback_bag_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path data = kSource + "/test/data";
  const CommandResult r = runCommand(std::string(MAKE_PLAYBACK_BAG) + " --out-dir " + dir.string() + " --rules-dir " +
                              (data / "retrain_playback").string() + " --scenario " + kSource +
                              "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(readBytes(dir / "retrain_playback.bag"), readBytes(data / "retrain_playback.bag"));
  EXPECT_LT(fs::file_size(data / "retrain_playback.bag"), 1000000u);
  fs::remove_all(dir);
}

}  // namespace
