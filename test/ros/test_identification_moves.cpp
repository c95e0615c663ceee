// record_sweep.launch sweeps:=false -> retrain --identify (test/ros/identification_moves.test): the
// identification moves driven by camera_twist on a simulated plant with two samples of command
// delay and a 3 1/s lag, recorded with their images, give that plant from the images alone: the
// delay exact and the lag pole within 10 % (issue 22's identification goal), written into a copy
// of the trajectory library with everything else of it kept.
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "../support/run_command.h"
#include "recorded_sweep_test.h"

namespace fs = std::filesystem;
namespace fvs = fuzzy_visual_servo;

class IdentificationMoves : public fvs::test_support::RecordedSweepTest
{
protected:
  IdentificationMoves() : RecordedSweepTest("fvs_identification") {}
};

TEST_F(IdentificationMoves, RetrainIdentifiesTheRecordedPlantFromItsImages)
{
  const std::string trajectories = pnh.param<std::string>("trajectories", "");
  const std::string other_bag = pnh.param<std::string>("other_bag", "");
  awaitClosedBag("identification moves");
  if (HasFatalFailure())
    return;
  const fs::path dir = directory;
  const std::string out = (dir / "trajectories.yaml").string();
  const std::string tool = std::string(RETRAIN_TOOL) + " --identify --date 2026-01-01 --trajectories " + trajectories;
  const auto identified = fvs::test_support::runCommand(tool + " --bag " + bag + " --out " + out);
  ASSERT_EQ(identified.status, 0) << identified.output;
  std::cout << identified.output;

  const fvs::learning::TrajectoryLibraryFile before = fvs::learning::loadTrajectoryLibrary(trajectories);
  const fvs::learning::TrajectoryLibraryFile after = fvs::learning::loadTrajectoryLibrary(out);
  ASSERT_TRUE(after.plant.has_value());
  EXPECT_EQ(after.plant->command_delay_samples, 2);
  EXPECT_NEAR(after.plant->lag_pole, 3.0, 0.3);
  RecordProperty("lag_pole_per_s", std::to_string(after.plant->lag_pole));
  // The rest of the library is the one it was given: the robot's specification and F3^R.
  ASSERT_TRUE(before.plant.has_value());
  EXPECT_EQ(after.plant->visual_period, before.plant->visual_period);
  EXPECT_EQ(after.plant->rotation_lag_pole, before.plant->rotation_lag_pole);
  EXPECT_EQ(after.plant->max_translation, before.plant->max_translation);
  EXPECT_TRUE(after.library == before.library);
  EXPECT_EQ(after.provenance.parameters.at("identification_bags"), fs::path(bag).filename().string());

  // A recording without identification moves is refused, naming the bag and the topic, and
  // nothing is written.
  const std::string refused_out = (dir / "refused.yaml").string();
  const auto refused = fvs::test_support::runCommand(tool + " --bag " + other_bag + " --out " + refused_out);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.output.find(other_bag + ": no identification_command message"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(refused_out));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_identification_moves");
  return RUN_ALL_TESTS();
}
