#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_BENCHMARK_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_BENCHMARK_H

// `experiment benchmark`: every controller of the comparison from the same N seeded random
// starts, drawn in the scenario's `benchmark:` envelope, on the same plant; success rates with
// their 95 % Wilson intervals, samples and errors, and the same split in thirds by distance.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/experiments/comparison.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// A binomial proportion's confidence interval.
struct WilsonInterval
{
  double low = 0.0;
  double high = 0.0;
};

/// z of a two-sided 95 % interval.
constexpr double kWilsonZ95 = 1.959963984540054;

/// Wilson's score interval for `successes` of `trials` (0 of 0: [0, 1]).
/// @throws std::invalid_argument when successes > trials.
WilsonInterval wilsonInterval(std::size_t successes, std::size_t trials, double z = kWilsonZ95);

/// The starts of a benchmark and what it took to draw them.
struct BenchmarkStarts
{
  std::vector<sim::CameraPose> poses;
  std::size_t redrawn_not_in_view = 0;   ///< draws refused: the square not wholly in the image
  std::size_t redrawn_out_of_reach = 0;  ///< draws refused: outside the robot's workspace
};

/// The largest number of starts one benchmark draws (`--starts`).
constexpr std::size_t kMaxBenchmarkStarts = 100000;

/// `count` starts, each coordinate uniform in the envelope's range, from a std::mt19937_64
/// seeded with `seed` (its 53 high bits per number: the same starts on every platform). A draw
/// the rig refuses (ExperimentRig::placeCamera: out of reach, square not wholly in view) is
/// drawn again and counted.
/// @throws std::invalid_argument when count exceeds kMaxBenchmarkStarts, or when 1000 draws in a
///         row are refused (an envelope that holds almost no usable start).
BenchmarkStarts drawBenchmarkStarts(ExperimentRig& rig, const sim::BenchmarkEnvelope& envelope, std::size_t count,
                                    std::uint64_t seed);

/// How a run is judged.
struct BenchmarkOptions
{
  double position_tolerance = kTrueArrivalTolerance;  ///< ground truth at the end [m]
  double angle_tolerance = 0.3 * 3.14159265358979323846 / 180.0;  ///< ground truth at the end, free camera [rad]
  ComparisonOptions comparison;                  ///< how each run is bounded and the baselines' gains
};

/// What became of one run.
enum class BenchmarkVerdict
{
  Success,       ///< the controller's arrival rule held and the ground truth agrees
  FalseArrival,  ///< the controller said it arrived, the ground truth says it is not there
  NotArrived,    ///< the controller never said it arrived within the sample limit
};
std::string toString(BenchmarkVerdict verdict);

/// One controller from one start.
struct BenchmarkRun
{
  std::size_t start_index = 0;      ///< 0-based, in drawing order
  std::string controller;
  sim::CameraPose start;
  double distance_to_target = 0.0;  ///< start to T [m]
  BenchmarkVerdict verdict = BenchmarkVerdict::NotArrived;
  /// First sample from which the camera stays within the position tolerance of T by the ground
  /// truth (0 when it does not): one measure for every controller.
  std::size_t samples = 0;
  std::size_t samples_run = 0;       ///< samples the run took in all
  double final_error = 0.0;          ///< [m]
  double final_angle_error = 0.0;    ///< largest of yaw, pitch, roll [rad]
  /// Furthest the camera went past T toward the square, along T's line of sight to the
  /// square's centre (0 when it never did) [m].
  double overshoot = 0.0;

  bool success() const { return verdict == BenchmarkVerdict::Success; }
};

/// The statistics of a set of runs (one controller, all starts or a third of them).
struct BenchmarkStatistics
{
  std::size_t starts = 0;
  std::size_t successes = 0;
  std::size_t false_arrivals = 0;
  double success_rate = 0.0;
  WilsonInterval wilson;
  /// Over the successful runs (NaN when there is none).
  double samples_median = 0.0, samples_p90 = 0.0, samples_max = 0.0;
  /// Over all runs [m].
  double final_error_median = 0.0, final_error_max = 0.0, overshoot_max = 0.0;
  double distance_min = 0.0, distance_max = 0.0;  ///< of the starts [m]
};

/// Nearest-rank statistics of `runs`.
BenchmarkStatistics benchmarkStatistics(const std::vector<const BenchmarkRun*>& runs);

/// One controller's results: all its runs, and the runs split in thirds by distance to T
/// (nearest first; the starts sorted by distance, thirds as equal as they divide).
struct ControllerBenchmark
{
  std::string controller;
  BenchmarkStatistics all;
  std::vector<BenchmarkStatistics> thirds;
};

struct BenchmarkResult
{
  BenchmarkStarts starts;
  bool angles_judged = false;  ///< the free camera's: success needs the angle tolerance too
  std::vector<BenchmarkRun> runs;  ///< starts outermost, controllers in the order given
  std::vector<ControllerBenchmark> controllers;
};

/// Called after each start with (starts done, starts in all).
using BenchmarkProgress = std::function<void(std::size_t, std::size_t)>;

/// Every controller from every start on the rig as it is (its plant, its faults).
BenchmarkResult runBenchmark(ExperimentRig& rig, TaughtControllers& controllers, const BenchmarkStarts& starts,
                             const BenchmarkOptions& options, const BenchmarkProgress& progress = BenchmarkProgress());

/// The verdict and measures of a judged comparison run, started `start_index`-th.
BenchmarkRun judgeBenchmarkRun(const ComparisonRun& run, std::size_t start_index, const sim::Scenario& scenario,
                               const BenchmarkOptions& options);

/// summary.json: `settings`, `seed`, `redrawn_not_in_view`, `redrawn_out_of_reach`, the
/// tolerances, and a list `controllers`, each with `controller`, `starts`, `successes`,
/// `success_rate`, `wilson_low`, `wilson_high`, `false_arrivals`, `samples_median`,
/// `samples_p90`, `samples_max`, `final_error_median_mm`, `final_error_max_mm`,
/// `overshoot_max_mm` and `by_distance` (the same for each third, with `distance_min_mm`,
/// `distance_max_mm`). No wall-clock figure: the same seed gives the same bytes.
std::string benchmarkSummaryJson(const BenchmarkResult& result, std::uint64_t seed, const BenchmarkOptions& options,
                                 const RunSettings& settings);
/// The table of benchmark.md: one row per controller, then one per controller and third.
std::string benchmarkMarkdown(const BenchmarkResult& result, std::uint64_t seed, const BenchmarkOptions& options);
/// One line per run: start, controller, start pose, distance, verdict, samples, errors.
std::string formatBenchmarkCsv(const BenchmarkResult& result);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_BENCHMARK_H
