#ifndef FUZZY_VISUAL_SERVO_SIM_TARGET_OBJECT_H
#define FUZZY_VISUAL_SERVO_SIM_TARGET_OBJECT_H

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fuzzy_visual_servo
{
namespace sim
{
/// The paper's target: a white square on a dark background (Sec. 5: 4 x 4 cm), seen as a planar
/// face. It can translate along a straight line at constant speed (Fig. 11) and be turned about
/// its vertical and horizontal axes (the calibration sweeps of Sec. 2).
///
/// Object frame, origin at the centre of the face: x to the right and y down as seen by a viewer
/// in front of the face, z into the face (the visible side faces -z). With yaw = pitch = 0 the face
/// looks along robot -X: x = -Y, y = -Z, z = +X of the robot frame, the same axes as a camera
/// optical frame with heading 0, so an upright camera in front sees the object frame unrotated.
///   yaw:   about the robot's vertical axis through the centre, counter-clockwise seen from above.
///   pitch: about the object's own x axis; positive tilts the top edge toward the viewer.
/// Corners are handed out in cyclic order top-left, top-right, bottom-right, bottom-left as seen
/// from the front; the paper's Fig. 2 numbering (1 top-left, 2 top-right, 3 bottom-left,
/// 4 bottom-right) is indices 0, 1, 3, 2.
class TargetObject
{
public:
  /// @throws std::invalid_argument for a non-positive side or non-finite pose.
  TargetObject(double side, const Eigen::Vector3d& centre, double yaw, double pitch);

  /// Places the object at rest at `centre` [m] and stops any motion.
  void setCentre(const Eigen::Vector3d& centre);
  /// @throws std::invalid_argument for non-finite angles.
  void setOrientation(double yaw, double pitch);
  /// From time `start_time` [s] the centre moves from `start` to `end` [m] at `speed` [m/s] and
  /// then rests at `end`. @throws std::invalid_argument for non-finite input or negative speed.
  void setMotion(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double speed, double start_time);

  double side() const { return side_; }
  double yaw() const { return yaw_; }
  double pitch() const { return pitch_; }
  /// Centre of the face at time t [s], robot frame [m].
  Eigen::Vector3d centre(double t) const;
  /// Object frame in the robot frame at time t.
  Eigen::Isometry3d pose(double t) const;
  /// Corners in the robot frame at time t [m], cyclic order (see class comment).
  std::array<Eigen::Vector3d, 4> corners(double t) const;
  /// True while the centre is still travelling at time t.
  bool moving(double t) const;

private:
  double side_;
  double yaw_ = 0.0;
  double pitch_ = 0.0;
  Eigen::Vector3d start_;
  Eigen::Vector3d end_;
  double speed_ = 0.0;
  double start_time_ = 0.0;
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_TARGET_OBJECT_H
