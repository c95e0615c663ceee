#include "fuzzy_visual_servo/sim/bullet_scara.h"

#include <stdexcept>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>
#include <Eigen/Eigenvalues>

#include "bullet_conversions.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
using bullet::toBullet;
using bullet::toBulletRotation;

/// A rigid group of URDF links joined by fixed joints, moved by one actuated joint.
struct Body
{
  int root_link = 0;
  int parent_body = -1;
  int joint_index = -1;
  double mass = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< centre of mass in the body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centre, body frame
  /// Body frame -> principal frame at the centre of mass: Bullet's link frame.
  Eigen::Isometry3d inertial_frame = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Ones();
};

}  // namespace

struct BulletScara::Impl
{
  std::unique_ptr<btMultiBody> body;
  std::vector<Body> bodies;               ///< [0] is the fixed base
  std::vector<int> body_of_link;
  std::vector<Eigen::Isometry3d> link_in_body;
  std::array<int, 4> bullet_link_of_joint{};
  std::array<double, 4> lower{}, upper{}, damping{};
  std::vector<btVector3> link_weight;     ///< gravity force on each Bullet link [N]
  std::vector<std::string> link_names;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
};

BulletScara::BulletScara(const ScaraModel& model, const Eigen::Vector3d& gravity) : impl_(new Impl)
{
  Impl& d = *impl_;
  const std::vector<LinkInfo>& links = model.links();
  d.link_names.reserve(links.size());
  d.body_of_link.assign(links.size(), 0);
  d.link_in_body.assign(links.size(), Eigen::Isometry3d::Identity());
  d.bodies.emplace_back();
  for (std::size_t i = 0; i < links.size(); ++i)
  {
    const LinkInfo& link = links[i];
    d.link_names.push_back(link.name);
    if (i == 0)
      continue;
    if (link.joint_index >= 0)
    {
      Body b;
      b.root_link = static_cast<int>(i);
      b.parent_body = d.body_of_link[link.parent];
      b.joint_index = link.joint_index;
      d.body_of_link[i] = static_cast<int>(d.bodies.size());
      d.bodies.push_back(b);
    }
    else
    {
      d.body_of_link[i] = d.body_of_link[link.parent];
      d.link_in_body[i] = d.link_in_body[link.parent] * link.joint_origin;
    }
  }

  // Combined mass, centre and inertia of each body (parallel-axis theorem).
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].has_inertial)
    {
      Body& b = d.bodies[d.body_of_link[i]];
      b.mass += links[i].mass;
      b.centre += links[i].mass * (d.link_in_body[i] * links[i].centre_of_mass);
    }
  for (Body& b : d.bodies)
    if (b.mass > 0.0)
      b.centre /= b.mass;
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].has_inertial)
    {
      Body& b = d.bodies[d.body_of_link[i]];
      const Eigen::Matrix3d r = d.link_in_body[i].linear();
      const Eigen::Vector3d offset = d.link_in_body[i] * links[i].centre_of_mass - b.centre;
      b.inertia += r * links[i].inertia * r.transpose() +
                   links[i].mass * (offset.squaredNorm() * Eigen::Matrix3d::Identity() - offset * offset.transpose());
    }
  for (std::size_t k = 0; k < d.bodies.size(); ++k)
  {
    Body& b = d.bodies[k];
    if (k > 0 && !(b.mass > 0.0))
      throw std::runtime_error("BulletScara: link '" + links[b.root_link].name +
                               "' moves but has no mass (add an <inertial>)");
    if (!(b.mass > 0.0))
      continue;
    // Bullet wants a diagonal inertia, so its link frame is the principal frame.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(b.inertia);
    Eigen::Matrix3d axes = eigen.eigenvectors();
    if (axes.determinant() < 0.0)
      axes.col(2) = -axes.col(2);
    b.principal_moments = eigen.eigenvalues();
    b.inertial_frame.linear() = axes;
    b.inertial_frame.translation() = b.centre;
  }

  const int n = static_cast<int>(d.bodies.size()) - 1;
  const Body& base = d.bodies[0];
  d.body.reset(new btMultiBody(n, static_cast<btScalar>(base.mass > 0.0 ? base.mass : 1.0),
                               toBullet(base.principal_moments), true, false));
  // The base's Bullet frame is the robot frame itself; its inertia is irrelevant when fixed.
  d.bodies[0].inertial_frame = Eigen::Isometry3d::Identity();
  d.link_weight.resize(n);
  for (int k = 1; k <= n; ++k)
  {
    const Body& b = d.bodies[k];
    const LinkInfo& root = links[b.root_link];
    const Eigen::Isometry3d parent_to_joint = d.link_in_body[root.parent] * root.joint_origin;
    // Same frame algebra as Bullet's own URDF importer: the pivot in the parent's centre-of-mass
    // frame, and the child's link frame seen from its centre-of-mass frame.
    const Eigen::Isometry3d in_parent = d.bodies[b.parent_body].inertial_frame.inverse() * parent_to_joint;
    const Eigen::Isometry3d in_child = b.inertial_frame.inverse();
    const btQuaternion parent_to_this = toBulletRotation(in_child.linear() * in_parent.linear().transpose());
    const btVector3 axis = toBullet(in_child.linear() * root.axis);
    const btVector3 pivot_in_parent = toBullet(in_parent.translation());
    const btVector3 pivot_to_centre = toBullet(-in_child.translation());
    const int index = k - 1;
    const int parent_index = b.parent_body - 1;
    const JointInfo& joint = model.joints()[b.joint_index];
    if (joint.prismatic)
      d.body->setupPrismatic(index, static_cast<btScalar>(b.mass), toBullet(b.principal_moments), parent_index,
                             parent_to_this, axis, pivot_in_parent, pivot_to_centre, true);
    else
      d.body->setupRevolute(index, static_cast<btScalar>(b.mass), toBullet(b.principal_moments), parent_index,
                            parent_to_this, axis, pivot_in_parent, pivot_to_centre, true);
    d.bullet_link_of_joint[b.joint_index] = index;
    d.link_weight[index] = toBullet(b.mass * gravity);
  }
  for (int j = 0; j < 4; ++j)
  {
    d.lower[j] = model.joints()[j].lower;
    d.upper[j] = model.joints()[j].upper;
    d.damping[j] = model.joints()[j].damping;
  }
  d.body->finalizeMultiDof();
  d.body->setBaseWorldTransform(btTransform::getIdentity());
  // Bullet's default velocity damping is a numerical aid, not physics; the URDF damping is used.
  d.body->setLinearDamping(0);
  d.body->setAngularDamping(0);
  d.body->setHasSelfCollision(false);
  d.body->setCanSleep(false);
  d.body->setUseGyroTerm(true);
  setJointState(JointVector::Zero(), JointVector::Zero());
}

BulletScara::~BulletScara() = default;

void BulletScara::setJointState(const JointVector& positions, const JointVector& velocities)
{
  for (int j = 0; j < 4; ++j)
  {
    impl_->body->setJointPos(impl_->bullet_link_of_joint[j], static_cast<btScalar>(positions[j]));
    impl_->body->setJointVel(impl_->bullet_link_of_joint[j], static_cast<btScalar>(velocities[j]));
  }
}

JointVector BulletScara::jointPositions() const
{
  JointVector q;
  for (int j = 0; j < 4; ++j)
    q[j] = impl_->body->getJointPos(impl_->bullet_link_of_joint[j]);
  return q;
}

JointVector BulletScara::jointVelocities() const
{
  JointVector qd;
  for (int j = 0; j < 4; ++j)
    qd[j] = impl_->body->getJointVel(impl_->bullet_link_of_joint[j]);
  return qd;
}

void BulletScara::step(const JointVector& effort, double dt)
{
  Impl& d = *impl_;
  btMultiBody& body = *d.body;
  body.clearForcesAndTorques();
  for (int i = 0; i < body.getNumLinks(); ++i)
    body.addLinkForce(i, d.link_weight[i]);
  for (int j = 0; j < 4; ++j)
  {
    const int link = d.bullet_link_of_joint[j];
    body.addJointTorque(link, static_cast<btScalar>(effort[j] - d.damping[j] * body.getJointVel(link)));
  }
  const btScalar h = static_cast<btScalar>(dt);
  body.computeAccelerationsArticulatedBodyAlgorithmMultiDof(h, d.scratch_r, d.scratch_v, d.scratch_m, false, false,
                                                            false);
  body.stepPositionsMultiDof(h);
  bool stopped = false;
  for (int j = 0; j < 4; ++j)
  {
    const int link = d.bullet_link_of_joint[j];
    const double q = body.getJointPos(link);
    const double qd = body.getJointVel(link);
    if (q < d.lower[j] || q > d.upper[j])
    {
      body.setJointPos(link, static_cast<btScalar>(q < d.lower[j] ? d.lower[j] : d.upper[j]));
      if ((q < d.lower[j] && qd < 0.0) || (q > d.upper[j] && qd > 0.0))
        body.setJointVel(link, 0);
      stopped = true;
    }
  }
  if (stopped)
    ++end_stop_events_;
}

Eigen::Isometry3d BulletScara::linkPose(const std::string& link) const
{
  const Impl& d = *impl_;
  int index = -1;
  for (std::size_t i = 0; i < d.link_names.size(); ++i)
    if (d.link_names[i] == link)
      index = static_cast<int>(i);
  if (index < 0)
    throw std::invalid_argument("BulletScara::linkPose: unknown link '" + link + "'");
  const int b = d.body_of_link[index];
  Eigen::Isometry3d body_pose = Eigen::Isometry3d::Identity();
  if (b > 0)
  {
    const int bullet = b - 1;
    const btVector3 origin = d.body->localPosToWorld(bullet, btVector3(0, 0, 0));
    const btMatrix3x3 frame = d.body->localFrameToWorld(bullet, btMatrix3x3::getIdentity());
    Eigen::Isometry3d centre = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        centre.linear()(r, c) = frame[r][c];
    centre.translation() = Eigen::Vector3d(origin.x(), origin.y(), origin.z());
    body_pose = centre * d.bodies[b].inertial_frame.inverse();
  }
  return body_pose * d.link_in_body[index];
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
