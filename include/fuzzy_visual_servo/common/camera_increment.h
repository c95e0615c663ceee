#ifndef FUZZY_VISUAL_SERVO_COMMON_CAMERA_INCREMENT_H
#define FUZZY_VISUAL_SERVO_COMMON_CAMERA_INCREMENT_H

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fuzzy_visual_servo
{
/// Camera motion commanded for one visual sampling period, δX1..δX6 of the paper, in the camera
/// optical frame (REP 103: x right, y down, z forward) at the instant the command is applied.
///
/// On the SCARA the line of sight stays horizontal, so only δX1, δX2, δX3 and δX5 are actuable:
/// δX5 > 0 turns the line of sight toward camera +x (to the right, clockwise seen from above),
/// i.e. the camera heading decreases by δX5. δX4 (pitch, about x) and δX6 (roll, about z) cannot
/// be executed; non-zero values are counted (CommandStatistics::unactuated) and ignored.
struct CameraIncrement
{
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< δX1, δX2, δX3 along camera x, y, z [m]
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     ///< δX4, δX5, δX6 about camera x, y, z [rad]

  bool allFinite() const { return translation.allFinite() && rotation.allFinite(); }
};

/// The same motion of the camera's rigid body expressed in another frame F (a robot's tool
/// frame, which a driver moves): `camera_in_frame` is the camera's pose in F. An increment is a
/// twist held over one period, so the map is the twist's: rotation R w, translation R v + p x (R w)
/// (what F's origin moves). The map back is the same with camera_in_frame.inverse(), exactly
/// (to rounding): a driver of F executes what the camera frame's command meant.
inline CameraIncrement expressedIn(const CameraIncrement& camera, const Eigen::Isometry3d& camera_in_frame)
{
  CameraIncrement f;
  f.rotation = camera_in_frame.linear() * camera.rotation;
  f.translation = camera_in_frame.linear() * camera.translation + camera_in_frame.translation().cross(f.rotation);
  return f;
}

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_COMMON_CAMERA_INCREMENT_H
