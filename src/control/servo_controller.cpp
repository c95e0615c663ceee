#include "fuzzy_visual_servo/control/servo_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace fuzzy_visual_servo
{
namespace control
{
namespace
{
/// Coordinates, in a camera frame turned by `angle` about its own y axis (down; positive turns
/// the view to the right), of a vector given in the unturned frame.
Eigen::Vector3d turned(const Eigen::Vector3d& v, double angle)
{
  return Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()) * v;
}

/// Horizontal angle of a point off the optical axis, positive to the right [rad].
double bearing(const Eigen::Vector3d& p)
{
  return std::atan2(p.x(), p.z());
}

/// The range table F3_hat -> Z inverted: Z -> the area the L path shows at that distance.
fuzzy::TakagiSugenoTable invertRangeTable(const io::RuleTable& range)
{
  const std::vector<double>& f3 = range.table.centres();
  const std::vector<double>& z = range.table.outputs();
  std::vector<double> distances(z.rbegin(), z.rend()), areas(f3.rbegin(), f3.rend());
  try
  {
    return fuzzy::TakagiSugenoTable(distances, areas);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("range table '" + range.name + "': distances must fall strictly as F3 grows (" +
                                e.what() + ")");
  }
}
}  // namespace

const char* phaseName(ServoPhase phase)
{
  switch (phase)
  {
    case ServoPhase::Idle:
      return "IDLE";
    case ServoPhase::AToD:
      return "A_TO_D";
    case ServoPhase::DToT:
      return "D_TO_T";
    case ServoPhase::Arrived:
      return "ARRIVED";
    case ServoPhase::Lost:
      return "LOST";
  }
  return "UNKNOWN";
}

/// Everything the law needs, in the camera frame the robot will have when the new command
/// starts (one visual sample after the image), with the motion still pending then.
struct ServoController::Geometry
{
  Eigen::Vector3d object = Eigen::Vector3d::Zero();  ///< the square's centre [m]
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< T [m]
  Eigen::Vector3d target_now = Eigen::Vector3d::Zero();  ///< T in the frame of the image itself [m]
  Eigen::Vector3d move = Eigen::Vector3d::Zero();  ///< camera displacement until the next image [m]
  double turn = 0.0;                               ///< camera turn until the next image [rad]
  Eigen::Vector3d pending = Eigen::Vector3d::Zero(); ///< translation commanded, not yet executed [m]
  double pending_yaw = 0.0;                          ///< rotation about camera y not yet executed [rad]
  double distance_to_target_now = 0.0;               ///< at the image [m]
};

ServoController::ServoController(learning::FmfnnSet networks, const io::RuleTable& range_table,
                                 const ServoParameters& parameters)
  : networks_(std::move(networks)), area_at_distance_(invertRangeTable(range_table))
{
  setParameters(parameters);
}

void ServoController::setParameters(const ServoParameters& p)
{
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("ServoParameters: ") + name + ": must be positive and finite");
  };
  positive(p.approach_step, "approach_step");
  positive(p.max_translation, "max_translation");
  positive(p.max_rotation, "max_rotation");
  positive(p.f3_at_d, "f3_at_d");
  positive(p.target_distance, "target_distance");
  positive(p.position_tolerance, "position_tolerance");
  positive(p.angle_tolerance, "angle_tolerance");
  positive(p.lag_pole, "lag_pole");
  positive(p.sample_period, "sample_period");
  if (!(p.kp > 0.0 && p.kp <= 1.0))
    throw std::invalid_argument("ServoParameters: kp: must be in (0, 1] (Eq. 23, 24)");
  parameters_ = p;
}

void ServoController::start()
{
  // The robot is at rest when a servo begins (after a reset or an arrival): nothing pending.
  pending_translation_.setZero();
  pending_yaw_ = 0.0;
  queued_ = CameraIncrement();
  have_previous_f3_ = false;
  expected_target_.reset();
  target_motion_.setZero();
  enter(ServoPhase::AToD);
  resume_phase_ = ServoPhase::AToD;
}

void ServoController::stop()
{
  enter(ServoPhase::Idle);
}

void ServoController::enter(ServoPhase phase)
{
  if (phase != status_.phase)
    status_.samples_in_phase = 0;
  status_.phase = phase;
}

void ServoController::remember(const CameraIncrement& c)
{
  queued_ = c;
}

void ServoController::advanceModel()
{
  if (!parameters_.predict)
  {
    pending_translation_.setZero();
    pending_yaw_ = 0.0;
    return;
  }
  // The robot model: a command is applied one visual sample after its image and each axis then
  // follows it as a/(s + a), so over a sample the unexecuted part shrinks by exp(-a T). From the
  // previous image's frame to this one, then the command applied at this image:
  const double keep = std::exp(-parameters_.lag_pole * parameters_.sample_period);
  const double turn = pending_yaw_ * (1.0 - keep);
  pending_translation_ = turned(pending_translation_ * keep, turn) + queued_.translation;
  pending_yaw_ = pending_yaw_ * keep + queued_.rotation.y();
}

ServoController::Geometry ServoController::predictedGeometry(const estimation::PoseEstimate& e) const
{
  // The square and T in the camera frame of the image (Eq. 17-19): the centre lies along the
  // gaze angles at depth Z_c*; T lies Z_T in front of the face, whose normal the estimated
  // relative yaw beta and pitch alpha give.
  const Eigen::Isometry3d square = estimation::objectPoseInCamera(e);
  const Eigen::Vector3d object = square.translation();
  const Eigen::Vector3d target = square * Eigen::Vector3d(0.0, 0.0, -parameters_.target_distance);
  // ... and in the frame of the next image, when the new command is applied.
  const double keep = std::exp(-parameters_.lag_pole * parameters_.sample_period);
  const Eigen::Vector3d move = pending_translation_ * (1.0 - keep);
  const double turn = pending_yaw_ * (1.0 - keep);
  Geometry g;
  g.distance_to_target_now = target.norm();
  g.target_now = target;
  g.move = move;
  g.turn = turn;
  g.object = turned(object - move, turn);
  g.target = turned(target - move, turn);
  g.pending = turned(pending_translation_ * keep, turn);
  g.pending_yaw = pending_yaw_ * keep;
  return g;
}

double ServoController::gazeRotation(const Geometry& g, const Eigen::Vector3d& translation, double gain) const
{
  // Eq. (22), (24): E_beta re-aims at the square after this sample's translation; kp weighs the
  // gaze error the motion already under way would leave.
  const double left_by_pending = bearing(turned(g.object - g.pending, g.pending_yaw));
  const double after_translation = bearing(turned(g.object - g.pending - translation, g.pending_yaw));
  return (after_translation - left_by_pending) + gain * left_by_pending;
}

CameraIncrement ServoController::approachAlongLineOfSight(const Geometry& g) const
{
  CameraIncrement c;
  const double gaze = bearing(turned(g.object - g.pending, g.pending_yaw));
  // Eq. (14): a gaze error larger than one sample's rotation is turned away first, in place.
  if (std::abs(gaze) < parameters_.max_rotation)
  {
    const Eigen::Vector3d u = g.object.normalized();
    const Eigen::Vector3d across = g.pending - g.pending.dot(u) * u;
    c.translation = parameters_.approach_step * u - across;
  }
  c.rotation.y() = gazeRotation(g, c.translation, 1.0);
  return c;
}

CameraIncrement ServoController::approachTarget(const Geometry& g, double step) const
{
  // Eq. (19), (20): along the unit vector to T.
  const double distance = g.target.norm();
  return approachAlongLine(g, distance > 0.0 ? Eigen::Vector3d(g.target / distance) : Eigen::Vector3d::Zero(), step);
}

CameraIncrement ServoController::approachAlongLine(const Geometry& g, const Eigen::Vector3d& u, double step) const
{
  // What is already under way across the line is taken back, what is under way along it counts
  // toward the step.
  CameraIncrement c;
  c.translation = step * u - (g.pending - g.pending.dot(u) * u);
  c.rotation.y() = gazeRotation(g, c.translation, parameters_.kp);
  return c;
}

void ServoController::estimateTargetMotion(Geometry& g)
{
  // An alpha-beta tracker of T: the last image's prediction for this one (its filtered T moved
  // into this frame by the robot model, plus one sample of motion) against what this image
  // sees. Its position smooths the estimate's noise, its velocity is the square's motion.
  Eigen::Vector3d position = g.target_now;
  if (expected_target_)
  {
    const Eigen::Vector3d residual = g.target_now - *expected_target_;
    position = *expected_target_ + parameters_.target_position_gain * residual;
    target_motion_ += parameters_.target_velocity_gain * residual;
  }
  target_motion_ = turned(target_motion_, g.turn);  // into the next frame, with everything else
  const Eigen::Vector3d next = turned(position - g.move, g.turn);
  expected_target_ = next + target_motion_;
  if (parameters_.track && parameters_.predict_target_motion)
    g.target = next;
}

CameraIncrement ServoController::followTarget(const Geometry& g) const
{
  // Put the reference on T (where it will be, with the motion prediction): the pending motion
  // already takes the camera part of the way.
  Eigen::Vector3d aim = g.target;
  if (parameters_.predict_target_motion)
  {
    // T moves on during the sample before the command starts; then a lag a/(s + a) fed a
    // reference held over each sample ends a sample with y = r - (r - y0) e, e = exp(-a T), so a
    // ramp is followed without error at the sample instants when the reference leads the
    // target by T / (1 - e): lead by both.
    const double lead = 1.0 + 1.0 / (1.0 - std::exp(-parameters_.lag_pole * parameters_.sample_period));
    aim += lead * target_motion_;
  }
  CameraIncrement c;
  c.translation = aim - g.pending;
  c.rotation.y() = gazeRotation(g, c.translation, parameters_.kp);
  return c;
}

CameraIncrement ServoController::limit(CameraIncrement c) const
{
  // Scale rather than clip, so the direction survives the 11 mm per axis limit of §5.
  const double largest = c.translation.cwiseAbs().maxCoeff();
  if (largest > parameters_.max_translation)
    c.translation *= parameters_.max_translation / largest;
  c.rotation = c.rotation.cwiseMax(-parameters_.max_rotation).cwiseMin(parameters_.max_rotation);
  if (!parameters_.pitch_and_roll_actuated)
    c.rotation.x() = c.rotation.z() = 0.0;
  return c;
}

ServoCommand ServoController::update(const features::ImageFeatures& f, const estimation::PoseEstimate& e,
                                     const ApproachStepSource& approach_step)
{
  ServoCommand out;
  const bool seen = f.valid && e.valid;
  if (seen)
  {
    status_.f3 = f.f3;
    if (status_.phase != ServoPhase::DToT)
      status_.delta_f3 = have_previous_f3_ ? f.f3 - previous_f3_ : 0.0;
    previous_f3_ = f.f3;
    have_previous_f3_ = true;
  }
  advanceModel();
  const bool resting = status_.phase == ServoPhase::Idle || status_.phase == ServoPhase::Arrived;
  if (resting || !seen)
  {
    // A lost target stops the robot where it is (no new motion; what was commanded runs out),
    // and the servo resumes in the phase it left.
    if (!resting)
    {
      if (status_.phase != ServoPhase::Lost)
        resume_phase_ = status_.phase;
      enter(ServoPhase::Lost);
    }
    remember(CameraIncrement());
    ++status_.samples_in_phase;
    out.status = status_;
    return out;
  }
  if (status_.phase == ServoPhase::Lost)
    enter(resume_phase_);

  Geometry g = predictedGeometry(e);
  estimateTargetMotion(g);
  status_.target_motion = target_motion_;
  status_.position_error = g.distance_to_target_now;
  status_.yaw_error = e.beta;
  status_.gaze_error = e.g_beta;
  status_.f3_equivalent = area_at_distance_.evaluate(parameters_.target_distance + g.distance_to_target_now);

  if (status_.phase == ServoPhase::AToD && f.f3 >= parameters_.f3_at_d)
    enter(ServoPhase::DToT);  // delta_f3 keeps the value of this sample: the delta_F3 at D

  CameraIncrement c;
  if (status_.phase == ServoPhase::AToD)
    c = approachAlongLineOfSight(g);
  else
  {
    // At rest: all that was commanded, the command applied at this image included, has run out.
    const bool settled = pending_translation_.norm() < 0.5 * parameters_.position_tolerance &&
                         std::abs(pending_yaw_) < 0.5 * parameters_.angle_tolerance;
    if (!parameters_.track && !approach_step && settled &&
        g.distance_to_target_now < parameters_.position_tolerance &&
        std::abs(e.beta) < parameters_.angle_tolerance && std::abs(e.g_beta) < parameters_.angle_tolerance)
    {
      enter(ServoPhase::Arrived);
      remember(CameraIncrement());
      out.status = status_;
      return out;
    }
    if (parameters_.track && !approach_step)
      c = followTarget(g);
    else
    {
      double step;
      if (approach_step)
        step = approach_step(f.f3);
      else
      {
        // Eq. (12): Psi from the networks of the two nearest trajectory classes, on the area the
        // learning path shows at this distance to T (F3 itself off the learning path).
        step = networks_.step(status_.f3_equivalent, status_.delta_f3);
        // Never more than what is left to T once the motion under way has run out.
        step = std::min(step, g.target.norm() - g.pending.dot(g.target.normalized()));
      }
      status_.approach_step = step;
      // A learning trial's step is the paper's deltaX3, toward the square along the line of
      // sight (Eq. 4): past T the line to T would point away and flip the sign Eq. (11) needs.
      c = approach_step ? approachAlongLine(g, g.object.normalized(), step) : approachTarget(g, step);
    }
  }
  if (parameters_.pitch_and_roll_actuated)
    c.rotation.z() = parameters_.roll_gain * (0.0 - e.gamma);
  c = limit(c);
  remember(c);
  ++status_.samples_in_phase;
  out.increment = c;
  out.status = status_;
  return out;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
