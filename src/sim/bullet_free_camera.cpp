#include "fuzzy_visual_servo/sim/bullet_free_camera.h"

#include <cmath>
#include <stdexcept>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>
#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <LinearMath/btDefaultMotionState.h>

#include "bullet_conversions.h"

namespace fuzzy_visual_servo
{
namespace sim
{
using bullet::fromBullet;
using bullet::toBullet;

struct BulletFreeCamera::Impl
{
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{ &configuration };
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{ &dispatcher, &broadphase, &solver, &configuration };
  std::unique_ptr<btBoxShape> shape;
  std::unique_ptr<btRigidBody> body;

  ~Impl()
  {
    if (body)
      world.removeRigidBody(body.get());
  }
};

BulletFreeCamera::BulletFreeCamera(double mass, double size, const Eigen::Vector3d& gravity)
  : impl_(new Impl), mass_(mass), inertia_(mass * size * size / 6.0)
{
  if (!(mass > 0.0) || !(size > 0.0) || !std::isfinite(mass) || !std::isfinite(size))
    throw std::invalid_argument("BulletFreeCamera: mass and size must be positive and finite");
  Impl& d = *impl_;
  d.world.setGravity(toBullet(gravity));
  const btScalar half = static_cast<btScalar>(0.5 * size);
  d.shape.reset(new btBoxShape(btVector3(half, half, half)));
  btVector3 inertia(0, 0, 0);
  d.shape->calculateLocalInertia(static_cast<btScalar>(mass), inertia);
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass), nullptr, d.shape.get(), inertia);
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  d.body.reset(new btRigidBody(info));
  d.body->setActivationState(DISABLE_DEACTIVATION);
  // The camera touches nothing: no contact response, and no collision filter group either.
  d.body->setCollisionFlags(d.body->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  d.world.addRigidBody(d.body.get(), 0, 0);
}

BulletFreeCamera::~BulletFreeCamera() = default;

void BulletFreeCamera::setPose(const Eigen::Isometry3d& pose)
{
  const Eigen::Quaterniond q(pose.linear());
  btTransform t;
  t.setOrigin(toBullet(pose.translation()));
  t.setRotation(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()), static_cast<btScalar>(q.z()),
                             static_cast<btScalar>(q.w())));
  btRigidBody& b = *impl_->body;
  b.setWorldTransform(t);
  b.setInterpolationWorldTransform(t);
  b.setLinearVelocity(btVector3(0, 0, 0));
  b.setAngularVelocity(btVector3(0, 0, 0));
  b.clearForces();
}

Eigen::Isometry3d BulletFreeCamera::pose() const
{
  const btTransform& t = impl_->body->getWorldTransform();
  const btQuaternion r = t.getRotation();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(r.w(), r.x(), r.y(), r.z()).normalized().toRotationMatrix();
  pose.translation() = fromBullet(t.getOrigin());
  return pose;
}

Eigen::Vector3d BulletFreeCamera::linearVelocity() const
{
  return fromBullet(impl_->body->getLinearVelocity());
}

Eigen::Vector3d BulletFreeCamera::angularVelocity() const
{
  return fromBullet(impl_->body->getAngularVelocity());
}

void BulletFreeCamera::step(const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double dt)
{
  btRigidBody& b = *impl_->body;
  b.applyCentralForce(toBullet(force));
  b.applyTorque(toBullet(torque));
  // One fixed step of exactly dt (no sub-stepping, no interpolation); the world clears the forces.
  impl_->world.stepSimulation(static_cast<btScalar>(dt), 0, static_cast<btScalar>(dt));
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
