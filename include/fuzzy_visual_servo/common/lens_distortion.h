#ifndef FUZZY_VISUAL_SERVO_COMMON_LENS_DISTORTION_H
#define FUZZY_VISUAL_SERVO_COMMON_LENS_DISTORTION_H

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"

namespace fuzzy_visual_servo
{
/// A lens that is no pinhole: the Brown–Conrady model in OpenCV's plumb_bob order, as ROS's
/// camera_info D holds it. A point (x, y) of the normalised image plane (x/z, y/z), r² = x² + y²,
/// is imaged at
///   x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²),
///   y_d = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2 y²) + 2 p2 x y,
/// then through K to pixels (the camera's CameraIntrinsics). All zero is the pinhole.
struct LensDistortion
{
  std::array<double, 5> coefficients{};  ///< k1, k2, p1, p2, k3 [1]

  bool isPinhole() const;
  /// Where the lens images a point of the normalised image plane (normalised coordinates).
  Eigen::Vector2d distort(const Eigen::Vector2d& normalised) const;
  bool operator==(const LensDistortion& o) const { return coefficients == o.coefficients; }
  bool operator!=(const LensDistortion& o) const { return !(*this == o); }
};

/// "k1 -0.3, k2 0, p1 0, p2 0, k3 0", for messages.
std::string describeDistortion(const LensDistortion& lens);

/// @throws std::invalid_argument "<what>: <reason>" unless every coefficient is finite and the
///         lens images the camera's field one to one: the radial factor's derivative
///         d(r (1 + k1 r² + k2 r⁴ + k3 r⁶))/dr stays above 0.2 out to 1.5 times the normalised
///         radius of the image's farthest corner, and |p1|, |p2| <= 0.05 (beyond that the model
///         folds the image over itself, and undistorting a corner has no single answer).
void checkLensDistortion(const LensDistortion& lens, const CameraIntrinsics& camera, const std::string& what);

/// A raw camera's lens between its image and a pinhole camera: the raw camera's K and D, and
/// the pinhole it is undistorted into (camera_info's P; K itself for the headless rig).
class Lens
{
public:
  /// @throws std::invalid_argument as checkIntrinsics() and checkLensDistortion(), "<what>: ...".
  Lens(const CameraIntrinsics& raw, const LensDistortion& distortion, const CameraIntrinsics& rectified,
       const std::string& what = "lens");
  /// Most Newton steps of the undistortion; a point stops once a step is below 1e-14 of the
  /// normalised plane, after 3-4 for the lenses checkLensDistortion() accepts (the fixed point
  /// cv::undistortPoints iterates shrinks the error by only 3 |k1| r^2 + ..., up to 0.3, a step).
  static constexpr int kUndistortIterations = 20;
  /// The pixels of the pinhole camera `rectified` at which it would image what the lens imaged
  /// at `image` pixels: what cv::undistortPoints converges to with K and D into P (R the
  /// identity), by Newton's method on the model.
  std::vector<Eigen::Vector2d> undistort(const std::vector<Eigen::Vector2d>& image) const;
  /// The image pixel at which the lens images what the pinhole shows at `rectified` (the
  /// forward model, LensDistortion::distort()): undistort()'s inverse.
  Eigen::Vector2d distort(const Eigen::Vector2d& rectified) const;
  const CameraIntrinsics& raw() const { return raw_; }
  const LensDistortion& distortion() const { return distortion_; }
  const CameraIntrinsics& rectified() const { return rectified_; }

private:
  CameraIntrinsics raw_;
  LensDistortion distortion_;
  CameraIntrinsics rectified_;
};

/// The lens of a camera with that distortion, undistorting into its own K; none for a pinhole.
std::optional<Lens> lensOf(const CameraIntrinsics& camera, const LensDistortion& distortion);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_COMMON_LENS_DISTORTION_H
