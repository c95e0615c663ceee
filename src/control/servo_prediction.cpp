// ServoController's predictive part: the commands under way and their model of the robot, the
// forecast of the image an increment will act on, the learnt motion of each class along the L
// path, and the alpha-beta tracker of T on a moving square.
#include "fuzzy_visual_servo/control/servo_controller.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <stdexcept>

#include <Eigen/Geometry>
#include "range_inversion.h"
#include "servo_geometry.h"

namespace fuzzy_visual_servo
{
namespace control
{
void ServoController::remember(const CameraIncrement& c)
{
  if (!predicts())
    return;
  // The command answers the image of this sample and starts command_delay_samples later; with
  // no delay it is under way at once.
  const std::uint64_t start = sample_ + static_cast<std::uint64_t>(parameters_.command_delay_samples);
  if (start == sample_)
    addStarted(history_.back(), c);
  else
    issued_.push_back({ start, c });
}

void ServoController::addStarted(StartedMotion& m, const CameraIncrement& c) const
{
  m.translation += c.translation;
  m.yaw += c.rotation.y();
  // Pitch and roll (0 where not actuated: limit() commands none) run out the same way; the
  // frames of the model turn with the heading only, the larger and the only one on the SCARA.
  // Without the model (its ablation) both stay 0: taken as executed the moment they are commanded.
  if (parameters_.model_pending_pitch_and_roll)
  {
    m.pitch += c.rotation.x();
    m.roll += c.rotation.z();
  }
}

double ServoController::keepPerSample() const
{
  return std::exp(-parameters_.lag_pole * parameters_.sample_period);
}

Eigen::Vector3d ServoController::runOneSample(StartedMotion& m, double keep, double* turn)
{
  *turn = m.yaw * (1.0 - keep);
  const Eigen::Vector3d executed = m.translation * (1.0 - keep);
  m.translation = detail::turned(m.translation * keep, *turn);
  m.yaw *= keep;
  m.pitch *= keep;
  m.roll *= keep;
  return executed;
}

void ServoController::advanceModel()
{
  if (!predicts())
    return;
  // The robot model: a command starts command_delay_samples after its image and each axis then
  // follows it as a/(s + a), so over a sample the unexecuted part shrinks by exp(-a T). From the
  // previous sample's frame to this one, then the commands that start at this sample:
  StartedMotion m = history_.back();
  double turn = 0.0;
  const Eigen::Vector3d executed = runOneSample(m, keepPerSample(), &turn);
  // A point's coordinates after the sample: detail::turned(x - executed, turn).
  const Eigen::AngleAxisd turn_back(-turn, Eigen::Vector3d::UnitY());
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.linear() = turn_back.toRotationMatrix();
  step.translation() = -(turn_back * executed);
  since_rest_view_ = step * since_rest_view_;
  ++sample_;
  for (const IssuedCommand& c : issued_)
    if (c.start == sample_)
      addStarted(m, c.increment);
  history_.push_back(m);
  // An image older than kMaxImageAgeSamples is taken as that old: nothing before is needed.
  while (history_.size() > kMaxImageAgeSamples + 1)
    history_.pop_front();
  const std::uint64_t oldest = sample_ + 1 - history_.size();
  while (!issued_.empty() && issued_.front().start <= oldest)
    issued_.pop_front();
}

ServoController::StartedMotion ServoController::unexecutedNow() const
{
  StartedMotion m = history_.back();
  for (const IssuedCommand& c : issued_)
    if (c.start > sample_)
      addStarted(m, c.increment);
  return m;
}

ServoController::Geometry ServoController::predictedGeometry(const estimation::FuzzyEstimate& e,
                                                             std::size_t image_age) const
{
  // The square and T in the camera frame of the image (Eq. 17-19): the centre lies along the
  // gaze angles at depth Z_c*; T lies Z_T in front of the face, whose normal the estimated
  // relative yaw beta and pitch alpha give.
  const Eigen::Isometry3d square = estimation::objectPoseInCamera(e);
  const Eigen::Vector3d object = square.translation();
  const Eigen::Vector3d target = square * Eigen::Vector3d(0.0, 0.0, -parameters_.target_distance);
  Geometry g;
  g.distance_to_target_now = target.norm();
  g.target_now = target;
  g.before_target = detail::beforeTarget(object, target);
  // ... and in the frame the camera will have when the new command starts (the predictive
  // law; the paper's has nothing pending and no delay, so the two frames are one).
  const Forecast f = forecast(image_age);
  g.move = f.move;
  g.turn = f.turn;
  g.move_next = f.move_next;
  g.turn_next = f.turn_next;
  g.latency = f.latency;
  g.network_distance = networkDistance(object, target, f);
  // How much larger the square shows at the networks' horizon than in the image: by the range
  // table, at the depth scaled as the distance to the square's centre.
  const double depth_ratio = detail::turned(object - f.move_network, f.turn_network).norm() / object.norm();
  g.area_growth_at_horizon =
      area_at_distance_.evaluate(e.z * depth_ratio) / area_at_distance_.evaluate(e.z);
  const StartedMotion& m = f.pending;
  g.object = detail::turned(object - g.move, g.turn);
  g.target = detail::turned(target - g.move, g.turn);
  g.pending = m.translation;
  g.pending_yaw = m.yaw;
  g.pending_pitch = m.pitch;
  g.pending_roll = m.roll;
  return g;
}

ServoController::Forecast ServoController::forecast(std::size_t image_age) const
{
  Forecast f;
  if (!predicts())
    return f;
  // From the motion under way at the exposure, over the samples of the image's age and of the
  // command delay, with the commands that start meanwhile; and over at least the one sample to
  // the next image, for the tracker.
  const std::size_t age = std::min(image_age, history_.size() - 1);
  const std::uint64_t exposure = sample_ - age;
  f.latency = age + static_cast<std::size_t>(parameters_.command_delay_samples);
  StartedMotion m = history_[history_.size() - 1 - age];
  f.pending = m;
  const double keep = keepPerSample();
  // A latency shorter than the networks': back from the exposure over the motion the model
  // executed in the samples before it, to where the networks' plant would have taken its image.
  const std::size_t network_latency = static_cast<std::size_t>(parameters_.network_latency_samples);
  for (std::size_t b = 1; f.latency + b <= network_latency && age + b < history_.size(); ++b)
  {
    StartedMotion before = history_[history_.size() - 1 - age - b];
    double step_turn = 0.0;
    const Eigen::Vector3d executed = runOneSample(before, keep, &step_turn);
    // A point's coordinates one sample earlier: detail::turned(x, -step_turn) + executed, which keeps the
    // form detail::turned(x - move_network, turn_network).
    f.move_network -= detail::turned(executed, step_turn - f.turn_network);
    f.turn_network -= step_turn;
  }
  Eigen::Vector3d move = Eigen::Vector3d::Zero();
  double turn = 0.0;
  for (std::size_t k = 1; k <= std::max<std::size_t>(f.latency, 1); ++k)
  {
    // One sample: the part executed, into the exposure's frame, and the rest into the new one.
    double step_turn = 0.0;
    move += detail::turned(runOneSample(m, keep, &step_turn), -turn);
    turn += step_turn;
    for (const IssuedCommand& c : issued_)
      if (c.start == exposure + k)
        addStarted(m, c.increment);
    if (k == 1)
    {
      f.move_next = move;
      f.turn_next = turn;
    }
    if (k == f.latency)
    {
      f.move = move;
      f.turn = turn;
      f.pending = m;
    }
    if (k + static_cast<std::size_t>(parameters_.network_latency_samples) == f.latency)
    {
      f.move_network = move;
      f.turn_network = turn;
    }
  }
  return f;
}

double ServoController::networkDistance(const Eigen::Vector3d& object, const Eigen::Vector3d& target,
                                        const Forecast& f) const
{
  const Eigen::Vector3d o = detail::turned(object - f.move_network, f.turn_network);
  const Eigen::Vector3d t = detail::turned(target - f.move_network, f.turn_network);
  return detail::beforeTarget(o, t) ? t.norm() : -t.norm();
}

double ServoController::trackingLead(const Geometry& g) const
{
  // How many samples of the square's motion a tracking servo leads T by when it predicts it:
  // the samples from the exposure to the command's start, then T / (1 - e^{-aT}) for the lag
  // a/(s + a), which, driven by a reference held over each sample, follows a ramp without error
  // at the sample instants when the reference leads it by that much.
  return static_cast<double>(g.latency) + 1.0 / (1.0 - keepPerSample());
}

void ServoController::identifyApproach(double distance_to_target)
{
  // Eq. (12) tells the trajectory classes apart by delta F3 at D "instead of robot velocity"
  // (§3). The classes were recorded on the L path, whose approach to the square is its approach
  // to T; off it the two differ, and the speed that matters for the D->T phase is the one toward
  // T. So: the decrease of the estimated distance to T over the last sample, expressed as the
  // area change the L path shows at D for that closing distance (docs/paper_notes.md).
  if (!previous_distance_)
  {
    status_.delta_f3 = 0.0;
  }
  else
  {
    // Per visual sample, also across samples without an image.
    status_.delta_f3 = detail::areaChangeAtD(area_at_distance_, distance_at_d_,
                                     (*previous_distance_ - distance_to_target) /
                                         static_cast<double>(samples_since_previous_));
  }
  status_.bracket = networks_.bracket(status_.delta_f3);
}

double ServoController::blendedOverClasses(const std::function<double(std::size_t)>& of_class) const
{
  const learning::ClassBracket& b = status_.bracket;
  const double lower = of_class(b.lower);
  return b.upper_weight == 0.0 ? lower : (1.0 - b.upper_weight) * lower + b.upper_weight * of_class(b.upper);
}

double ServoController::arrivalStep() const
{
  // Each class's speed at D, closingForDeltaF3() of its key, blended as Eq. (12) blends the networks.
  return blendedOverClasses([&](std::size_t k) { return class_steps_[k]; });
}

double ServoController::learntMotionUnderWay(double distance_to_target) const
{
  return blendedOverClasses([&](std::size_t k) {
    const LearntMotion& m = learnt_motion_[k];
    if (m.distance.empty() || distance_to_target <= 0.0)
      return 0.0;  // past T the networks' plant was at rest
    if (distance_to_target >= m.distance.front())
      return m.under_way.front();  // before D: at the class's speed at D
    if (distance_to_target <= m.distance.back())  // from where its run came to rest, down to T
      return m.distance.back() > 0.0 ? m.under_way.back() * distance_to_target / m.distance.back() : 0.0;
    // distance decreases along the run
    const auto it = std::lower_bound(m.distance.begin(), m.distance.end(), distance_to_target, std::greater<double>());
    const std::size_t i = static_cast<std::size_t>(it - m.distance.begin());
    const double w = (m.distance[i - 1] - distance_to_target) / (m.distance[i - 1] - m.distance[i]);
    return (1.0 - w) * m.under_way[i - 1] + w * m.under_way[i];
  });
}

void ServoController::learnMotionUnderWay(std::size_t k)
{
  // The networks of class k on their own plant (network_lag_pole, network_latency_samples) in
  // one dimension along the L path, by the law's own conventions: from rest far enough before
  // D for the class's speed there (arrivalStep()'s) to have settled, then Psi from D on, until
  // the run comes to rest or turns back. At each image: the distance to T and the motion then
  // under way at the start of its command.
  LearntMotion m;
  const double keep = std::exp(-parameters_.network_lag_pole * parameters_.sample_period);
  const std::size_t latency = static_cast<std::size_t>(parameters_.network_latency_samples);
  const double key = networks_.deltaF3Keys()[k];
  const double speed = class_steps_[k];
  // Samples for a started motion to fall below 1e-4 of itself, within [1, 1000].
  const double settle = keep <= 0.0   ? 1.0
                        : keep >= 1.0 ? 1000.0
                                      : std::clamp(std::ceil(std::log(1e-4) / std::log(keep)), 1.0, 1000.0);
  double distance = distance_at_d_ - parameters_.target_distance + speed * (settle + latency + 1);
  double under_way = 0.0;  // started, not executed
  std::deque<std::pair<std::size_t, double>> issued;  // (start sample, step)
  constexpr std::size_t kMaxSamples = 4000;
  for (std::size_t n = 0; n < kMaxSamples; ++n)
  {
    double at_start = under_way;
    for (std::size_t j = 1; j <= latency; ++j)
    {
      at_start *= keep;
      for (const auto& [start, step] : issued)
        if (start == n + j)
          at_start += step;
    }
    const double f3 = area_at_distance_.evaluate(parameters_.target_distance + distance);
    double step = speed;
    if (f3 >= parameters_.f3_at_d)
    {
      if (!m.distance.empty() && !(distance < m.distance.back()))
        break;  // turned back or at rest
      m.distance.push_back(distance);
      m.under_way.push_back(at_start);
      step = std::clamp(networks_.step(f3, key), -parameters_.max_translation, parameters_.max_translation);
    }
    if (latency == 0)
      under_way += step;
    else
      issued.emplace_back(n + latency, step);
    distance -= (1.0 - keep) * under_way;
    under_way *= keep;
    while (!issued.empty() && issued.front().first == n + 1)
    {
      under_way += issued.front().second;
      issued.pop_front();
    }
  }
  learnt_motion_[k] = std::move(m);
}

double ServoController::equivalentArea(const estimation::FuzzyEstimate& e, double distance_to_target) const
{
  // The area the L path shows at this distance to T: the measured area corrected for the tilt
  // (Eq. 17), F3_hat, scaled by how much larger the L path shows the square at Z_T + d than at
  // the square's distance Z_c* (Eq. 18), both read from the same range table, so that on the L
  // path (d = Z_c* - Z_T, negative past T) it is the measured F3_hat itself, as the networks
  // learnt it.
  return e.f3_hat * area_at_distance_.evaluate(parameters_.target_distance + distance_to_target) /
         area_at_distance_.evaluate(e.z);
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
  // Into the next image's frame, with everything else; T for the command in the command's
  // frame (the lead, trackingLead(), covers the samples to it).
  target_motion_ = detail::turned(target_motion_, g.turn_next);
  expected_target_ = detail::turned(position - g.move_next, g.turn_next) + target_motion_;
  if (parameters_.track && parameters_.predict_target_motion)
    g.target = detail::turned(position - g.move, g.turn);
}

}  // namespace control
}  // namespace fuzzy_visual_servo
