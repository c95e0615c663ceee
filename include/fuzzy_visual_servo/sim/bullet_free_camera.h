#ifndef FUZZY_VISUAL_SERVO_SIM_BULLET_FREE_CAMERA_H
#define FUZZY_VISUAL_SERVO_SIM_BULLET_FREE_CAMERA_H

#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fuzzy_visual_servo
{
namespace sim
{
/// Rigid-body dynamics of the free-flying camera (RobotKind::FreeCamera): one Bullet rigid body
/// (btRigidBody, a cube of uniform density) in a btDiscreteDynamicsWorld of its own under
/// gravity, its frame the camera's optical frame. Nothing collides. The body is driven by a
/// force and a torque held over each step, as the SCARA's joints are by their efforts. Bullet is
/// single precision; the pose is handed out as double.
class BulletFreeCamera
{
public:
  /// @param mass [kg], @param size edge of the cube [m], @param gravity [m/s^2], robot frame
  /// @throws std::invalid_argument for a non-positive mass or size.
  BulletFreeCamera(double mass, double size, const Eigen::Vector3d& gravity);
  ~BulletFreeCamera();
  BulletFreeCamera(const BulletFreeCamera&) = delete;
  BulletFreeCamera& operator=(const BulletFreeCamera&) = delete;

  /// Puts the body at rest at `pose` (optical frame in the robot frame).
  void setPose(const Eigen::Isometry3d& pose);
  Eigen::Isometry3d pose() const;
  Eigen::Vector3d linearVelocity() const;   ///< robot frame [m/s]
  Eigen::Vector3d angularVelocity() const;  ///< robot frame [rad/s]

  double mass() const { return mass_; }
  /// Inertia about the centre of mass, robot frame [kg m^2] (a cube's is the same in every frame).
  double inertia() const { return inertia_; }

  /// Advances by dt [s] with `force` [N] and `torque` [N m] (robot frame, at the centre of mass)
  /// held over the step; gravity is added by the world.
  void step(const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double dt);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double mass_;
  double inertia_;
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_BULLET_FREE_CAMERA_H
