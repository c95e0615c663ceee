#include "fuzzy_visual_servo/sim/scara_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr double kStructureTolerance = 1e-9;

Eigen::Isometry3d toIsometry(const urdf::Pose& pose)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

Eigen::Isometry3d rotZ(double angle)
{
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
}

double yawOf(const Eigen::Matrix3d& r)
{
  return std::atan2(r(1, 0), r(0, 0));
}

/// The 2 pi turn of a revolute angle that lies within [lower, upper] and nearest to seed.
/// Bounded for any finite input: the angle is first reduced to the turn nearest the seed, so
/// only the three turns around it are tried (a loop counting turns from the raw angle would
/// never advance once the turn count passes 2^53, issue 26).
bool nearestTurn(double angle, double seed, double lower, double upper, double* out)
{
  if (!std::isfinite(angle) || !std::isfinite(seed))
    return false;
  const double near = seed + std::remainder(angle - seed, 2.0 * M_PI);
  bool found = false;
  double best = 0.0;
  for (int k = -1; k <= 1; ++k)
  {
    const double candidate = near + 2.0 * M_PI * k;
    if (candidate < lower || candidate > upper)
      continue;
    if (!found || std::fabs(candidate - seed) < std::fabs(best - seed))
      best = candidate;
    found = true;
  }
  if (found)
    *out = best;
  return found;
}

[[noreturn]] void fail(const std::string& source, const std::string& what)
{
  throw std::runtime_error(source + ": " + what);
}

}  // namespace

ScaraModel ScaraModel::fromUrdfFile(const std::string& path)
{
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model)
    fail(path, "cannot read or parse URDF");
  ScaraModel scara;
  scara.build(*model, path);
  return scara;
}

ScaraModel ScaraModel::fromUrdfString(const std::string& xml, const std::string& source)
{
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model)
    fail(source, "cannot parse URDF");
  ScaraModel scara;
  scara.build(*model, source);
  return scara;
}

void ScaraModel::build(const urdf::ModelInterface& model, const std::string& source)
{
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root)
    fail(source, "URDF has no root link");

  // Breadth-first walk, so every parent precedes its children.
  std::vector<urdf::LinkConstSharedPtr> order{ root };
  for (std::size_t i = 0; i < order.size(); ++i)
    for (const auto& child : order[i]->child_links)
      order.push_back(child);

  for (std::size_t i = 0; i < order.size(); ++i)
  {
    const urdf::Link& link = *order[i];
    LinkInfo info;
    info.name = link.name;
    if (const urdf::JointConstSharedPtr joint = link.parent_joint)
    {
      info.joint = joint->name;
      info.parent = linkIndex(joint->parent_link_name);
      info.joint_origin = toIsometry(joint->parent_to_joint_origin_transform);
      switch (joint->type)
      {
        case urdf::Joint::FIXED:
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC:
        {
          const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
          if (!(axis.norm() > 0.0))
            fail(source, "joint '" + joint->name + "' has a zero axis");
          info.axis = axis.normalized();
          info.joint_index = -2;  // actuated; its chain position is assigned below
          break;
        }
        default:
          fail(source, "joint '" + joint->name + "' has an unsupported type (only fixed, revolute, continuous, prismatic)");
      }
    }
    if (const urdf::InertialSharedPtr inertial = link.inertial)
    {
      const Eigen::Isometry3d frame = toIsometry(inertial->origin);
      Eigen::Matrix3d tensor;
      tensor << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz,
          inertial->ixz, inertial->iyz, inertial->izz;
      if (!(inertial->mass > 0.0))
        fail(source, "link '" + link.name + "': <mass> must be positive");
      const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor).eigenvalues();
      if (!(principal.minCoeff() > 0.0))
        fail(source, "link '" + link.name + "': <inertia> must be positive definite");
      info.has_inertial = true;
      info.mass = inertial->mass;
      info.centre_of_mass = frame.translation();
      info.inertia = frame.linear() * tensor * frame.linear().transpose();
    }
    links_.push_back(info);
  }

  const int optical = linkIndex(kOpticalFrame);
  if (optical < 0)
    fail(source, std::string("URDF has no link '") + kOpticalFrame + "'");
  std::vector<int> path;
  for (int i = optical; i >= 0; i = links_[i].parent)
    path.insert(path.begin(), i);

  int actuated = 0;
  const char* expected_types = "revolute, revolute, prismatic, revolute";
  Eigen::Isometry3d accumulated = Eigen::Isometry3d::Identity();
  for (std::size_t p = 1; p < path.size(); ++p)
  {
    LinkInfo& link = links_[path[p]];
    accumulated = accumulated * link.joint_origin;
    if (link.joint_index != -2)
      continue;
    if (actuated == 4)
      fail(source, std::string("more than four actuated joints between the root and ") + kOpticalFrame);
    const urdf::JointConstSharedPtr joint = model.getJoint(link.joint);
    const bool prismatic = joint->type == urdf::Joint::PRISMATIC;
    if (prismatic != (actuated == 2))
      fail(source, "joint '" + link.joint + "': the camera chain must be " + expected_types);
    const double sign = link.axis.z() > 0.0 ? 1.0 : -1.0;
    if ((link.axis - sign * Eigen::Vector3d::UnitZ()).norm() > kStructureTolerance)
      fail(source, "joint '" + link.joint + "': axis must be +z or -z of its joint frame");
    if (std::fabs(accumulated.linear()(2, 2) - 1.0) > kStructureTolerance)
      fail(source, "joint '" + link.joint + "': the transforms leading to it must rotate about z only");

    JointInfo& info = joints_[actuated];
    info.name = link.joint;
    info.prismatic = prismatic;
    if (joint->type == urdf::Joint::CONTINUOUS)
    {
      info.lower = -std::numeric_limits<double>::infinity();
      info.upper = std::numeric_limits<double>::infinity();
    }
    if (!joint->limits)
      fail(source, "joint '" + link.joint + "' has no <limit> (effort and velocity are required)");
    if (joint->type != urdf::Joint::CONTINUOUS)
    {
      info.lower = joint->limits->lower;
      info.upper = joint->limits->upper;
      if (!(info.lower < info.upper))
        fail(source, "joint '" + link.joint + "': <limit> lower must be below upper");
    }
    info.velocity = joint->limits->velocity;
    info.effort = joint->limits->effort;
    if (!(info.velocity > 0.0) || !(info.effort > 0.0))
      fail(source, "joint '" + link.joint + "': <limit> velocity and effort must be positive");
    info.damping = joint->dynamics ? joint->dynamics->damping : 0.0;
    if (!(info.damping >= 0.0))
      fail(source, "joint '" + link.joint + "': <dynamics> damping must be >= 0");

    link.joint_index = actuated;
    joint_link_[actuated] = path[p];
    segment_[actuated] = accumulated;
    segment_yaw_[actuated] = yawOf(accumulated.linear());
    axis_sign_[actuated] = sign;
    accumulated = Eigen::Isometry3d::Identity();
    ++actuated;
  }
  if (actuated != 4)
    fail(source, std::string("the chain to ") + kOpticalFrame + " must have four actuated joints (" +
                     expected_types + "), found " + std::to_string(actuated));
  for (const LinkInfo& link : links_)
    if (link.joint_index == -2)
      fail(source, "actuated joint '" + link.joint + "' is not on the camera chain; not supported");

  tail_ = accumulated;
  if ((tail_.linear().col(1) - Eigen::Vector3d(0.0, 0.0, -1.0)).norm() > 1e-6)
    fail(source, std::string(kOpticalFrame) + " must have its y axis pointing down (horizontal line of sight)");
  optical_yaw_in_flange_ = std::atan2(tail_.linear()(1, 2), tail_.linear()(0, 2));

  const Eigen::Vector3d upper_arm = segment_[1].translation();
  const Eigen::Vector3d forearm = segment_[2].translation() + segment_[2].linear() * segment_[3].translation();
  if (upper_arm.head<2>().norm() < 1e-6 || forearm.head<2>().norm() < 1e-6)
    fail(source, "the two horizontal arm links must have non-zero length");

  joint_mask_.assign(links_.size(), 0u);
  for (std::size_t i = 0; i < links_.size(); ++i)
  {
    const LinkInfo& link = links_[i];
    if (link.parent >= 0)
      joint_mask_[i] = joint_mask_[link.parent];
    if (link.joint_index >= 0)
      joint_mask_[i] |= 1u << link.joint_index;
  }
}

std::vector<std::string> ScaraModel::jointNames() const
{
  std::vector<std::string> names;
  for (const auto& j : joints_)
    names.push_back(j.name);
  return names;
}

int ScaraModel::linkIndex(const std::string& name) const
{
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name)
      return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Isometry3d> ScaraModel::linkPoses(const JointVector& q) const
{
  std::vector<Eigen::Isometry3d> poses(links_.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < links_.size(); ++i)
  {
    const LinkInfo& link = links_[i];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (link.joint_index >= 0)
    {
      const double value = q[link.joint_index];
      if (joints_[link.joint_index].prismatic)
        motion.translation() = value * link.axis;
      else
        motion.linear() = Eigen::AngleAxisd(value, link.axis).toRotationMatrix();
    }
    poses[i] = poses[link.parent] * link.joint_origin * motion;
  }
  return poses;
}

Eigen::Isometry3d ScaraModel::linkPose(const JointVector& q, const std::string& link) const
{
  const int index = linkIndex(link);
  if (index < 0)
    throw std::invalid_argument("ScaraModel::linkPose: unknown link '" + link + "'");
  return linkPoses(q)[index];
}

Eigen::Isometry3d ScaraModel::opticalFramePose(const JointVector& q) const
{
  Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
  lift.translation() = Eigen::Vector3d(0.0, 0.0, axis_sign_[2] * q[2]);
  return segment_[0] * rotZ(axis_sign_[0] * q[0]) * segment_[1] * rotZ(axis_sign_[1] * q[1]) * segment_[2] * lift *
         segment_[3] * rotZ(axis_sign_[3] * q[3]) * tail_;
}

CameraPose ScaraModel::forward(const JointVector& q) const
{
  const Eigen::Isometry3d t = opticalFramePose(q);
  CameraPose pose;
  pose.position = t.translation();
  pose.yaw = std::atan2(t.linear()(1, 2), t.linear()(0, 2));
  return pose;
}

bool ScaraModel::inverse(const CameraPose& pose, const JointVector& seed, JointVector* q) const
{
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw))
    return false;
  // Heading of the flange frame (after the roll joint), and the roll axis point below it; from
  // the heading reduced to [-pi, pi], so that the joints of a huge heading are those of the
  // heading the rest of the simulator takes it for (CameraPose::reduced()).
  const double flange_yaw = pose.reduced().yaw - optical_yaw_in_flange_;
  const Eigen::Vector3d wrist = pose.position - rotZ(flange_yaw) * tail_.translation();

  const Eigen::Vector3d t0 = segment_[0].translation();
  const Eigen::Vector3d t1 = segment_[1].translation();
  const Eigen::Vector3d u = segment_[2].translation() + segment_[2].linear() * segment_[3].translation();
  const double l1 = t1.head<2>().norm(), k1 = std::atan2(t1.y(), t1.x());
  const double l2 = u.head<2>().norm(), k2 = std::atan2(u.y(), u.x());
  const Eigen::Vector2d v = wrist.head<2>() - t0.head<2>();

  // Planar two-link arm: |v|^2 = l1^2 + l2^2 + 2 l1 l2 cos(gamma).
  double cos_gamma = (v.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (std::fabs(cos_gamma) > 1.0 + 1e-12)
    return false;
  cos_gamma = std::max(-1.0, std::min(1.0, cos_gamma));

  JointVector lift_only = JointVector::Zero();
  lift_only[2] = (wrist.z() - t0.z() - t1.z() - u.z()) / axis_sign_[2];
  if (lift_only[2] < joints_[2].lower || lift_only[2] > joints_[2].upper)
    return false;

  bool found = false;
  JointVector best = JointVector::Zero();
  double best_cost = 0.0;
  for (double branch : { 1.0, -1.0 })
  {
    const double gamma = branch * std::acos(cos_gamma);
    const double a = std::atan2(v.y(), v.x()) - std::atan2(l2 * std::sin(gamma), l1 + l2 * std::cos(gamma));
    const double alpha1 = a - k1;
    const double alpha2 = a + gamma - k2;
    JointVector candidate = lift_only;
    const double raw[4] = { (alpha1 - segment_yaw_[0]) / axis_sign_[0],
                            (alpha2 - alpha1 - segment_yaw_[1]) / axis_sign_[1], 0.0,
                            (flange_yaw - alpha2 - segment_yaw_[2] - segment_yaw_[3]) / axis_sign_[3] };
    bool ok = true;
    for (int j : { 0, 1, 3 })
      ok = ok && nearestTurn(raw[j], seed[j], joints_[j].lower, joints_[j].upper, &candidate[j]);
    if (!ok)
      continue;
    const double cost = (candidate - seed).squaredNorm();
    if (!found || cost < best_cost)
    {
      best = candidate;
      best_cost = cost;
      found = true;
    }
  }
  if (found)
    *q = best;
  return found;
}

bool ScaraModel::withinLimits(const JointVector& q, double tolerance) const
{
  for (int j = 0; j < 4; ++j)
    if (!(q[j] >= joints_[j].lower - tolerance && q[j] <= joints_[j].upper + tolerance))
      return false;
  return true;
}

Eigen::Matrix4d ScaraModel::massMatrix(const JointVector& q) const
{
  const std::vector<Eigen::Isometry3d> poses = linkPoses(q);
  std::array<Eigen::Vector3d, 4> axis, point;
  for (int j = 0; j < 4; ++j)
  {
    const LinkInfo& link = links_[joint_link_[j]];
    const Eigen::Isometry3d frame = poses[link.parent] * link.joint_origin;
    axis[j] = frame.linear() * link.axis;
    point[j] = frame.translation();
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < links_.size(); ++i)
  {
    const LinkInfo& link = links_[i];
    if (!link.has_inertial || joint_mask_[i] == 0u)
      continue;
    const Eigen::Vector3d c = poses[i] * link.centre_of_mass;
    const Eigen::Matrix3d inertia = poses[i].linear() * link.inertia * poses[i].linear().transpose();
    Eigen::Matrix<double, 3, 4> jv = Eigen::Matrix<double, 3, 4>::Zero();
    Eigen::Matrix<double, 3, 4> jw = Eigen::Matrix<double, 3, 4>::Zero();
    for (int j = 0; j < 4; ++j)
    {
      if (!(joint_mask_[i] & (1u << j)))
        continue;
      if (joints_[j].prismatic)
        jv.col(j) = axis[j];
      else
      {
        jv.col(j) = axis[j].cross(c - point[j]);
        jw.col(j) = axis[j];
      }
    }
    m += link.mass * jv.transpose() * jv + jw.transpose() * inertia * jw;
  }
  return m;
}

JointVector ScaraModel::gravityCompensation(const JointVector& q, const Eigen::Vector3d& gravity) const
{
  const std::vector<Eigen::Isometry3d> poses = linkPoses(q);
  JointVector tau = JointVector::Zero();
  for (int j = 0; j < 4; ++j)
  {
    const LinkInfo& joint_link = links_[joint_link_[j]];
    const Eigen::Isometry3d frame = poses[joint_link.parent] * joint_link.joint_origin;
    const Eigen::Vector3d axis = frame.linear() * joint_link.axis;
    for (std::size_t i = 0; i < links_.size(); ++i)
    {
      const LinkInfo& link = links_[i];
      if (!link.has_inertial || !(joint_mask_[i] & (1u << j)))
        continue;
      const Eigen::Vector3d force = link.mass * gravity;
      const Eigen::Vector3d c = poses[i] * link.centre_of_mass;
      const double generalised =
          joints_[j].prismatic ? axis.dot(force) : axis.dot((c - frame.translation()).cross(force));
      tau[j] -= generalised;
    }
  }
  return tau;
}

CameraPose CameraPose::heading(const Eigen::Vector3d& position, double yaw)
{
  CameraPose pose;
  pose.position = position;
  pose.yaw = yaw;
  return pose;
}

CameraPose CameraPose::facing(const Eigen::Isometry3d& object, double distance, double yaw_near)
{
  Eigen::Isometry3d optical = object;
  optical.translation() -= distance * object.linear().col(2);
  return fromOptical(optical, yaw_near);
}

std::string describePose(const CameraPose& pose)
{
  std::ostringstream s;
  s << "(" << pose.position.x() << ", " << pose.position.y() << ", " << pose.position.z() << ") m, yaw " << pose.yaw
    << " rad";
  if (pose.pitch != 0.0 || pose.roll != 0.0)
    s << ", pitch " << pose.pitch << " rad, roll " << pose.roll << " rad";
  return s.str();
}

CameraPose CameraPose::reduced() const
{
  CameraPose r = *this;
  r.yaw = std::remainder(yaw, 2.0 * M_PI);
  r.roll = std::remainder(roll, 2.0 * M_PI);
  return r;
}

Eigen::Matrix3d CameraPose::rotation() const
{
  return ScaraModel::opticalRotation(yaw) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

CameraPose CameraPose::fromOptical(const Eigen::Isometry3d& optical, double yaw_near)
{
  // rotation() = Rz(yaw) Ry(-pitch) Rx(roll) opticalRotation(0): Z-Y-X angles of M below.
  const Eigen::Matrix3d m = optical.linear() * ScaraModel::opticalRotation(0.0).transpose();
  CameraPose pose;
  pose.position = optical.translation();
  pose.pitch = std::asin(std::max(-1.0, std::min(1.0, m(2, 0))));
  pose.roll = std::atan2(m(2, 1), m(2, 2));
  const double yaw = std::atan2(m(1, 0), m(0, 0));
  pose.yaw = yaw_near + std::remainder(yaw - yaw_near, 2.0 * M_PI);
  return pose;
}

Eigen::Matrix3d ScaraModel::opticalRotation(double yaw)
{
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d r;
  // Columns: optical x (right), y (down), z (line of sight) in the robot frame.
  r.col(0) = Eigen::Vector3d(s, -c, 0.0);
  r.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
  r.col(2) = Eigen::Vector3d(c, s, 0.0);
  return r;
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
