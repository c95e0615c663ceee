#ifndef FUZZY_VISUAL_SERVO_ESTIMATION_CALIBRATION_H
#define FUZZY_VISUAL_SERVO_ESTIMATION_CALIBRATION_H

#include <functional>
#include <vector>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/io/provenance.h"

namespace fuzzy_visual_servo
{
namespace estimation
{
/// Features seen for one setting of the swept quantity (an angle [rad] or a distance [m]). The
/// calibrate tool measures them in the simulator; tests can render them directly.
using FeatureProbe = std::function<features::QuadFeatures(double)>;

/// The paper's angle sweep (Eq. 2): -max_angle to max_angle by step, n = 2 max/step + 1 rules.
struct AngleSweep
{
  double max_angle = 0.436332312998582;  ///< beta_max [rad] (25 deg)
  double step = 0.0872664625997165;      ///< beta_step [rad] (5 deg): 11 rules, as the paper used for yaw
  int frames = 16;                       ///< frames averaged per angle against image noise [1]
};

/// The range sweep (Eq. 16-18): F3 recorded with zero relative angles from near to far; the
/// rule centres are spaced evenly in F3 between the ends, as Eq. (16) spaces them.
struct RangeSweep
{
  double near_distance = 0.14;  ///< closest camera-object distance calibrated [m]
  double far_distance = 0.38;   ///< farthest [m]
  double sample_step = 0.001;   ///< spacing of the recorded distances [m]
  /// n of Eq. (16) [1]. Linear interpolation between centres overestimates the convex Z(F3); at
  /// 121 rules the error at T is below 0.01 mm (41 rules: 0.05 mm).
  int rules = 121;
  int frames = 8;               ///< frames averaged per distance [1]
};

/// The settings an angle sweep visits, in order: -max_angle + i step, i = 0 .. n - 1 (Eq. 2) [rad].
std::vector<double> angleSettings(const AngleSweep& sweep);

/// The distances a range sweep visits, from far to near by sample_step, the last one near [m].
std::vector<double> rangeSettings(const RangeSweep& sweep);

/// Eq. (2) for yaw: probe(beta) must show the square at angle beta with the camera's line of
/// sight on the square's centre (paper Fig. 5). Rule i: input k_s f / (F4 + F1), output beta_i.
/// @throws std::runtime_error naming the angle when a view is invalid or the inputs are not
///         strictly monotone in the angle (a table could not be inverted).
io::RuleTable calibrateYawTable(const FeatureProbe& probe, const AngleSweep& sweep, const io::Provenance& provenance);

/// As calibrateYawTable() for pitch, with input k_s f / (F5 + F2), output alpha.
io::RuleTable calibratePitchTable(const FeatureProbe& probe, const AngleSweep& sweep,
                                  const io::Provenance& provenance);

/// Eq. (16)-(18): probe(distance) must show the square fronto-parallel at that distance. Rule i:
/// input F3_i = F3(far) + i (F3(near) - F3(far)) / (n - 1), output the distance at which F3_i was
/// seen (interpolated between the recorded samples).
io::RuleTable calibrateRangeTable(const FeatureProbe& probe, const RangeSweep& sweep, const io::Provenance& provenance);

}  // namespace estimation
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ESTIMATION_CALIBRATION_H
