#ifndef FUZZY_VISUAL_SERVO_SRC_SIM_BULLET_CONVERSIONS_H
#define FUZZY_VISUAL_SERVO_SRC_SIM_BULLET_CONVERSIONS_H

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <LinearMath/btQuaternion.h>
#include <LinearMath/btVector3.h>

/// Eigen to Bullet and back, for the two Bullet bodies of the simulator.
namespace fuzzy_visual_servo
{
namespace sim
{
namespace bullet
{
inline btVector3 toBullet(const Eigen::Vector3d& v)
{
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}

inline Eigen::Vector3d fromBullet(const btVector3& v)
{
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

inline btQuaternion toBulletRotation(const Eigen::Matrix3d& r)
{
  const Eigen::Quaterniond q(r);
  return btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()), static_cast<btScalar>(q.z()),
                      static_cast<btScalar>(q.w()));
}

}  // namespace bullet
}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_SIM_BULLET_CONVERSIONS_H
