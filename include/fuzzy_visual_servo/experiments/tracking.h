#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_TRACKING_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_TRACKING_H

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/experiments/servo_runner.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// The moving-object experiment of Fig. 11.
struct TrackingOptions
{
  Eigen::Vector3d object_start = Eigen::Vector3d::Zero();  ///< [m], robot frame
  Eigen::Vector3d object_end = Eigen::Vector3d::Zero();    ///< [m]
  double speed = 0.003;       ///< [m/s], > 0
  double object_yaw = 0.0;    ///< heading of the square [rad] (sim::TrackingConfig::object_yaw)
  /// Where the camera starts, at rest, looking at the square's start [m] (Fig. 11: the paper's
  /// (39.0, 80.0, 39.0) cm); none: at T relative to the square's start.
  std::optional<Eigen::Vector3d> camera_start;
  std::size_t extra_samples = 10;    ///< recorded after the square has stopped
  /// A motion takes at most this many visual samples (the run would not end otherwise).
  std::size_t max_samples = 2000;

  /// The scenario's tracking block.
  static TrackingOptions fromScenario(const sim::Scenario& scenario);
};

struct TrackingResult
{
  std::vector<ServoSample> samples;
  Eigen::Vector3d camera_start = Eigen::Vector3d::Zero();  ///< T relative to the square at its start [m]
  double camera_start_yaw = 0.0;                           ///< [rad]
  double motion_duration = 0.0;        ///< the square travels this long [s]
  double steady_state_error = 0.0;     ///< mean camera-to-desired distance over the second half of the motion [m]
  double steady_state_error_max = 0.0; ///< largest such distance [m]
  /// Mean |camera - desired| along each axis of the camera's optical frame (x right, y down, z
  /// forward) over the same samples [m]. The paper reports its 0.5 mm "for the Y-axis of the
  /// camera frame", its cY being the horizontal image axis (Eq. 13: F1 = k_s f cY_o / cZ_o),
  /// which is optical x here: steadyStateErrorY().
  Eigen::Vector3d steady_state_error_axes = Eigen::Vector3d::Zero();
  double steadyStateErrorY() const { return steady_state_error_axes.x(); }
  std::size_t steady_state_samples = 0;
  std::size_t lost_samples = 0;        ///< samples without valid features
};

/// The steady state of a tracking run: every sample in the second half of the square's motion,
/// camera against where it should be (one measure for every controller, runTracking() and the
/// baselines' tracking runs of `experiment benchmark --track`).
class TrackingMeasure
{
public:
  /// @param start_time when the square starts moving [s]; duration how long it moves [s];
  ///        recorded_after how long the run goes on after the square has stopped [s]
  TrackingMeasure(double start_time, double duration, double recorded_after);
  /// Whether a run at `time` [s] has samples still to take.
  bool running(double time) const { return time < start_time_ + duration_ + recorded_after_; }
  /// One image's sample: time [s], the camera's and the desired pose, the camera's optical
  /// frame (for the per-axis errors), and whether the square was seen.
  void add(double time, const Eigen::Vector3d& camera, const Eigen::Vector3d& desired,
           const Eigen::Matrix3d& camera_optical_rotation, bool features_valid);
  /// The steady-state and lost-sample fields of `result`.
  void finish(TrackingResult* result) const;

private:
  double start_time_, duration_, recorded_after_;
  double sum_ = 0.0, max_ = 0.0;
  Eigen::Vector3d axes_ = Eigen::Vector3d::Zero();
  std::size_t samples_ = 0, lost_ = 0;
};

/// Where the camera starts a tracking run and with which heading: options.camera_start looking
/// at the square's start, or T relative to the square's start (Z_T in front of its face).
void trackingStart(const ExperimentRig& rig, const TrackingOptions& options, TrackingResult* result);

/// Checks a tracking motion: finite, a motion the robot can follow, and within max_samples.
/// @throws std::invalid_argument as runTracking() does.
void checkTrackingMotion(const ExperimentRig& rig, const TrackingOptions& options);

/// Tracks the square moving on a straight line: the camera starts at rest at camera_start
/// looking at the square's start (or at T relative to it), the square starts moving with the
/// first sample, and the servo goes to T and keeps T's relative pose (`parameters` with
/// track = true; its law decides whether the square's motion is predicted).
/// @throws std::invalid_argument for a speed that is not positive or a path so short or slow
///         that it would take more than max_samples, a start out of reach or without the square
///         in view.
/// @param library the desired trajectories the networks were learnt on
TrackingResult runTracking(ExperimentRig& rig, const learning::FmfnnSet& networks,
                           const learning::TrajectoryLibrary& library, control::ServoParameters parameters,
                           const TrackingOptions& options);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_TRACKING_H
