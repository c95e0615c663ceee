#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_COMPARISON_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_COMPARISON_H

// `experiment compare`: the fuzzy/FMFNN servo beside ViSP's classic controllers on the same
// simulated robot, camera, target, pipeline and clocks.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/baselines/visp_baseline.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// One controller of the comparison: a fuzzy law (with its parameters) or a ViSP baseline.
struct ComparedController
{
  std::string name;  ///< "fuzzy-predictive", "fuzzy-paper", or a baselines::BaselineSpec name
  std::optional<control::ServoParameters> fuzzy;      ///< set for a fuzzy law
  std::optional<baselines::BaselineSpec> baseline;  ///< set for a ViSP baseline
};

/// How each run is judged and bounded.
struct ComparisonOptions
{
  double arrival_tolerance = kTrueArrivalTolerance;  ///< arrived: from some sample on, always this close to T [m]
  std::size_t max_samples = 300;      ///< a run ends here at the latest
  /// A baseline run ends once it has stayed within the tolerance for this many samples (the
  /// fuzzy runs end as `experiment servo` ends them, after ARRIVED and settling).
  std::size_t settle_samples = 10;
  baselines::BaselineGains gains;
  /// Images at rest at T whose corners are averaged into the baselines' desired features.
  std::size_t teaching_images = 16;
};

/// One sample of a run: ground truth and the increment sent.
struct ComparedSample
{
  std::size_t index = 0;
  double time = 0.0;  ///< [s]
  bool features_valid = false;
  sim::CameraPose camera;    ///< ground truth [m, rad]
  double error = 0.0;        ///< camera to T [m]
  CameraIncrement command;   ///< sent to the robot
  double compute_us = 0.0;   ///< the controller's whole update [us]; 0 when it did not run
  double control_law_us = 0.0;  ///< of it, vpServo::computeControlLaw (baselines; the whole update for fuzzy)
};

/// One controller from one start.
struct ComparisonRun
{
  std::string controller;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  double start_yaw = 0.0;
  double start_pitch = 0.0;  ///< the free camera's [rad]
  double start_roll = 0.0;   ///< the free camera's [rad]
  sim::RobotKind robot = sim::RobotKind::Scara;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  std::vector<ComparedSample> samples;
  bool arrived = false;  ///< by the ground truth: from some sample on always within the tolerance
  /// By the controller's own rule: ARRIVED for the fuzzy laws (the servo's estimate); for a
  /// baseline its stop rule, settle_samples within the tolerance.
  bool reported_arrival = false;
  std::size_t samples_to_arrive = 0;  ///< first sample from which the error stays within tolerance (0 when not)
  double final_error = 0.0;           ///< [m]
  double final_yaw_error = 0.0;       ///< [rad]
  double final_angle_error = 0.0;     ///< largest of the yaw, pitch and roll errors at the end [rad]
  double max_deviation = 0.0;         ///< largest distance from the straight segment start-T [m]
  double path_ratio = 0.0;            ///< path length / |T - start| [1]
  double compute_us_median = 0.0;     ///< median of ComparedSample::compute_us over the samples it ran
  double control_law_us_median = 0.0;
  std::size_t saturated_commands = 0;  ///< commands the simulator clipped
  /// Largest |increment| the controller asked of an axis the robot lacks (pitch, roll on the
  /// SCARA; 0 on the free camera, which has them all) [rad].
  double largest_unactuated_rotation = 0.0;
};

/// The controller named: fuzzy-predictive / fuzzy-paper (their law parameters from `laws`, in
/// that order: paper, predictive) or a ViSP baseline.
/// @throws std::invalid_argument naming the known controllers.
ComparedController comparedController(const std::string& name, const control::ServoParameters& paper,
                                      const control::ServoParameters& predictive);

/// The controllers of a comparison on one rig, the baselines taught once from the view at T,
/// each ready to run from any start.
class TaughtControllers
{
public:
  /// `networks` and `library` (the fuzzy laws') must outlive this object.
  TaughtControllers(ExperimentRig& rig, std::vector<ComparedController> controllers,
                    const learning::FmfnnSet& networks, const learning::TrajectoryLibrary& library,
                    const ComparisonOptions& options);
  ~TaughtControllers();
  TaughtControllers(const TaughtControllers&) = delete;
  TaughtControllers& operator=(const TaughtControllers&) = delete;

  std::size_t size() const { return controllers_.size(); }
  const ComparedController& controller(std::size_t c) const { return controllers_.at(c); }
  /// Controller c from `start`, judged (judgeRun()).
  /// @throws std::invalid_argument for a start out of reach or without the square in view.
  ComparisonRun run(std::size_t c, const sim::CameraPose& start);
  /// Controller c while the square moves (`options`), measured as runTracking() measures: the
  /// fuzzy laws through runTracking() (track on), the baselines regulating to the image they were
  /// taught at T. The baselines' runs keep no samples.
  /// @throws std::invalid_argument as runTracking() does, or for a start the rig refuses.
  TrackingResult track(std::size_t c, const TrackingOptions& options);

private:
  ExperimentRig& rig_;
  std::vector<ComparedController> controllers_;
  const learning::FmfnnSet& networks_;
  const learning::TrajectoryLibrary& library_;
  ComparisonOptions options_;
  std::vector<std::unique_ptr<baselines::VispBaseline>> taught_;
};

/// Every controller from every start (starts outermost), in one process, on one rig.
/// @throws std::invalid_argument for a start out of reach or without the square in view.
std::vector<ComparisonRun> runComparison(ExperimentRig& rig, const std::vector<ComparedController>& controllers,
                                         const std::vector<sim::CameraPose>& starts,
                                         const learning::FmfnnSet& networks, const learning::TrajectoryLibrary& library,
                                         const ComparisonOptions& options = ComparisonOptions());

/// The metrics of a run from its samples (arrival, final error, deviation, path ratio, timing).
void judgeRun(ComparisonRun& run, const ComparisonOptions& options);

/// summary.json: a list `runs` with per controller x start `controller`, `start`, `target`, `arrived`,
/// `samples_to_arrive` (null when not), `final_error_mm`, `final_yaw_error_deg`,
/// `max_deviation_mm`, `path_ratio`, `compute_us_per_iteration` and `control_law_us_per_iteration`
/// (medians), `saturated_commands`, `largest_unactuated_rotation`, `series`.
std::string comparisonSummaryJson(const std::vector<ComparisonRun>& runs, const std::vector<std::string>& series_files,
                                  const ComparisonOptions& options, const RunSettings& settings);
/// The same as a Markdown table, one row per run, starts in order.
std::string comparisonMarkdown(const std::vector<ComparisonRun>& runs, const ComparisonOptions& options);
/// CSV of one run: sample, time, features_valid, x, y, z, yaw, error_mm, dX1..dX6, compute_us.
std::string formatComparisonCsv(const ComparisonRun& run);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_COMPARISON_H
