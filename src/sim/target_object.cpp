#include "fuzzy_visual_servo/sim/target_object.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fuzzy_visual_servo/sim/scara_model.h"

namespace fuzzy_visual_servo
{
namespace sim
{
TargetObject::TargetObject(double side, const Eigen::Vector3d& centre, double yaw, double pitch)
  : side_(side), start_(centre), end_(centre)
{
  if (!(side > 0.0) || !std::isfinite(side))
    throw std::invalid_argument("TargetObject: side must be positive");
  setCentre(centre);
  setOrientation(yaw, pitch);
}

void TargetObject::setCentre(const Eigen::Vector3d& centre)
{
  if (!centre.allFinite())
    throw std::invalid_argument("TargetObject::setCentre: centre must be finite");
  start_ = end_ = centre;
  speed_ = 0.0;
  start_time_ = 0.0;
}

void TargetObject::setOrientation(double yaw, double pitch)
{
  if (!std::isfinite(yaw) || !std::isfinite(pitch))
    throw std::invalid_argument("TargetObject::setOrientation: yaw and pitch must be finite");
  yaw_ = yaw;
  pitch_ = pitch;
}

void TargetObject::setMotion(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double speed, double start_time)
{
  if (!start.allFinite() || !end.allFinite() || !std::isfinite(start_time))
    throw std::invalid_argument("TargetObject::setMotion: start, end and start time must be finite");
  if (!(speed >= 0.0) || !std::isfinite(speed))
    throw std::invalid_argument("TargetObject::setMotion: speed must be finite and >= 0");
  start_ = start;
  end_ = end;
  speed_ = speed;
  start_time_ = start_time;
}

Eigen::Vector3d TargetObject::centre(double t) const
{
  const double length = (end_ - start_).norm();
  if (length == 0.0 || speed_ == 0.0 || t <= start_time_)
    return start_;
  const double travelled = std::min(length, speed_ * (t - start_time_));
  return start_ + (end_ - start_) * (travelled / length);
}

bool TargetObject::moving(double t) const
{
  const double length = (end_ - start_).norm();
  return speed_ > 0.0 && length > 0.0 && t >= start_time_ && speed_ * (t - start_time_) < length;
}

Eigen::Isometry3d TargetObject::pose(double t) const
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Turned like a heading-0 camera, then yawed about the vertical, then pitched about its own x.
  pose.linear() = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                  ScaraModel::opticalRotation(0.0) * Eigen::AngleAxisd(pitch_, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.translation() = centre(t);
  return pose;
}

std::array<Eigen::Vector3d, 4> TargetObject::corners(double t) const
{
  const double h = 0.5 * side_;
  const Eigen::Isometry3d p = pose(t);
  return { p * Eigen::Vector3d(-h, -h, 0.0), p * Eigen::Vector3d(h, -h, 0.0), p * Eigen::Vector3d(h, h, 0.0),
           p * Eigen::Vector3d(-h, h, 0.0) };
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
