#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_TRACKING_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_TRACKING_H

#include <cstddef>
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
  /// Let the controller predict the square's motion and aim where T will be
  /// (ServoParameters::predict_target_motion), against the one-sample delay of Fig. 11.
  bool predict_target = false;
  std::size_t extra_samples = 10;    ///< recorded after the square has stopped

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
  std::size_t steady_state_samples = 0;
  std::size_t lost_samples = 0;        ///< samples without valid features
};

/// Tracks the square moving on a straight line: the camera starts at rest at T relative to the
/// square at object_start (Z_T in front of its face, looking at it), the square starts moving
/// with the first sample, and the servo keeps T's relative pose (`parameters` with track = true
/// and predict_target_motion = options.predict_target).
/// @throws std::invalid_argument for a speed that is not positive, a start out of reach or
///         without the square in view.
TrackingResult runTracking(ExperimentRig& rig, const learning::FmfnnSet& networks,
                           control::ServoParameters parameters, const TrackingOptions& options);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_TRACKING_H
