// The estimator against the simulator: the shipped tables are what the calibrate tool makes,
// byte for byte, and estimates on the simulator's noisy images meet the accuracy goals.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include "fuzzy_visual_servo/estimation/sim_calibration.h"

namespace fvs = fuzzy_visual_servo;
namespace fs = std::filesystem;

namespace
{
const std::string kSource = FVS_SOURCE_DIR;

std::string slurp(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(EstimationInSimulator, CalibrateToolReproducesShippedTablesByteForByte)
{
  const fs::path out = fs::temp_directory_path() / ("fvs_calibrate_" + std::to_string(::getpid()));
  fs::create_directories(out);
  const std::string date = fvs::io::loadRuleTable(kSource + "/config/rules/yaw.yaml").provenance.date;
  const std::string command = std::string(CALIBRATE_TOOL) + " --fll --out-dir " + out.string() + " --date " + date +
                              " --scenario " + kSource + "/config/scenario_paper.yaml --urdf " + kSource +
                              "/urdf/scara.urdf > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* file : { "yaw.yaml", "pitch.yaml", "range.yaml", "yaw.fll", "pitch.fll", "range.fll" })
    EXPECT_EQ(slurp(out / file), slurp(fs::path(kSource) / "config/rules" / file)) << file;
  fs::remove_all(out);
}

TEST(EstimationInSimulator, ACalibrationThatCannotWriteItsTablesReplacesNoneOfThem)
{
  // Issue 26, a full disk: the three tables belong together, so when the third cannot be written
  // none of the old set is replaced; a message names the file, the exit status is 1, and no
  // temporary file stays behind.
  const fs::path out = fs::temp_directory_path() / ("fvs_calibrate_full_" + std::to_string(::getpid()));
  fs::create_directories(out);
  for (const char* file : { "yaw.yaml", "pitch.yaml", "range.yaml" })
    fs::copy_file(fs::path(kSource) / "config/rules" / file, out / file);
  const std::string command = "bash -c \"trap '' XFSZ; ulimit -f 2; exec " + std::string(CALIBRATE_TOOL) +
                              " --out-dir " + out.string() + " --date 2020-01-01 --scenario " + kSource +
                              "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf\" 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe))
    output += buffer;
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("range.yaml: cannot write temporary file"), std::string::npos) << output;
  for (const char* file : { "yaw.yaml", "pitch.yaml", "range.yaml" })
    EXPECT_EQ(slurp(out / file), slurp(fs::path(kSource) / "config/rules" / file)) << file;
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(out))
    entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 3u) << "no temporary file left";
  fs::remove_all(out);
}

TEST(EstimationInSimulator, ShippedTablesMeetAccuracyGoalsOnNoisyImages)
{
  fvs::sim::ScaraSimulator simulator(fvs::sim::loadScenario(kSource + "/config/scenario_paper.yaml"),
                                     kSource + "/urdf/scara.urdf");
  ASSERT_GT(simulator.scenario().render.noise_sigma, 0.0);
  const std::string rules = kSource + "/config/rules/";
  const auto tables = fvs::estimation::loadEstimatorTables({ rules + "yaw.yaml", rules + "pitch.yaml", rules + "range.yaml" });
  const auto grid = fvs::estimation::accuracyGrid(20.0 * M_PI / 180.0, 0.15, 0.35, 4);
  const auto report = fvs::estimation::measureAccuracy(simulator, tables, grid, fvs::features::QuadDetectorConfig());
  EXPECT_EQ(report.views, grid.size());  // every view of the grid is reachable and seen
  EXPECT_LE(report.fuzzy_yaw_deg.median, 0.5);
  EXPECT_LE(report.fuzzy_range_percent.median, 1.0);
  // The off-axis size correction is what makes the range goal: the printed Eq. (17) misses it.
  EXPECT_LT(report.fuzzy_range_percent.p95, report.paper_range_percent.p95);
}

TEST(EstimationInSimulator, ThePitchTableMeetsThePitchGoalOnPitchedViews)
{
  // Issue 12: the pitch table measured the way the yaw table is, on views with the square
  // pitched within +-20 deg; median <= 0.5 deg.
  fvs::sim::ScaraSimulator simulator(fvs::sim::loadScenario(kSource + "/config/scenario_paper.yaml"),
                                     kSource + "/urdf/scara.urdf");
  const std::string rules = kSource + "/config/rules/";
  const auto grid = fvs::estimation::accuracyGrid(20.0 * M_PI / 180.0, 0.15, 0.35, 4, 20.0 * M_PI / 180.0);
  ASSERT_EQ(grid.size(), 2u * 4 * 4 * 4 * 3);
  const auto tables = fvs::estimation::loadEstimatorTables({ rules + "yaw.yaml", rules + "pitch.yaml", rules + "range.yaml" });
  const auto report = fvs::estimation::measureAccuracy(simulator, tables, grid, fvs::features::QuadDetectorConfig());
  EXPECT_EQ(report.views, grid.size());
  EXPECT_LE(report.fuzzy_pitch_deg.median, 0.5);
  EXPECT_LE(report.fuzzy_pitch_deg.max, 1.0);
  // The metric can fail: pitched beyond the table's calibrated range (+-25 deg), its outermost
  // rule is all it can say.
  const auto beyond = fvs::estimation::accuracyGrid(0.0, 0.20, 0.30, 3, 35.0 * M_PI / 180.0);
  const auto bad = fvs::estimation::measureAccuracy(simulator, tables, beyond, fvs::features::QuadDetectorConfig());
  ASSERT_GT(bad.views, 0u);
  EXPECT_GT(bad.fuzzy_pitch_deg.max, 5.0);
}

}  // namespace
