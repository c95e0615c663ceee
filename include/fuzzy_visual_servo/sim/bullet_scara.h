#ifndef FUZZY_VISUAL_SERVO_SIM_BULLET_SCARA_H
#define FUZZY_VISUAL_SERVO_SIM_BULLET_SCARA_H

#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fuzzy_visual_servo/sim/scara_model.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// Rigid-body dynamics of the SCARA as a Bullet Featherstone multibody (btMultiBody), built from
/// the links, joints and inertials of the same URDF as the ScaraModel. Links joined by fixed
/// joints are merged into one Bullet body (camera_link rides on the roll flange), so Bullet
/// integrates only the four moving bodies on a fixed base.
///
/// Stepping calls Bullet's articulated-body algorithm and position update directly rather than
/// btMultiBodyDynamicsWorld::stepSimulation: nothing in this scene collides, and skipping the
/// collision pipeline and constraint solver halves the cost of a step (measured 3.3 -> 1.6 us),
/// which the 500x real-time goal needs. Gravity, the URDF joint damping and the joint end stops
/// (the URDF limits, as inelastic stops) are applied here in its place. Bullet is single
/// precision; joint coordinates are handed out as double.
class BulletScara
{
public:
  /// @throws std::runtime_error when a moving link has no mass.
  BulletScara(const ScaraModel& model, const Eigen::Vector3d& gravity);
  ~BulletScara();
  BulletScara(const BulletScara&) = delete;
  BulletScara& operator=(const BulletScara&) = delete;

  void setJointState(const JointVector& positions, const JointVector& velocities);
  JointVector jointPositions() const;
  JointVector jointVelocities() const;

  /// Advances by dt [s] with the joint servo efforts `effort` [N m, N] held over the step.
  void step(const JointVector& effort, double dt);

  /// Pose of a URDF link in the robot frame as Bullet holds it (float precision).
  /// @throws std::invalid_argument for a link that is not part of a Bullet body.
  Eigen::Isometry3d linkPose(const std::string& link) const;

  /// Number of steps in which a joint reached an end stop and was held there.
  std::size_t endStopEvents() const { return end_stop_events_; }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t end_stop_events_ = 0;
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_BULLET_SCARA_H
