#ifndef FUZZY_VISUAL_SERVO_ESTIMATION_SIM_CALIBRATION_H
#define FUZZY_VISUAL_SERVO_ESTIMATION_SIM_CALIBRATION_H

#include <vector>

#include "fuzzy_visual_servo/estimation/calibration.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/sim/scara_simulator.h"

namespace fuzzy_visual_servo
{
namespace estimation
{
/// The paper's calibration procedure (§2, §4) run in the simulator.
struct CalibrationSettings
{
  AngleSweep yaw;      ///< object turned about its vertical axis, camera at T (Fig. 5)
  AngleSweep pitch;    ///< object turned about its horizontal axis, camera at T
  RangeSweep range;    ///< camera moved along the object's normal, angles zero
  features::QuadDetectorConfig detector;
};

/// Runs the three sweeps: the camera at rest in front of the object on its normal (at T's
/// distance for the angle sweeps), images from the simulator's camera with its noise.
/// Deterministic for a given scenario (its seed). Leaves the simulator reset to the scenario start.
EstimatorTables calibrateInSimulator(sim::ScaraSimulator& simulator, const CalibrationSettings& settings,
                                     const io::Provenance& provenance);

/// Camera position and heading, relative to the object, for one accuracy sample.
struct ViewPose
{
  double distance = 0.247;  ///< depth of the square's centre in the camera frame [m]
  double yaw = 0.0;         ///< relative yaw of the square about the vertical [rad]
  double bearing = 0.0;     ///< horizontal angle of the square's centre off the optical axis [rad], + right
  double height = 0.0;      ///< camera height above the square's centre [m]
  double pitch = 0.0;       ///< the square pitched about its horizontal axis, on top of the scenario's [rad]
};

/// Errors of one estimator over a sweep, in the units a user reads.
struct ErrorStatistics
{
  double median = 0.0, p95 = 0.0, max = 0.0;
};
ErrorStatistics errorStatistics(std::vector<double> errors);

struct AccuracyReport
{
  std::size_t views = 0;
  ErrorStatistics fuzzy_yaw_deg, fuzzy_range_percent;  ///< this package's fuzzy rules
  ErrorStatistics paper_range_percent;                 ///< the same with the paper's Eq. (17) size correction
  ErrorStatistics pnp_yaw_deg, pnp_range_percent;      ///< cv::solvePnP SOLVEPNP_IPPE_SQUARE on the same corners
  /// Relative pitch (Eq. 2 with F5, the pitch table) over the same views, of which the pitched
  /// ones (accuracyGrid's max_pitch) turn the square about its horizontal axis.
  ErrorStatistics fuzzy_pitch_deg, pnp_pitch_deg;
};

/// A grid of views: yaw within +-max_yaw, distance in [near, far], bearings across the field of
/// view and a few heights; `steps` values of each. With max_pitch > 0, as many views again with
/// the square pitched within +-max_pitch instead of yawed.
std::vector<ViewPose> accuracyGrid(double max_yaw, double near, double far, int steps, double max_pitch = 0.0);

/// Places the camera for each view (object at its scenario pose), takes one image with the
/// simulator's noise, and compares both estimators with the ground truth: relative yaw about the
/// vertical, relative pitch about the camera's horizontal axis, and the depth of the square's
/// centre. Views without valid features are skipped.
AccuracyReport measureAccuracy(sim::ScaraSimulator& simulator, const std::shared_ptr<const EstimatorTables>& tables,
                               const std::vector<ViewPose>& views, const features::QuadDetectorConfig& detector);

}  // namespace estimation
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ESTIMATION_SIM_CALIBRATION_H
