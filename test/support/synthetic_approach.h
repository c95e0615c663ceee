#ifndef FUZZY_VISUAL_SERVO_TEST_SUPPORT_SYNTHETIC_APPROACH_H
#define FUZZY_VISUAL_SERVO_TEST_SUPPORT_SYNTHETIC_APPROACH_H

// A synthetic D->T approach for the learning and retraining tests (ROS-free): the square's area
// F3 at a depth, and desired trajectories of moves that brake geometrically to T.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "fuzzy_visual_servo/estimation/fuzzy_estimate.h"
#include "fuzzy_visual_servo/features/quad_features.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"

namespace fuzzy_visual_servo
{
namespace test_support
{
constexpr double kAreaTimesDepthSquared = 750.0 * 750.0 * 0.04 * 0.04;  // F3 Z² [px² m²]
constexpr double kTargetDepth = 0.247;                                  // [m]
constexpr double kSamplePeriod = 0.16;                                  // [s]

/// F3 [px²] of the 4 cm square seen head-on from `depth` [m] (f k_s = 750 px).
inline double areaAt(double depth)
{
  return kAreaTimesDepthSquared / (depth * depth);
}

/// Desired trajectory of a move that leaves D with `step` [m] per sample and brakes
/// geometrically (ratio 0.6) to T, over `samples` samples.
inline learning::DesiredTrajectory makeTrajectory(double step, std::size_t samples)
{
  learning::DesiredTrajectory t;
  double distance = 0.0;
  for (std::size_t k = 0; k < samples; ++k)
    distance += step * std::pow(0.6, double(k));
  for (std::size_t k = 0; k < samples; ++k)
  {
    t.distance_to_target.push_back(distance);
    t.f3.push_back(areaAt(kTargetDepth + distance));
    distance = std::max(0.0, distance - step * std::pow(0.6, double(k)));
  }
  t.distance_to_target.back() = 0.0;
  t.f3.back() = areaAt(kTargetDepth);
  t.f3_at_d = t.f3.front();
  t.f3_at_t = t.f3.back();
  t.delta_f3_at_d = t.f3_at_d - areaAt(kTargetDepth + t.distance_to_target[0] + step);
  return t;
}

/// The range table of that square: F3_hat -> Z over 13..40 cm.
inline io::RuleTable rangeTable()
{
  std::vector<double> f3, z;
  for (double d = 0.40; d >= 0.13; d -= 0.01)
  {
    f3.push_back(areaAt(d));
    z.push_back(d);
  }
  return io::RuleTable{ "range_from_f3", { "F3_hat", "px^2" }, { "Z", "m" }, fuzzy::TakagiSugenoTable(f3, z), {} };
}

/// Features and estimate of the square seen at depth z with gaze angle g_beta and relative yaw
/// beta [m, rad], by that camera.
inline std::pair<features::QuadFeatures, estimation::FuzzyEstimate> view(double z, double g_beta, double beta)
{
  features::QuadFeatures f;
  f.valid = true;
  f.fx = f.fy = 750.0;
  f.f3 = areaAt(z) * std::cos(beta);
  f.f1 = 750.0 * std::tan(g_beta);
  estimation::FuzzyEstimate e;
  e.valid = true;
  e.z = z;
  e.g_beta = g_beta;
  e.beta = beta;
  e.f3_hat = areaAt(z);
  return { f, e };
}

}  // namespace test_support
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TEST_SUPPORT_SYNTHETIC_APPROACH_H
