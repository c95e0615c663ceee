#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_PLANT_GRID_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_PLANT_GRID_H
// `experiment plants` (issue 22): a grid of plants (visual period x command delay x lag pole),
// each trained with `experiment train`'s defaults and benchmarked from seeded starts; its table
// and summary.json. The orchestration is the tool's; the grid, the scenarios and the reports here.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/common/plant.h"
#include "fuzzy_visual_servo/experiments/benchmark.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"
#include "fuzzy_visual_servo/learning/plant_identification.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// The plants of the grid, periods outermost, then delays, then lags: each is `base` with that
/// visual period, command delay and lag pole (translations and rotations alike), and per-sample
/// limits scaled by period / base period, so that the speeds per second stay the base's.
/// @throws std::invalid_argument for an empty list, or a plant findPlantProblem() refuses
///         (naming the field and the value).
std::vector<Plant> plantGrid(const Plant& base, const std::vector<double>& visual_periods,
                             const std::vector<int>& command_delays, const std::vector<double>& lag_poles);

/// A short name for a plant of the grid, usable as a folder: "T0.16_d1_a6.5".
std::string plantName(const Plant& plant);

/// The scenario of `plant`: it `extends` base_scenario (an absolute path) and sets the plant's
/// timing and motion fields, every other field the base's.
std::string plantScenarioYaml(const std::string& base_scenario, const Plant& plant);

/// One plant of the grid: what training found and what the benchmark measured.
struct PlantGridRow
{
  Plant plant;
  /// Empty when training and the benchmark ran; else why not (the plant's row says it).
  std::string failure;
  learning::PlantIdentification identified;
  learning::LearningParameters learning;
  std::size_t trials_to_converge = 0;      ///< 0: a class did not converge
  double worst_final_rms_percent = 0.0;    ///< the classes' last frozen-run RMS, worst [% of F3^T]
  std::vector<ControllerBenchmark> controllers;
};

/// The table of plants.md: one row per plant, the identified plant, Eq. (11)'s parameters,
/// training's convergence, then per controller successes with the Wilson interval, median / p90
/// samples and the largest overshoot.
std::string plantGridMarkdown(const std::vector<PlantGridRow>& rows, std::size_t starts, std::uint64_t seed);

/// summary.json: `settings`, `seed`, `starts` and a list `plants`, each with the plant's fields
/// (visual_period_s, command_delay_samples, lag_pole_per_s), `failure` (null when none),
/// `identified` (command_delay_samples, lag_pole_per_s, residual), `credit_delay`, `eta`,
/// `trials_to_converge` (null: never), `worst_final_rms_percent` and `controllers` as
/// `experiment benchmark` writes them (without the thirds).
std::string plantGridSummaryJson(const std::vector<PlantGridRow>& rows, std::size_t starts, std::uint64_t seed,
                                 const RunSettings& settings);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_PLANT_GRID_H
