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

/// `experiment benchmark --track` (issue 22, "tracking in any direction"): seeded motions of the
/// square, each from the scenario's tracking start in a direction drawn uniformly on the sphere
/// at a speed drawn uniformly in [speed_min, speed_max], for `duration`, with the camera starting
/// at rest at T relative to the square.
struct TrackingEnvelope
{
  double speed_min = 0.001;  ///< [m/s]
  double speed_max = 0.005;  ///< [m/s]
  double duration = 12.0;    ///< how long the square moves [s]
};

/// The motions of a tracking benchmark and what it took to draw them.
struct TrackingMotions
{
  std::vector<TrackingOptions> motions;
  /// Draws refused: the camera out of reach or the square not in view at the motion's start or end.
  std::size_t redrawn = 0;
};

/// `count` motions from `base` (its object start, yaw and extra samples) drawn from a
/// std::mt19937_64 seeded with `seed`, as drawBenchmarkStarts() draws (the same on every
/// platform). A motion whose start or end pose of T the rig refuses is drawn again and counted.
/// @throws std::invalid_argument for an envelope that is not 0 < speed_min <= speed_max, a
///         duration that is not > 0, a count above kMaxBenchmarkStarts, or 1000 refused draws in a row.
TrackingMotions drawTrackingMotions(ExperimentRig& rig, const TrackingOptions& base, const TrackingEnvelope& envelope,
                                    std::size_t count, std::uint64_t seed);

/// One controller tracking one motion.
struct TrackingRun
{
  std::size_t motion_index = 0;  ///< 0-based, in drawing order
  std::string controller;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< of the square's motion, unit
  double speed = 0.0;                                   ///< [m/s]
  /// Seen in every image and with samples in the steady state (the second half of the motion).
  bool tracked = false;
  double steady_error = 0.0;    ///< mean camera-to-desired distance in the steady state [m]
  double steady_error_y = 0.0;  ///< its mean along the camera's Y axis (TrackingResult::steadyStateErrorY()) [m]
  double steady_error_max = 0.0;  ///< [m]
  std::size_t lost_samples = 0;
};

/// One controller over every motion: the steady errors over the runs it tracked.
struct TrackingStatistics
{
  std::string controller;
  std::size_t motions = 0, tracked = 0;
  double y_median = 0.0, y_p90 = 0.0;          ///< [m]; NaN with nothing tracked
  double error_median = 0.0, error_p90 = 0.0;  ///< [m]
  double error_max = 0.0;                      ///< the largest steady-state distance of any run [m]
};

struct TrackingBenchmarkResult
{
  TrackingMotions motions;
  TrackingEnvelope envelope;
  std::vector<TrackingRun> runs;  ///< motions outermost, controllers in the order given
  std::vector<TrackingStatistics> controllers;
};

/// Every controller on every motion (TaughtControllers::track()).
TrackingBenchmarkResult runTrackingBenchmark(TaughtControllers& controllers, const TrackingMotions& motions,
                                             const TrackingEnvelope& envelope,
                                             const BenchmarkProgress& progress = BenchmarkProgress());

/// summary.json of a tracking benchmark: `settings`, `seed`, `motions`, `redrawn`, the envelope
/// (`speed_min_mm_s`, `speed_max_mm_s`, `duration_s`) and a list `controllers`, each with
/// `controller`, `motions`, `tracked`, `steady_error_y_median_mm`, `steady_error_y_p90_mm`,
/// `steady_error_median_mm`, `steady_error_p90_mm`, `steady_error_max_mm`.
std::string trackingBenchmarkSummaryJson(const TrackingBenchmarkResult& result, std::uint64_t seed,
                                         const RunSettings& settings);

/// The table of benchmark.md for --track: one row per controller.
std::string trackingBenchmarkMarkdown(const TrackingBenchmarkResult& result, std::uint64_t seed);

/// One line per run: motion, controller, direction, speed, tracked, steady errors, lost samples.
std::string formatTrackingBenchmarkCsv(const TrackingBenchmarkResult& result);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_BENCHMARK_H
