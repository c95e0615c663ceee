#include "fuzzy_visual_servo/sim/linear_move.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace sim
{
TrapezoidalProfile::TrapezoidalProfile(double max_rate, double acceleration) : acceleration_(acceleration)
{
  if (!(max_rate > 0.0) || !(acceleration > 0.0) || !std::isfinite(max_rate) || !std::isfinite(acceleration))
    throw std::invalid_argument("TrapezoidalProfile: max_rate and acceleration must be positive and finite");
  // Speeding up and slowing down at `acceleration` covers rate^2 / acceleration of the path.
  if (max_rate * max_rate / acceleration >= 1.0)
  {
    ramp_ = std::sqrt(1.0 / acceleration);
    peak_rate_ = acceleration * ramp_;
    duration_ = 2.0 * ramp_;
  }
  else
  {
    ramp_ = max_rate / acceleration;
    peak_rate_ = max_rate;
    duration_ = 1.0 / max_rate + ramp_;
  }
}

double TrapezoidalProfile::position(double tau) const
{
  if (duration_ == 0.0 || tau >= duration_)
    return 1.0;
  if (tau <= 0.0)
    return 0.0;
  if (tau < ramp_)
    return 0.5 * acceleration_ * tau * tau;
  const double remaining = duration_ - tau;
  if (remaining < ramp_)
    return 1.0 - 0.5 * acceleration_ * remaining * remaining;
  return 0.5 * acceleration_ * ramp_ * ramp_ + peak_rate_ * (tau - ramp_);
}

double TrapezoidalProfile::rate(double tau) const
{
  if (duration_ == 0.0 || tau <= 0.0 || tau >= duration_)
    return 0.0;
  return std::min({ peak_rate_, acceleration_ * tau, acceleration_ * (duration_ - tau) });
}

LinearMoveProfile::LinearMoveProfile(const CameraPose& start, const CameraPose& target, double start_time, double max_speed,
                       double acceleration, double max_yaw_rate)
  : start_(start), target_(target), start_time_(start_time)
{
  if (!start.position.allFinite() || !target.position.allFinite() || !std::isfinite(start.yaw) ||
      !std::isfinite(target.yaw) || !std::isfinite(start_time))
    throw std::invalid_argument("LinearMoveProfile: start, target and start time must be finite");
  if (!(max_speed > 0.0) || !(acceleration > 0.0) || !(max_yaw_rate > 0.0) || !std::isfinite(max_speed) ||
      !std::isfinite(acceleration) || !std::isfinite(max_yaw_rate))
    throw std::invalid_argument("LinearMoveProfile: speed, acceleration and yaw rate limits must be positive and finite");
  // Turn the short way round.
  yaw_change_ = std::remainder(target.yaw - start.yaw, 2.0 * M_PI);
  target_.yaw = start.yaw + yaw_change_;
  const double distance = (target.position - start.position).norm();
  const double turn = std::fabs(yaw_change_);
  if (distance == 0.0 && turn == 0.0)
    return;
  // In the normalised parameter the slower of translation and rotation sets the pace.
  double max_rate = std::numeric_limits<double>::infinity();
  double max_acceleration = std::numeric_limits<double>::infinity();
  if (distance > 0.0)
  {
    max_rate = max_speed / distance;
    max_acceleration = acceleration / distance;
  }
  if (turn > 0.0)
  {
    max_rate = std::min(max_rate, max_yaw_rate / turn);
    max_acceleration = std::min(max_acceleration, acceleration * (max_yaw_rate / max_speed) / turn);
  }
  profile_ = TrapezoidalProfile(max_rate, max_acceleration);
}

CameraPose LinearMoveProfile::reference(double t) const
{
  const double s = profile_.position(t - start_time_);
  CameraPose pose = start_;  // pitch and roll held
  pose.position = start_.position + s * (target_.position - start_.position);
  pose.yaw = start_.yaw + s * yaw_change_;
  return pose;
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
