// The camera-frame geometry the servo law is written in (private to src/control): turns of a
// frame, the angles of a point off the optical axis, where T lies with respect to the square.
#ifndef FUZZY_VISUAL_SERVO_SRC_CONTROL_SERVO_GEOMETRY_H
#define FUZZY_VISUAL_SERVO_SRC_CONTROL_SERVO_GEOMETRY_H

#include <cmath>

#include <Eigen/Geometry>

namespace fuzzy_visual_servo
{
namespace control
{
namespace detail
{
/// Coordinates, in a camera frame turned by `angle` about its own y axis (down; positive turns
/// the view to the right), of a vector given in the unturned frame.
inline Eigen::Vector3d turned(const Eigen::Vector3d& v, double angle)
{
  return Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()) * v;
}

/// The same for a frame turned by `angle` about its own x axis (right; positive turns the view
/// up). Exactly v for no turn (the SCARA's, which has no pitch).
inline Eigen::Vector3d pitched(const Eigen::Vector3d& v, double angle)
{
  return angle == 0.0 ? v : Eigen::Vector3d(Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitX()) * v);
}

/// Horizontal angle of a point off the optical axis, positive to the right [rad].
inline double bearing(const Eigen::Vector3d& p)
{
  return std::atan2(p.x(), p.z());
}

/// Vertical angle of a point off the optical axis, positive below it (image y down) [rad].
inline double elevation(const Eigen::Vector3d& p)
{
  return std::atan2(p.y(), p.z());
}

/// The part of v across the unit direction u.
inline Eigen::Vector3d across(const Eigen::Vector3d& v, const Eigen::Vector3d& u)
{
  return v - v.dot(u) * u;
}

/// Whether T (at `target`, the square at `object`, both in the camera frame) is still ahead: not
/// past T on the square's side of it within 45 degrees of the normal there, as an overshoot on
/// the L path is; a camera beside T, however slightly nearer the square, is still to approach it.
inline bool beforeTarget(const Eigen::Vector3d& object, const Eigen::Vector3d& target)
{
  const Eigen::Vector3d to_square = (object - target).normalized();
  return !((-target).dot(to_square) > std::sqrt(0.5) * target.norm());
}

inline Eigen::Vector3d unit(const Eigen::Vector3d& v)
{
  const double n = v.norm();
  return n > 0.0 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
}
}  // namespace detail
}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_CONTROL_SERVO_GEOMETRY_H
