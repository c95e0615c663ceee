#ifndef FUZZY_VISUAL_SERVO_SIM_LINEAR_MOVE_H
#define FUZZY_VISUAL_SERVO_SIM_LINEAR_MOVE_H

#include "fuzzy_visual_servo/sim/scara_model.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// Trapezoidal velocity profile of a path parameter s from 0 to 1: constant acceleration up to
/// the maximum rate, cruise, constant deceleration; triangular when the path is too short to
/// reach the maximum rate.
class TrapezoidalProfile
{
public:
  /// A path of zero length: s = 1 from the start.
  TrapezoidalProfile() = default;
  /// @param max_rate     largest ds/dt [1/s], > 0
  /// @param acceleration |d2s/dt2| while speeding up and slowing down [1/s^2], > 0
  /// @throws std::invalid_argument for non-positive or non-finite input.
  TrapezoidalProfile(double max_rate, double acceleration);

  double position(double tau) const;  ///< s at time tau [s] after the start
  double rate(double tau) const;      ///< ds/dt [1/s]
  double accelerationEnd() const { return ramp_; }                ///< [s] after the start
  double decelerationStart() const { return duration_ - ramp_; }  ///< [s] after the start
  double duration() const { return duration_; }                   ///< [s]

private:
  double acceleration_ = 0.0;
  double peak_rate_ = 0.0;
  double ramp_ = 0.0;
  double duration_ = 0.0;
};

/// The "linear move" of industrial controllers (paper Sec. 3, Fig. 6): the camera reference runs
/// along the straight line from a start pose to a target at the maximum speed, with a
/// trapezoidal speed profile; the heading turns in step with it (same normalised profile).
/// The robot follows the reference through its first-order lag.
class LinearMoveProfile
{
public:
  /// @param max_speed     translation speed limit [m/s], > 0
  /// @param acceleration  translation acceleration [m/s^2], > 0
  /// @param max_yaw_rate  heading rate limit [rad/s], > 0; the heading acceleration is scaled
  ///                      like the translation's, acceleration * max_yaw_rate / max_speed
  /// @throws std::invalid_argument for non-positive limits or non-finite poses.
  LinearMoveProfile(const CameraPose& start, const CameraPose& target, double start_time, double max_speed,
             double acceleration, double max_yaw_rate);

  /// Reference pose at sim time t [s]: the start before start_time, the target after the end.
  CameraPose reference(double t) const;
  double startTime() const { return start_time_; }
  double accelerationEndTime() const { return start_time_ + profile_.accelerationEnd(); }  ///< t_A [s]
  double decelerationStartTime() const { return start_time_ + profile_.decelerationStart(); }  ///< t_D [s]
  double endTime() const { return start_time_ + profile_.duration(); }  ///< reference arrives [s]
  const CameraPose& start() const { return start_; }
  const CameraPose& target() const { return target_; }

private:
  CameraPose start_;
  CameraPose target_;
  double yaw_change_ = 0.0;
  double start_time_ = 0.0;
  TrapezoidalProfile profile_;
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_LINEAR_MOVE_H
