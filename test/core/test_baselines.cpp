// ViSP's classic servos beside the fuzzy one (`experiment compare`, issue 12): every baseline is
// set up so that it converges, none asks for an axis the SCARA lacks, and the comparison's
// metrics can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "fuzzy_visual_servo/baselines/visp_baseline.h"
#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/comparison.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "../support/run_command.h"
#include "../support/temp_dir_test.h"
#include "../support/paper_rig.h"

namespace fuzzy_visual_servo
{
namespace
{
using namespace experiments;
const std::string kSource = FVS_SOURCE_DIR;
const std::string kRules = kSource + "/config/rules/";

class BaselinesTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    rig = test_support::makePaperRig();
    learned = learning::loadFmfnnSet(kRules + "fmfnn.yaml");
    library = learning::loadTrajectoryLibrary(kRules + "trajectories.yaml").library;
  }

  control::ServoParameters law(const char* name) const
  {
    return control::applyLawFile(kSource + "/config/law_" + std::string(name) + ".yaml",
                                 rig->servoParameters(library->fullSpeedF3AtD()));
  }

  std::vector<ComparisonRun> compare(const std::vector<std::string>& names, const Eigen::Vector3d& start,
                                     const ComparisonOptions& options = ComparisonOptions())
  {
    std::vector<ComparedController> controllers;
    for (const std::string& n : names)
      controllers.push_back(comparedController(n, law("paper"), law("predictive")));
    return runComparison(*rig, controllers, { { start, 0.0 } }, learned->set, *library, options);
  }

  Eigen::Vector3d a1() const { return rig->scenario().points.test_starts.front(); }

  std::unique_ptr<ExperimentRig> rig;
  std::optional<learning::FmfnnSetFile> learned;
  std::optional<learning::TrajectoryLibrary> library;
};

TEST_F(BaselinesTest, EveryControllerArrivesFromA1AndNoneAsksForAnAxisTheScaraLacks)
{
  const std::vector<std::string> names = { "fuzzy-predictive", "fuzzy-paper", "ibvs",           "ibvs-desired",
                                           "ibvs-adaptive",    "pbvs",        "ibvs-true-depth" };
  const std::vector<ComparisonRun> runs = compare(names, a1());
  ASSERT_EQ(runs.size(), names.size());
  for (const ComparisonRun& r : runs)
  {
    SCOPED_TRACE(r.controller);
    EXPECT_TRUE(r.arrived);
    EXPECT_LE(r.final_error, 0.0005);
    EXPECT_GE(r.path_ratio, 1.0 - 1e-9);  // no path is shorter than the straight line
    // Masked in the task itself (eJe), not afterwards: pitch and roll are exactly zero.
    EXPECT_EQ(r.largest_unactuated_rotation, 0.0);
    for (const ComparedSample& s : r.samples)
      ASSERT_TRUE(s.command.allFinite());
    if (r.controller.rfind("fuzzy", 0) != 0)
    {
      EXPECT_GT(r.control_law_us_median, 0.0);
      EXPECT_LE(r.control_law_us_median, r.compute_us_median);
    }
  }
}

TEST_F(BaselinesTest, OnTheFreeCameraIbvsUsesAllSixAxesAndArrivesBesideTheFuzzyServo)
{
  // The same comparison on the six-DOF camera (config/scenario_free_camera.yaml), from A1 turned
  // in all three angles: the baselines' task then selects all six axes.
  rig = test_support::makeFreeCameraRig();
  std::vector<ComparedController> controllers;
  for (const char* n : { "fuzzy-predictive", "ibvs" })
    controllers.push_back(comparedController(n, law("paper"), law("predictive")));
  const sim::CameraPose start = testStarts(rig->scenario()).front();
  ASSERT_GT(std::abs(start.roll), 0.1);
  const std::vector<ComparisonRun> runs = runComparison(*rig, controllers, { start }, learned->set, *library);
  ASSERT_EQ(runs.size(), 2u);
  for (const ComparisonRun& r : runs)
  {
    SCOPED_TRACE(r.controller);
    EXPECT_EQ(r.robot, sim::RobotKind::FreeCamera);
    EXPECT_TRUE(r.arrived);
    EXPECT_LE(r.final_error, 0.0005);
    EXPECT_LE(r.final_angle_error, 0.3 * M_PI / 180.0);
    EXPECT_EQ(r.start_roll, start.roll);
    double largest_roll = 0.0;
    for (const ComparedSample& s : r.samples)
      largest_roll = std::max(largest_roll, std::abs(s.command.rotation.z()));
    EXPECT_GT(largest_roll, 0.01);  // roll is commanded (on the SCARA it is exactly 0)
  }
}

TEST_F(BaselinesTest, AGainBeyondWhatTheDelayedLagAllowsDoesNotArrive)
{
  // The metric can fail: IBVS at 8/s (1.3 per visual sample, with a sample of command delay and
  // the robot's lag) oscillates, and a run cut at 10 samples cannot arrive from A1 (125 mm).
  ComparisonOptions unstable;
  unstable.gains.ibvs = 8.0;
  unstable.max_samples = 150;
  EXPECT_FALSE(compare({ "ibvs" }, a1(), unstable).front().arrived);
  ComparisonOptions short_run;
  short_run.max_samples = 10;
  const ComparisonRun cut = compare({ "ibvs" }, a1(), short_run).front();
  EXPECT_FALSE(cut.arrived);
  EXPECT_EQ(cut.samples_to_arrive, 0u);
  EXPECT_GT(cut.final_error, 0.01);
}

TEST_F(BaselinesTest, PbvsPoseFromTheCornersIsTheSquaresPose)
{
  // At T, IPPE on the detected corners finds the square where the simulator put it.
  const sim::CameraPose t = rig->desiredCameraPose();
  rig->placeCamera(t.position, t.yaw);
  const Observation o = rig->observe();
  ASSERT_TRUE(o.features.valid);
  const Eigen::Isometry3d estimated = estimation::squarePoseFromCorners(o.features, rig->scenario().object.side);
  const Eigen::Isometry3d truth = rig->simulator().cameraOpticalPose().inverse() * rig->simulator().objectPose();
  EXPECT_LT((estimated.translation() - truth.translation()).norm(), 0.001);
  EXPECT_LT(Eigen::AngleAxisd(estimated.linear().transpose() * truth.linear()).angle(), 2.0 * M_PI / 180.0);
}

TEST(BaselineSpecTest, NamesParseAndUnknownOnesAreRefusedNamingTheKnown)
{
  for (const std::string& n : baselines::BaselineSpec::names())
    EXPECT_EQ(baselines::BaselineSpec::parse(n).name, n);
  try
  {
    baselines::BaselineSpec::parse("ibvs-magic");
    FAIL();
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("ibvs-magic"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("pbvs"), std::string::npos);
  }
  EXPECT_THROW(baselines::VispBaseline(baselines::BaselineSpec::parse("ibvs"), baselines::BaselineGains(),
                                       baselines::RobotAxes::scara(), 0.0, 0.16),
               std::invalid_argument);
  baselines::BaselineGains bad;
  bad.ibvs = std::nan("");
  EXPECT_THROW(baselines::VispBaseline(baselines::BaselineSpec::parse("ibvs"), bad, baselines::RobotAxes::scara(),
                                       0.04, 0.16),
               std::invalid_argument);
}

TEST(JudgeRunTest, ArrivalIsFromTheLastSampleBeyondTheToleranceOn)
{
  ComparisonRun run;
  run.start = Eigen::Vector3d(0.0, 0.0, 0.0);
  run.target = Eigen::Vector3d(0.1, 0.0, 0.0);
  const double errors[] = { 0.1, 0.05, 0.0004, 0.0006, 0.0003, 0.0002 };
  for (std::size_t i = 0; i < 6; ++i)
  {
    ComparedSample s;
    s.index = i + 1;
    s.error = errors[i];
    s.camera.position = run.target - Eigen::Vector3d(errors[i], 0.0, 0.0);
    run.samples.push_back(s);
  }
  judgeRun(run, ComparisonOptions());
  EXPECT_TRUE(run.arrived);
  EXPECT_EQ(run.samples_to_arrive, 5u);  // sample 4 was beyond again
  EXPECT_NEAR(run.path_ratio, 1.002, 1e-9);  // 0.1002 m: sample 4 stepped back 0.2 mm
  EXPECT_NEAR(run.max_deviation, 0.0, 1e-12);
  run.samples.back().error = 0.001;
  judgeRun(run, ComparisonOptions());
  EXPECT_FALSE(run.arrived);
}

class CompareToolTest : public test_support::TempDirTest
{
protected:
  CompareToolTest() : TempDirTest("fvs_compare") {}
};

TEST_F(CompareToolTest, PrintsTheTableAndWritesASummaryWithOneRunPerControllerAndStart)
{
  const std::string out = path("cmp");
  const std::string inputs = " --scenario " + kSource + "/config/scenario_paper.yaml --urdf " + kSource +
                             "/urdf/scara.urdf --rules-dir " + kRules + " --laws-dir " + kSource + "/config --fmfnn " +
                             kRules + "fmfnn.yaml --trajectories " + kRules + "trajectories.yaml";
  const test_support::CommandResult r = test_support::runCommand(
      std::string(EXPERIMENT_TOOL) + " compare --start 0.13,0.585,0.108 --controllers fuzzy-predictive,ibvs,pbvs --out " +
      out + inputs);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| (13.00, 58.50, 10.80) | pbvs |"), std::string::npos) << r.output;
  std::ifstream summary(out + "/summary.json");
  const std::string json((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  for (const char* field : { "\"controller\"", "\"samples_to_arrive\"", "\"final_error_mm\"", "\"max_deviation_mm\"",
                             "\"path_ratio\"", "\"compute_us_per_iteration\"" })
    EXPECT_NE(json.find(field), std::string::npos) << field;
  for (const char* file : { "compare.md", "compare_1_fuzzy-predictive.csv", "compare_1_ibvs.csv", "compare_1_pbvs.csv" })
    EXPECT_TRUE(std::filesystem::is_regular_file(out + "/" + file)) << file;
  const test_support::CommandResult bad = test_support::runCommand(
      std::string(EXPERIMENT_TOOL) + " compare --controllers ibvs,visp-magic --out " + path("bad") + inputs);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--controllers: unknown controller 'visp-magic'"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(path("bad")));
}

}  // namespace
}  // namespace fuzzy_visual_servo
