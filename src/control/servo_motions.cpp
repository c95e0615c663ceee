// ServoController's increments: the gaze and pitch rotations, the A->D approach along the line
// of sight, the D->T approach along the L path with the networks' step, the tracking of T, and
// the limits of one sample.
#include "fuzzy_visual_servo/control/servo_controller.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <stdexcept>

#include <Eigen/Geometry>
#include "servo_geometry.h"

namespace fuzzy_visual_servo
{
namespace control
{
double ServoController::gazeRotation(const Geometry& g, const Eigen::Vector3d& translation, double gain) const
{
  // Eq. (22), (24): E_beta re-aims at the square after this sample's translation; kp weighs the
  // gaze error the motion already under way would leave.
  const double left_by_pending = detail::bearing(detail::turned(g.object - g.pending, g.pending_yaw));
  const double after_translation = detail::bearing(detail::turned(g.object - g.pending - translation, g.pending_yaw));
  return (after_translation - left_by_pending) + gain * left_by_pending;
}

double ServoController::pitchRotation(const Geometry& g, const Eigen::Vector3d& translation, double gain) const
{
  // Eq. (21), (23) likewise about camera x: E_alpha keeps the square's centre at the height of
  // the optical axis after the translation, kp g_alpha corrects what is left. A positive
  // rotation about camera +x (right) turns the line of sight up, so a square below the axis
  // (positive elevation, image y down) needs a negative one.
  // The pitch still under way (the predictive law's model) is counted as done.
  const double left = detail::elevation(detail::pitched(g.object - g.pending, g.pending_pitch));
  const double after_translation = detail::elevation(detail::pitched(g.object - g.pending - translation, g.pending_pitch));
  return -((after_translation - left) + gain * left);
}

CameraIncrement ServoController::approachAlongLineOfSight(const Geometry& g) const
{
  CameraIncrement c;
  const double gaze = detail::bearing(detail::turned(g.object - g.pending, g.pending_yaw));
  // Eq. (14): a gaze error larger than one sample's rotation is turned away first, in place.
  if (std::abs(gaze) < parameters_.max_rotation)
  {
    const Eigen::Vector3d u = g.object.normalized();
    c.translation = parameters_.approach_step * u - detail::across(g.pending, u);
  }
  c.rotation.y() = gazeRotation(g, c.translation, 1.0);
  c.rotation.x() = pitchRotation(g, c.translation, 1.0);
  return c;
}

CameraIncrement ServoController::approachAlongLine(const Geometry& g, const Eigen::Vector3d& u, double step,
                                                   std::optional<double> under_way) const
{
  // Eq. (20): Psi along the unit vector u. The predictive law takes back what is already under
  // way across the line, and along it what exceeds the motion credited as under way (by
  // default all of it is credited; for the paper's law nothing is pending).
  CameraIncrement c;
  const double along = under_way ? *under_way : g.pending.dot(u);
  c.translation = (step + along) * u - g.pending;
  c.rotation.y() = gazeRotation(g, c.translation, parameters_.kp);
  c.rotation.x() = pitchRotation(g, c.translation, parameters_.kp);
  return c;
}

CameraIncrement ServoController::trackTarget(const Geometry& g, double step) const
{
  if (!parameters_.predict_target_motion)
    return approachAlongLine(g, towardSquareThroughTarget(g), step);
  // The square's motion is carried by a feed-forward of one sample of it; the networks' step
  // closes what is left to the led aim, along the line to it.
  const Eigen::Vector3d aim = g.target + trackingLead(g) * target_motion_;
  const Eigen::Vector3d u = (g.before_target ? 1.0 : -1.0) * detail::unit(aim - g.pending);
  CameraIncrement c;
  c.translation = target_motion_ + step * u - detail::across(g.pending, u);
  c.rotation.y() = gazeRotation(g, c.translation, parameters_.kp);
  c.rotation.x() = pitchRotation(g, c.translation, parameters_.kp);
  return c;
}

Eigen::Vector3d ServoController::towardSquareThroughTarget(const Geometry& g) const
{
  // On the L path Psi is a step toward the square: toward T before it, away from T past it.
  // Off it, the same along the line through T.
  return g.before_target ? detail::unit(g.target) : Eigen::Vector3d(-detail::unit(g.target));
}

double ServoController::networkStep(double f3)
{
  // The networks were learnt from D on, F3 >= F3^D. Only off the L path, where the line to T is
  // longer than the L path's D -> T, does an approach need a step for a smaller area: the speed
  // with which its class passed D, Eq. (3)'s "F3 Small -> deltaX3 Large" (the step at D), so that
  // it arrives where the networks begin as a learning trial of its class does.
  if (f3 < parameters_.f3_at_d)
    return arrivalStep();
  // Eq. (12), (20): Psi from the networks of the two classes Eq. (12) brackets, on the area the
  // learning path shows at this distance to T (F3 itself on the learning path), as the
  // networks learnt it: on the image's own view, the motion still under way included. On the L
  // path Psi is along camera z, where the robot executes at most max_translation of it; a weight
  // learnt beyond that taught nothing more, and off the path (where the per-axis limit would let
  // a diagonal step be longer) the step keeps that limit.
  const double step = networks_.step(f3, status_.delta_f3);
  if (std::abs(step) > parameters_.max_translation)
    status_.limited = true;
  return std::clamp(step, -parameters_.max_translation, parameters_.max_translation);
}

CameraIncrement ServoController::limit(CameraIncrement c, bool* limited) const
{
  const CameraIncrement asked = c;
  // Scale rather than clip, so the direction survives the 11 mm per axis limit of §5.
  const double largest = c.translation.cwiseAbs().maxCoeff();
  if (largest > parameters_.max_translation)
    c.translation *= parameters_.max_translation / largest;
  c.rotation = c.rotation.cwiseMax(-parameters_.max_rotation).cwiseMin(parameters_.max_rotation);
  *limited = c.translation != asked.translation || c.rotation != asked.rotation;
  if (!parameters_.pitch_and_roll_actuated)
    c.rotation.x() = c.rotation.z() = 0.0;
  return c;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
