#ifndef FUZZY_VISUAL_SERVO_TEST_SUPPORT_PAPER_RIG_H
#define FUZZY_VISUAL_SERVO_TEST_SUPPORT_PAPER_RIG_H

// The headless rig of the paper's scenario with the shipped rule tables, for the gtests that
// servo, track or render through it. Needs FVS_SOURCE_DIR (the package's source folder).
#include <memory>
#include <string>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fuzzy_visual_servo
{
namespace test_support
{
/// config/rules/ of the package.
inline std::string shippedRulesDir()
{
  return std::string(FVS_SOURCE_DIR) + "/config/rules/";
}

/// The rig of a scenario, urdf/scara.urdf and the shipped yaw, pitch and range tables.
inline std::unique_ptr<experiments::ExperimentRig> makeRig(const sim::Scenario& scenario)
{
  const std::string source = FVS_SOURCE_DIR, rules = shippedRulesDir();
  return std::make_unique<experiments::ExperimentRig>(
      scenario, source + "/urdf/scara.urdf",
      estimation::loadEstimatorTables({ rules + "yaw.yaml", rules + "pitch.yaml", rules + "range.yaml" }));
}

/// config/scenario_paper.yaml.
inline std::unique_ptr<experiments::ExperimentRig> makePaperRig()
{
  return makeRig(sim::loadScenario(std::string(FVS_SOURCE_DIR) + "/config/scenario_paper.yaml"));
}

/// config/scenario_free_camera.yaml: the six-DOF camera.
inline std::unique_ptr<experiments::ExperimentRig> makeFreeCameraRig()
{
  return makeRig(sim::loadScenario(std::string(FVS_SOURCE_DIR) + "/config/scenario_free_camera.yaml"));
}

}  // namespace test_support
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TEST_SUPPORT_PAPER_RIG_H
