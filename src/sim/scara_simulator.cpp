#include "fuzzy_visual_servo/sim/scara_simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
const Scenario& validated(const Scenario& scenario)
{
  validateScenario(scenario);
  return scenario;
}

std::uint64_t stepsIn(double period, double step)
{
  return static_cast<std::uint64_t>(std::llround(period / step));
}

/// Fig. 6: each actuated axis responds as a/(s + a) (a = 6.5 1/s in the paper).
/// Exact discretisation of dy/dt = a (r - y) over h for a reference that changes linearly from
/// r0 to r1 within the period (first-order hold; a step at the start is r0 = r1).
double lagStep(double y, double r0, double r1, double a, double h)
{
  const double decay = std::exp(-a * h);
  const double gain = 1.0 - decay;
  return decay * y + gain * r0 + (r1 - r0) * (1.0 - gain / (a * h));
}

Eigen::Isometry3d opticalFrame(const CameraPose& pose)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = pose.rotation();
  t.translation() = pose.position;
  return t;
}

/// The rotation vector of r [rad].
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& r)
{
  const Eigen::AngleAxisd a(r);
  return a.angle() * a.axis();
}

/// The rotation of a rotation vector [rad].
Eigen::Matrix3d fromRotationVector(const Eigen::Vector3d& v)
{
  const double angle = v.norm();
  return angle > 0.0 ? Eigen::AngleAxisd(angle, v / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

/// camera_link (x forward, z up) in the optical frame (z forward, x right, y down).
Eigen::Matrix3d linkInOptical()
{
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0.0, 0.0, 1.0);
  r.col(1) = Eigen::Vector3d(-1.0, 0.0, 0.0);
  r.col(2) = Eigen::Vector3d(0.0, -1.0, 0.0);
  return r;
}

}  // namespace

ScaraSimulator::ScaraSimulator(const Scenario& scenario, const std::string& urdf_path)
  : scenario_(validated(scenario))
  , model_(ScaraModel::fromUrdfFile(urdf_path))
  , bullet_(scenario.robot.kind == RobotKind::Scara ? new BulletScara(model_, scenario.servo.gravity) : nullptr)
  , free_(scenario.robot.kind == RobotKind::FreeCamera
              ? new BulletFreeCamera(scenario.robot.mass, scenario.robot.size, scenario.servo.gravity)
              : nullptr)
  , renderer_(scenario.camera.intrinsics(), scenario.render, scenario.seed, scenario.camera.distortion)
  , object_(scenario.object.side, scenario.object.centre, scenario.object.yaw, scenario.object.pitch)
  , dt_(scenario.timing.physics_step)
  , control_period_(scenario.timing.control_period)
  , steps_per_control_(stepsIn(scenario.timing.control_period, scenario.timing.physics_step))
  , steps_per_visual_(stepsIn(scenario.timing.visual_period, scenario.timing.physics_step))
  , kp_(scenario.servo.bandwidth * scenario.servo.bandwidth)
  , kd_(2.0 * scenario.servo.damping_ratio * scenario.servo.bandwidth)
{
  q_to_ = scenario.servo.home_joints;
  reset(scenario.start);
}

void ScaraSimulator::reset(const Eigen::Vector3d& camera_position, double yaw)
{
  reset(CameraPose::heading(camera_position, yaw));
}

void ScaraSimulator::reset(const CameraPose& requested)
{
  corners_at_period_start_.reset();  // a jump, not a motion during an exposure
  const CameraPose pose = requested.reduced();
  if (free_)
  {
    if (!pose.allFinite() || !(std::fabs(pose.pitch) < 0.5 * M_PI))
      throw std::invalid_argument("ScaraSimulator::reset: camera pose " + describePose(pose) +
                                  " is not a finite pose with |pitch| < pi/2");
    free_->setPose(opticalFrame(pose));
    segment_from_ = segment_to_ = pose;
  }
  else
  {
    JointVector q;
    if (pose.pitch != 0.0 || pose.roll != 0.0)
      throw std::invalid_argument("ScaraSimulator::reset: camera pose " + describePose(pose) +
                                  ": the SCARA has no pitch or roll axis (its camera's line of sight stays "
                                  "horizontal); give pitch and roll 0, or use robot.kind free_camera");
    if (!pose.allFinite() || !model_.inverse(pose, q_to_, &q))
      throw std::invalid_argument("ScaraSimulator::reset: camera pose " + describePose(pose) + " is out of reach");
    bullet_->setJointState(q, JointVector::Zero());
    q_from_ = q_to_ = q;
    inertia_ = model_.massMatrix(q);
    gravity_effort_ = model_.gravityCompensation(q, scenario_.servo.gravity);
  }
  step_ = 0;
  segment_start_ = 0;
  // The lag state is the exact pose asked for, not the float joint state read back.
  goal_ = tick_pose_ = pose;
  pending_.clear();
  move_.reset();
  move_info_.reset();
  stats_ = CommandStatistics();
  object_.setCentre(scenario_.object.centre);
  object_.setOrientation(scenario_.object.yaw, scenario_.object.pitch);
  renderer_.reseed(scenario_.seed);
}

bool ScaraSimulator::command(const CameraIncrement& increment)
{
  const std::uint64_t due = step_ / steps_per_visual_ + static_cast<std::uint64_t>(scenario_.timing.command_delay_samples);
  if (!increment.allFinite())
  {
    ++stats_.rejected_non_finite;
    pending_.push_back({ due, CameraIncrement(), true });
    return false;
  }
  pending_.push_back({ due, increment, false });
  return true;
}

const LinearMoveInfo& ScaraSimulator::startLinearMove(const Eigen::Vector3d& target)
{
  CameraPose pose = tick_pose_;  // the free camera keeps its pitch and roll too
  pose.position = target;
  return beginMove(pose);
}

const LinearMoveInfo& ScaraSimulator::startLinearMove(const Eigen::Vector3d& target, double yaw)
{
  CameraPose pose = tick_pose_;
  pose.position = target;
  pose.yaw = yaw;
  return beginMove(pose);
}

double ScaraSimulator::nextTickTime() const
{
  const std::uint64_t tick = (step_ + steps_per_control_ - 1) / steps_per_control_;
  return static_cast<double>(tick * steps_per_control_) * dt_;
}

const LinearMoveInfo& ScaraSimulator::beginMove(const CameraPose& requested)
{
  const CameraPose target = requested.reduced();
  JointVector q;
  if (!target.allFinite() || (!free_ && !model_.inverse(target, q_to_, &q)))
    throw std::invalid_argument("ScaraSimulator::startLinearMove: target " + describePose(target) + " is out of reach");
  pending_.clear();
  const MotionConfig& m = scenario_.motion;
  const double visual_period = scenario_.timing.visual_period;
  const double start_time = nextTickTime();
  move_.emplace(tick_pose_, target, start_time, m.max_translation_per_sample / visual_period,
                m.linear_move_acceleration, m.max_rotation_per_sample / visual_period);

  LinearMoveInfo info;
  info.start = move_->start();
  info.target = move_->target();
  info.start_time = start_time;
  info.acceleration_end_time = move_->accelerationEndTime();
  info.deceleration_start_time = move_->decelerationStartTime();
  info.reference_end_time = move_->endTime();
  info.reference_a = move_->reference(info.acceleration_end_time).position;
  info.reference_d = move_->reference(info.deceleration_start_time).position;
  info.active = true;
  // Run the same lag over the control ticks to find where the camera will be at t_A and t_D;
  // between ticks the set points, and so the camera, move linearly.
  CameraPose y = tick_pose_;
  const auto interpolate = [&](double t, double t0, const CameraPose& y0, const CameraPose& y1) {
    return y0.position + (t - t0) / control_period_ * (y1.position - y0.position);
  };
  bool have_a = false;
  for (double t = start_time; !(have_a && t > info.deceleration_start_time); t += control_period_)
  {
    const CameraPose next = lag(y, move_->reference(t), move_->reference(t + control_period_));
    if (!have_a && info.acceleration_end_time <= t + control_period_)
    {
      info.a = interpolate(info.acceleration_end_time, t, y, next);
      have_a = true;
    }
    if (info.deceleration_start_time >= t && info.deceleration_start_time <= t + control_period_)
      info.d = interpolate(info.deceleration_start_time, t, y, next);
    y = next;
  }
  move_info_ = info;
  return *move_info_;
}

void ScaraSimulator::cancelMove()
{
  if (!move_)
    return;
  goal_ = move_->reference(time());
  move_.reset();
  if (move_info_)
  {
    move_info_->active = false;
    move_info_->cancelled = true;
  }
}

void ScaraSimulator::setObjectMotion(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double speed)
{
  corners_at_period_start_.reset();
  object_.setMotion(start, end, speed, time());
}

void ScaraSimulator::setObjectCentre(const Eigen::Vector3d& centre)
{
  corners_at_period_start_.reset();
  object_.setCentre(centre);
}

void ScaraSimulator::setObjectOrientation(double yaw, double pitch)
{
  corners_at_period_start_.reset();
  object_.setOrientation(yaw, pitch);
}

void ScaraSimulator::advance()
{
  if (step_ % steps_per_visual_ == 0)
    onVisualSample(step_ / steps_per_visual_);
  if (step_ % steps_per_control_ == 0)
    onControlTick();
  if (free_)
  {
    advanceFreeCamera();
    ++step_;
    return;
  }

  // Computed torque: the joint error obeys e'' + kd e' + kp e = 0 up to the neglected Coriolis
  // terms, with inertia and gravity from the URDF model at the period's start posture.
  const double fraction = static_cast<double>(step_ - segment_start_) / static_cast<double>(steps_per_control_);
  const JointVector q_ref = q_from_ + fraction * (q_to_ - q_from_);
  const JointVector qd_ref = (q_to_ - q_from_) / control_period_;
  const JointVector q = bullet_->jointPositions();
  const JointVector qd = bullet_->jointVelocities();
  JointVector effort = inertia_ * (kp_ * (q_ref - q) + kd_ * (qd_ref - qd)) + gravity_effort_;
  for (int j = 0; j < 4; ++j)
  {
    const JointInfo& joint = model_.joints()[j];
    effort[j] = std::max(-joint.effort, std::min(joint.effort, effort[j] + joint.damping * qd_ref[j]));
  }
  bullet_->step(effort, dt_);
  ++step_;
}

void ScaraSimulator::advanceFreeCamera()
{
  // The same servo as the joints', on the body's six coordinates: the error of position and of
  // orientation (a rotation vector) obeys e'' + kd e' + kp e = 0, the reference interpolated
  // over the control period as the joint set points are (linearly, and along the rotation's
  // axis), with the body's weight compensated. A cube's inertia is the same about every axis,
  // so the torque needs no gyroscopic term.
  const double fraction = static_cast<double>(step_ - segment_start_) / static_cast<double>(steps_per_control_);
  const Eigen::Vector3d p_ref = segment_from_.position + fraction * (segment_to_.position - segment_from_.position);
  const Eigen::Vector3d v_ref = (segment_to_.position - segment_from_.position) / control_period_;
  const Eigen::Matrix3d r_from = segment_from_.rotation();
  const Eigen::Vector3d turn = rotationVector(segment_to_.rotation() * r_from.transpose());
  const Eigen::Matrix3d r_ref = fromRotationVector(fraction * turn) * r_from;
  const Eigen::Vector3d w_ref = turn / control_period_;
  const Eigen::Isometry3d pose = free_->pose();
  const Eigen::Vector3d force =
      free_->mass() * (kp_ * (p_ref - pose.translation()) + kd_ * (v_ref - free_->linearVelocity()) -
                       scenario_.servo.gravity);
  const Eigen::Vector3d torque =
      free_->inertia() * (kp_ * rotationVector(r_ref * pose.linear().transpose()) + kd_ * (w_ref - free_->angularVelocity()));
  free_->step(force, torque, dt_);
}

bool ScaraSimulator::stepControlPeriod()
{
  if (renderer_.settings().exposure_time > 0.0)
    corners_at_period_start_ = objectCornersInCamera();
  do
    advance();
  while (step_ % steps_per_control_ != 0);
  return step_ % steps_per_visual_ == 0;
}

void ScaraSimulator::stepToVisualSample()
{
  while (!stepControlPeriod())
  {
  }
}

VisualSample ScaraSimulator::stepVisualSample()
{
  stepToVisualSample();
  VisualSample sample;
  sample.time = time();
  sample.camera = cameraPose();
  sample.image = renderImage();
  return sample;
}

cv::Mat ScaraSimulator::renderImage()
{
  if (object_hidden_)
    return renderer_.render({});
  const auto corners = objectCornersInCamera();
  const double exposure = renderer_.settings().exposure_time;
  if (!(exposure > 0.0) || !corners_at_period_start_)
    return renderer_.render(std::vector<Eigen::Vector3d>(corners.begin(), corners.end()));
  // The views at the middles of kExposureSubframes equal slices of [now - exposure, now].
  std::vector<std::vector<Eigen::Vector3d>> views;
  for (int k = 0; k < kExposureSubframes; ++k)
  {
    const double back = std::min(1.0, exposure * (k + 0.5) / kExposureSubframes / control_period_);
    std::vector<Eigen::Vector3d> view;
    for (std::size_t i = 0; i < corners.size(); ++i)
      view.push_back(corners[i] + back * ((*corners_at_period_start_)[i] - corners[i]));
    views.push_back(std::move(view));
  }
  return renderer_.renderExposure(views);
}

void ScaraSimulator::onVisualSample(std::uint64_t sample)
{
  while (!pending_.empty() && pending_.front().due_sample <= sample)
  {
    const Pending p = pending_.front();
    pending_.pop_front();
    if (p.hold)
      hold();
    else
      applyIncrement(p.increment);
  }
}

void ScaraSimulator::hold()
{
  cancelMove();
  // The lag output at this tick: with the reference there, the camera stops here.
  goal_ = tick_pose_;
}

void ScaraSimulator::applyIncrement(const CameraIncrement& increment)
{
  const MotionConfig& m = scenario_.motion;
  if (free_)
  {
    const Eigen::Vector3d t_limit = Eigen::Vector3d::Constant(m.max_translation_per_sample);
    const Eigen::Vector3d r_limit = Eigen::Vector3d::Constant(m.max_rotation_per_sample);
    const Eigen::Vector3d translation = increment.translation.cwiseMax(-t_limit).cwiseMin(t_limit);
    const Eigen::Vector3d rotation = increment.rotation.cwiseMax(-r_limit).cwiseMin(r_limit);
    if (translation != increment.translation || rotation != increment.rotation)
      ++stats_.saturated;
    ++stats_.applied;
    cancelMove();
    // In the camera frame of the image it answers, the camera as it is now: the translation
    // along its axes, the rotation about them, applied to the goal.
    const Eigen::Matrix3d camera = cameraOpticalPose().linear();
    const Eigen::Matrix3d turn = camera * fromRotationVector(rotation) * camera.transpose();
    Eigen::Isometry3d goal = opticalFrame(goal_);
    goal.translation() += camera * translation;
    goal.linear() = turn * goal.linear();
    goal_ = CameraPose::fromOptical(goal, goal_.yaw);
    return;
  }
  Eigen::Vector3d translation = increment.translation;
  const Eigen::Vector3d limit = Eigen::Vector3d::Constant(m.max_translation_per_sample);
  translation = translation.cwiseMax(-limit).cwiseMin(limit);
  const double turn = std::max(-m.max_rotation_per_sample, std::min(m.max_rotation_per_sample, increment.rotation.y()));
  if (translation != increment.translation || turn != increment.rotation.y())
    ++stats_.saturated;
  if (increment.rotation.x() != 0.0 || increment.rotation.z() != 0.0)
    ++stats_.unactuated;
  ++stats_.applied;
  cancelMove();
  // The increment is expressed in the camera frame of the image it answers, i.e. the camera as
  // it is now; a turn about camera +y (pointing down) lowers the heading.
  goal_.position += ScaraModel::opticalRotation(cameraPose().yaw) * translation;
  goal_.yaw -= turn;
}

CameraPose ScaraSimulator::referenceAt(double t) const
{
  return move_ ? move_->reference(t) : goal_;
}

CameraPose ScaraSimulator::lag(const CameraPose& y, const CameraPose& r_now, const CameraPose& r_next) const
{
  const double a = scenario_.motion.lag_pole;
  CameraPose out;
  for (int i = 0; i < 3; ++i)
    out.position[i] = lagStep(y.position[i], r_now.position[i], r_next.position[i], a, control_period_);
  out.yaw = lagStep(y.yaw, r_now.yaw, r_next.yaw, scenario_.motion.rotation_lag_pole, control_period_);
  if (free_)
  {
    // Each angle as its own axis, as the heading (the free camera's pitch stays off +-pi/2).
    out.pitch = lagStep(y.pitch, r_now.pitch, r_next.pitch, scenario_.motion.rotation_lag_pole, control_period_);
    out.roll = lagStep(y.roll, r_now.roll, r_next.roll, scenario_.motion.rotation_lag_pole, control_period_);
  }
  return out;
}

bool ScaraSimulator::feasible(const CameraPose& pose, JointVector* q) const
{
  if (free_)
  {
    *q = JointVector::Zero();
    return pose.allFinite();
  }
  if (!model_.inverse(pose, q_to_, q))
    return false;
  for (int j = 0; j < 4; ++j)
    if (std::fabs((*q)[j] - q_to_[j]) > model_.joints()[j].velocity * control_period_)
      return false;
  return true;
}

void ScaraSimulator::onControlTick()
{
  const double now = time();
  CameraPose next = lag(tick_pose_, referenceAt(now), referenceAt(now + control_period_));
  JointVector q;
  if (!feasible(next, &q))
  {
    // Bisect for the farthest feasible point toward the lag's next pose and stop there.
    const CameraPose from = tick_pose_;
    double lo = 0.0, hi = 1.0;
    JointVector q_lo = q_to_;
    for (int i = 0; i < 40; ++i)
    {
      const double mid = 0.5 * (lo + hi);
      CameraPose p;
      p.position = from.position + mid * (next.position - from.position);
      p.yaw = from.yaw + mid * (next.yaw - from.yaw);
      JointVector q_mid;
      if (feasible(p, &q_mid))
      {
        lo = mid;
        q_lo = q_mid;
      }
      else
        hi = mid;
    }
    next.position = from.position + lo * (next.position - from.position);
    next.yaw = from.yaw + lo * (next.yaw - from.yaw);
    q = q_lo;
    cancelMove();
    goal_ = next;
    ++stats_.workspace_limited;
  }
  segment_start_ = step_;
  if (free_)
  {
    segment_from_ = tick_pose_;
    segment_to_ = next;
  }
  else
  {
    q_from_ = q_to_;
    q_to_ = q;
    inertia_ = model_.massMatrix(q_from_);
    gravity_effort_ = model_.gravityCompensation(q_from_, scenario_.servo.gravity);
  }
  tick_pose_ = next;

  if (move_ && now + control_period_ >= move_->endTime())
  {
    const CameraPose& target = move_->target();
    if ((next.position - target.position).norm() <= scenario_.motion.arrival_position_tolerance &&
        std::fabs(next.yaw - target.yaw) <= scenario_.motion.arrival_yaw_tolerance &&
        std::fabs(next.pitch - target.pitch) <= scenario_.motion.arrival_yaw_tolerance &&
        std::fabs(next.roll - target.roll) <= scenario_.motion.arrival_yaw_tolerance)
    {
      goal_ = target;
      move_.reset();
      move_info_->active = false;
      move_info_->done = true;
    }
  }
}

JointVector ScaraSimulator::jointSetpoint() const
{
  if (free_)
    return JointVector::Zero();
  const double fraction = static_cast<double>(step_ - segment_start_) / static_cast<double>(steps_per_control_);
  return q_from_ + std::min(1.0, fraction) * (q_to_ - q_from_);
}

CameraPose ScaraSimulator::cameraPose() const
{
  if (free_)
    return CameraPose::fromOptical(free_->pose(), tick_pose_.yaw);
  return model_.forward(jointPositions());
}

Eigen::Isometry3d ScaraSimulator::cameraLinkPose() const
{
  if (free_)
  {
    Eigen::Isometry3d link = free_->pose();
    link.linear() = link.linear() * linkInOptical();
    return link;
  }
  return model_.linkPose(jointPositions(), ScaraModel::kCameraLink);
}

Eigen::Isometry3d ScaraSimulator::cameraOpticalPose() const
{
  if (free_)
    return free_->pose();
  return model_.opticalFramePose(jointPositions());
}

std::vector<std::string> ScaraSimulator::jointNames() const
{
  return free_ ? std::vector<std::string>() : model_.jointNames();
}

JointVector ScaraSimulator::jointPositions() const
{
  return free_ ? JointVector::Zero() : bullet_->jointPositions();
}

JointVector ScaraSimulator::jointVelocities() const
{
  return free_ ? JointVector::Zero() : bullet_->jointVelocities();
}

std::size_t ScaraSimulator::endStopEvents() const
{
  return free_ ? 0 : bullet_->endStopEvents();
}

CameraPose ScaraSimulator::cameraGoal() const
{
  return referenceAt(time());
}

Eigen::Isometry3d ScaraSimulator::objectPose() const
{
  return object_.pose(time());
}

std::array<Eigen::Vector3d, 4> ScaraSimulator::objectCornersInCamera() const
{
  const Eigen::Isometry3d world_to_camera = cameraOpticalPose().inverse();
  std::array<Eigen::Vector3d, 4> corners = object_.corners(time());
  for (auto& c : corners)
    c = world_to_camera * c;
  return corners;
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
