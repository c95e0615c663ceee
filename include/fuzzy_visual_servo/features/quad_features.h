#ifndef FUZZY_VISUAL_SERVO_FEATURES_QUAD_FEATURES_H
#define FUZZY_VISUAL_SERVO_FEATURES_QUAD_FEATURES_H

// The features of Eq. (1) as values: what crosses from the image side (OpenCV) to the estimator
// and the controller, which need Eigen only.
#include <array>
#include <string>

#include <Eigen/Core>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"

namespace fuzzy_visual_servo
{
namespace features
{
/// Corners of a quadrangle in image coordinates [px].
using QuadCorners = std::array<Eigen::Vector2d, 4>;

/// F4 / F5 when the two edges are parallel (the paper's "prespecified large number"), and the
/// magnitude they are clamped to when the vanishing point is farther than that [px].
constexpr double kParallelEdgesSentinel = 1.0e6;

/// The six features of Eq. (1), read as the paper's text defines them (docs/paper_notes.md).
struct QuadFeatures
{
  bool valid = false;
  /// Why not valid. When valid: empty, or why the features must not be arrived on (an
  /// over-exposed square, kOverExposedMessage), which the ServoController then refuses to.
  std::string reason;
  /// ordered corners 1..4, absolute image coordinates [px]
  QuadCorners corners = { Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                          Eigen::Vector2d::Zero() };
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< image of the square's centre, absolute [px]
  double f1 = 0.0;        ///< centre x relative to the principal point, x right [px]
  double f2 = 0.0;        ///< centre y relative to the principal point, y down [px]
  double f3 = 0.0;        ///< area of the quadrangle [px^2]
  double f4 = 0.0;        ///< x of l12 ∩ l34 minus the centre x [px] (sentinel when parallel)
  double f5 = 0.0;        ///< y of l13 ∩ l24 minus the centre y [px] (sentinel when parallel)
  double f6 = 0.0;        ///< rotation of the quadrangle about the optical axis [rad]
  double f4_inverse = 0.0;  ///< fx / F4, continuous through parallel edges (~ tan of yaw) [1]
  double f5_inverse = 0.0;  ///< fy / F5, continuous through parallel edges (~ tan of pitch) [1]
  /// The pinhole intrinsics the features were measured with (the image's CameraInfo), which
  /// Eq. (13)-(15) need to turn F1, F2, F4, F5 into angles [px]; 0 when unknown.
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  /// Homogeneous image coordinates (x, y, w), unit norm, of l12 ∩ l34 and l13 ∩ l24 in absolute
  /// pixels; w == 0 when the edges are parallel.
  Eigen::Vector3d vanishing_point_12_34 = Eigen::Vector3d::Zero();
  Eigen::Vector3d vanishing_point_13_24 = Eigen::Vector3d::Zero();
};

/// Eq. (1) from ordered corners (orderCorners()), with the intrinsics recorded in the result.
/// Returns valid == false for a degenerate quadrangle (zero area, or a vanishing point on the
/// centre), never NaN.
QuadFeatures computeImageFeatures(const QuadCorners& ordered_corners, const CameraIntrinsics& intrinsics);

/// The reason valid features of an over-exposed square carry (QuadFeatures::reason).
constexpr const char* kOverExposedMessage =
    "over_exposed: the square's grey level is at the sensor's top (255), so its edges and its area come out too large "
    "and the range too short: no arrival on it; lower the exposure or the gain";

/// Features that are not valid, for `reason`, measured with `intrinsics`.
QuadFeatures invalidFeatures(const std::string& reason, const CameraIntrinsics& intrinsics);

}  // namespace features
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_FEATURES_QUAD_FEATURES_H
