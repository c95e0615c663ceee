// record_sweep.launch -> calibrate --bag (test/ros/calibration_sweep.test): the rule tables made
// from the simulated SCARA's sweep, driven by camera_twist and recorded with its images and TF,
// are the simulator's own calibration within 1 % (issue 24's goal): every output value within
// 1 % of the simulator's, every rule centre within 1 % of the span of the centres.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "../support/run_command.h"
#include "recorded_sweep_test.h"

namespace fs = std::filesystem;
namespace fvs = fuzzy_visual_servo;

class CalibrationSweep : public fvs::test_support::RecordedSweepTest
{
protected:
  CalibrationSweep() : RecordedSweepTest("fvs_calibration_sweep") {}
};

TEST_F(CalibrationSweep, TablesFromTheRecordedSweepAreTheSimulatorsWithinOnePercent)
{
  const std::string sweep = pnh.param<std::string>("sweep_options", "");
  awaitClosedBag("sweeps");
  if (HasFatalFailure())
    return;
  const fs::path dir = directory;
  fs::create_directories(dir / "bag");
  fs::create_directories(dir / "simulator");
  const std::string tool = std::string(CALIBRATE_TOOL) + " --date 2026-01-01 " + sweep + " --out-dir ";
  const auto from_bag = fvs::test_support::runCommand(tool + (dir / "bag").string() + " --bag " + bag);
  ASSERT_EQ(from_bag.status, 0) << from_bag.output;
  const auto in_simulator = fvs::test_support::runCommand(tool + (dir / "simulator").string());
  ASSERT_EQ(in_simulator.status, 0) << in_simulator.output;
  std::cout << from_bag.output;

  for (const char* name : { "yaw", "pitch", "range" })
  {
    SCOPED_TRACE(name);
    const fvs::io::RuleTable recorded = fvs::io::loadRuleTable((dir / "bag" / (std::string(name) + ".yaml")).string());
    const fvs::io::RuleTable simulated =
        fvs::io::loadRuleTable((dir / "simulator" / (std::string(name) + ".yaml")).string());
    const auto& rc = recorded.table.centres();
    const auto& sc = simulated.table.centres();
    const auto& ro = recorded.table.outputs();
    const auto& so = simulated.table.outputs();
    ASSERT_EQ(rc.size(), sc.size());
    const double span = sc.back() - sc.front();
    double worst_centre = 0.0, worst_output = 0.0;
    for (std::size_t i = 0; i < sc.size(); ++i)
    {
      worst_centre = std::max(worst_centre, std::abs(rc[i] - sc[i]) / span);
      if (std::abs(so[i]) > 1e-9)
        worst_output = std::max(worst_output, std::abs(ro[i] - so[i]) / std::abs(so[i]));
    }
    RecordProperty(std::string(name) + "_worst_centre_ppm", std::to_string(int(std::lround(1e6 * worst_centre))));
    RecordProperty(std::string(name) + "_worst_output_ppm", std::to_string(int(std::lround(1e6 * worst_output))));
    EXPECT_LE(worst_centre, 0.01);
    EXPECT_LE(worst_output, 0.01);
    // The camera the tables are for is the recording's.
    EXPECT_EQ(recorded.provenance.parameters.at("camera_fy"), simulated.provenance.parameters.at("camera_fy"));
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_calibration_sweep");
  return RUN_ALL_TESTS();
}
