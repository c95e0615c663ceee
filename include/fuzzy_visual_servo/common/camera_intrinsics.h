#ifndef FUZZY_VISUAL_SERVO_COMMON_CAMERA_INTRINSICS_H
#define FUZZY_VISUAL_SERVO_COMMON_CAMERA_INTRINSICS_H

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace fuzzy_visual_servo
{
/// Pinhole intrinsics of an undistorted camera, REP 103 optical frame (z forward, x right,
/// y down). Pixel centres sit at integer coordinates; pixel (u, v) covers [u-0.5, u+0.5].
struct CameraIntrinsics
{
  double fx = 750.0;  ///< focal length times horizontal scale k_s [px]
  double fy = 750.0;  ///< focal length times vertical scale [px]
  double cx = 319.5;  ///< principal point, column [px]
  double cy = 239.5;  ///< principal point, row [px]
  int width = 640;    ///< image width [px]
  int height = 480;   ///< image height [px]

  bool operator==(const CameraIntrinsics& o) const
  {
    return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy && width == o.width && height == o.height;
  }
  bool operator!=(const CameraIntrinsics& o) const { return !(*this == o); }

  /// Intrinsics of a sensor of size sensor_width x sensor_height [m] behind a lens of focal
  /// length focal [m], imaged at width x height pixels, principal point at the image centre.
  static CameraIntrinsics fromSensor(double focal, double sensor_width, double sensor_height,
                                     int width, int height)
  {
    CameraIntrinsics k;
    k.fx = focal * width / sensor_width;
    k.fy = focal * height / sensor_height;
    k.cx = 0.5 * (width - 1);
    k.cy = 0.5 * (height - 1);
    k.width = width;
    k.height = height;
    return k;
  }

  /// Projects a point given in the optical frame [m]; false when it is not in front (z <= 0).
  bool project(const Eigen::Vector3d& p, Eigen::Vector2d* pixel) const
  {
    if (!(p.z() > 0.0))
      return false;
    *pixel = Eigen::Vector2d(cx + fx * p.x() / p.z(), cy + fy * p.y() / p.z());
    return true;
  }
};

/// @throws std::invalid_argument "<what>: <field> ..." unless fx, fy are finite and > 0, cx, cy
///         finite and the image size positive.
inline void checkIntrinsics(const CameraIntrinsics& k, const std::string& what)
{
  const auto fail = [&](const std::string& field, double value, const char* rule) {
    throw std::invalid_argument(what + ": " + field + " = " + std::to_string(value) + ": " + rule);
  };
  if (!(std::isfinite(k.fx) && k.fx > 0.0))
    fail("fx", k.fx, "must be a finite focal length > 0 [px]");
  if (!(std::isfinite(k.fy) && k.fy > 0.0))
    fail("fy", k.fy, "must be a finite focal length > 0 [px]");
  if (!std::isfinite(k.cx))
    fail("cx", k.cx, "must be finite [px]");
  if (!std::isfinite(k.cy))
    fail("cy", k.cy, "must be finite [px]");
  if (k.width < 1 || k.height < 1)
    fail(k.width < 1 ? "width" : "height", k.width < 1 ? k.width : k.height, "must be at least 1 [px]");
}

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_COMMON_CAMERA_INTRINSICS_H
