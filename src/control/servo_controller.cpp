#include "fuzzy_visual_servo/control/servo_controller.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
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

/// The same for a frame turned by `angle` about its own x axis (right; positive turns the view
/// up). Exactly v for no turn (the SCARA's, which has no pitch).
Eigen::Vector3d pitched(const Eigen::Vector3d& v, double angle)
{
  return angle == 0.0 ? v : Eigen::Vector3d(Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitX()) * v);
}

/// Horizontal angle of a point off the optical axis, positive to the right [rad].
double bearing(const Eigen::Vector3d& p)
{
  return std::atan2(p.x(), p.z());
}

/// Vertical angle of a point off the optical axis, positive below it (image y down) [rad].
double elevation(const Eigen::Vector3d& p)
{
  return std::atan2(p.y(), p.z());
}

/// The part of v across the unit direction u.
Eigen::Vector3d across(const Eigen::Vector3d& v, const Eigen::Vector3d& u)
{
  return v - v.dot(u) * u;
}

/// Features and estimate the law can act on: valid, and what it reads finite and in range (a
/// message from elsewhere may say valid with anything in it). Anything else is a lost target.
bool usable(const features::QuadFeatures& f, const estimation::FuzzyEstimate& e)
{
  const auto finite = [](std::initializer_list<double> values) {
    for (double v : values)
      if (!std::isfinite(v))
        return false;
    return true;
  };
  return f.valid && e.valid && finite({ f.f3, e.z, e.alpha, e.beta, e.gamma, e.g_alpha, e.g_beta, e.f3_hat }) &&
         f.f3 > 0.0 && e.z > 0.0 && e.f3_hat > 0.0 && std::abs(e.g_alpha) < M_PI_2 && std::abs(e.g_beta) < M_PI_2;
}

/// Whether T (at `target`, the square at `object`, both in the camera frame) is still ahead: not
/// past T on the square's side of it within 45 degrees of the normal there, as an overshoot on
/// the L path is; a camera beside T, however slightly nearer the square, is still to approach it.
bool beforeTarget(const Eigen::Vector3d& object, const Eigen::Vector3d& target)
{
  const Eigen::Vector3d to_square = (object - target).normalized();
  return !((-target).dot(to_square) > std::sqrt(0.5) * target.norm());
}

Eigen::Vector3d unit(const Eigen::Vector3d& v)
{
  const double n = v.norm();
  return n > 0.0 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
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

namespace
{
/// deltaF3ForClosing() on the inverted table and Z_D.
double areaChangeAtD(const fuzzy::TakagiSugenoTable& area_at_distance, double z_d, double closing)
{
  return area_at_distance.evaluate(z_d) - area_at_distance.evaluate(z_d + closing);
}

/// The closing distance areaChangeAtD() maps to delta_f3, by bisection (it grows with it).
double closingForAreaChange(const fuzzy::TakagiSugenoTable& area_at_distance, double z_d, double delta_f3)
{
  double lo = 0.0, hi = 0.1;
  if (!(delta_f3 >= areaChangeAtD(area_at_distance, z_d, lo) && delta_f3 <= areaChangeAtD(area_at_distance, z_d, hi)))
    throw std::invalid_argument("closingForDeltaF3: delta_f3 " + std::to_string(delta_f3) +
                                " px^2/sample is no area change at D of a closing speed up to 0.1 m per sample");
  for (int i = 0; i < 60; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (areaChangeAtD(area_at_distance, z_d, mid) < delta_f3 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

double deltaF3ForClosing(const io::RuleTable& range, double f3_at_d, double closing)
{
  return areaChangeAtD(invertRangeTable(range), range.table.evaluate(f3_at_d), closing);
}

double closingForDeltaF3(const io::RuleTable& range, double f3_at_d, double delta_f3)
{
  return closingForAreaChange(invertRangeTable(range), range.table.evaluate(f3_at_d), delta_f3);
}

ServoParameters withPlantModel(ServoParameters p, const Plant& model)
{
  p.sample_period = model.visual_period;
  p.command_delay_samples = model.command_delay_samples;
  p.lag_pole = model.lag_pole;
  return p;
}

ServoParameters withNetworksLearntOn(ServoParameters p, const Plant& learnt)
{
  p.network_latency_samples = networkCommandDelay(learnt);
  p.network_lag_pole = learnt.lag_pole;
  return p;
}

ServoParameters learningTrialParameters(ServoParameters p, const io::RuleTable& range,
                                        const learning::DesiredTrajectory& trajectory)
{
  p.law = ControlLaw::Paper;
  if (p.predictive_trials && p.command_delay_samples > kNetworkCommandDelaySamples)
  {
    p.law = ControlLaw::Predictive;
    p.network_latency_samples = kNetworkCommandDelaySamples;
    p.network_lag_pole = p.lag_pole;
  }
  p.predict_target_motion = false;
  p.f3_at_d = trajectory.f3_at_d;
  p.approach_step = std::min(p.max_translation, closingForDeltaF3(range, trajectory.f3_at_d, trajectory.delta_f3_at_d));
  return p;
}

double ServoController::closingAt(double delta_f3) const
{
  return closingForAreaChange(area_at_distance_, distance_at_d_, delta_f3);
}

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

std::string toString(ControlLaw law)
{
  switch (law)
  {
    case ControlLaw::Paper:
      return "paper";
    case ControlLaw::Predictive:
      return "predictive";
  }
  throw std::invalid_argument("ControlLaw: unknown value " + std::to_string(static_cast<int>(law)));
}

ControlLaw parseControlLaw(const std::string& text)
{
  for (ControlLaw law : { ControlLaw::Paper, ControlLaw::Predictive })
    if (text == toString(law))
      return law;
  throw std::invalid_argument("law: \"" + text + "\" is neither paper nor predictive");
}

ServoController::ServoController(learning::FmfnnSet networks, const io::RuleTable& range_table,
                                 const ServoParameters& parameters)
  : networks_(std::move(networks)), area_at_distance_(invertRangeTable(range_table)), distance_at_area_(range_table.table)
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
  positive(p.network_lag_pole, "network_lag_pole");
  positive(p.sample_period, "sample_period");
  for (const auto& [value, name] : { std::pair<int, const char*>{ p.command_delay_samples, "command_delay_samples" },
                                     { p.network_latency_samples, "network_latency_samples" } })
    if (value < 0 || value > kMaxCommandDelaySamples)
      throw std::invalid_argument(std::string("ServoParameters: ") + name + ": must be within [0, " +
                                  std::to_string(kMaxCommandDelaySamples) + "]");
  if (!(p.kp > 0.0 && p.kp <= 1.0))
    throw std::invalid_argument("ServoParameters: kp: must be in (0, 1] (Eq. 23, 24)");
  toString(p.law);
  if (p.predict_target_motion && p.law != ControlLaw::Predictive)
    throw std::invalid_argument("ServoParameters: predict_target_motion: needs the predictive law, not " +
                                toString(p.law));
  parameters_ = p;
  // Eq. (18) at F3^D: how far from the square the L path passes D.
  distance_at_d_ = distance_at_area_.evaluate(p.f3_at_d);
  class_steps_.clear();
  for (double key : networks_.deltaF3Keys())
    class_steps_.push_back(std::min(p.approach_step, closingAt(key)));
  learnt_motion_.assign(class_steps_.size(), LearntMotion());
  if (predicts() && p.credit_learnt_motion)
    for (std::size_t k = 0; k < class_steps_.size(); ++k)
      learnMotionUnderWay(k);
}

void ServoController::start()
{
  begin(false);
}

void ServoController::startTrial()
{
  begin(true);
}

void ServoController::begin(bool trial)
{
  trial_ = trial;
  observed_ = Observed::Nothing;
  status_ = ServoStatus();  // nothing of an earlier servo
  // The robot is at rest when a servo begins (after a reset or an arrival): nothing pending.
  sample_ = 0;
  history_.assign(1, StartedMotion());
  issued_.clear();
  previous_distance_.reset();
  samples_since_previous_ = 1;
  expected_target_.reset();
  target_motion_.setZero();
  since_arrival_.clear();
  status_.delta_f3 = 0.0;
  status_.bracket = networks_.bracket(0.0);
  enter(ServoPhase::AToD);
  resume_phase_ = ServoPhase::AToD;
}

void ServoController::stop()
{
  trial_ = false;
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
  m.translation = turned(m.translation * keep, *turn);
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
  runOneSample(m, keepPerSample(), &turn);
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
  g.before_target = beforeTarget(object, target);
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
  const double depth_ratio = turned(object - f.move_network, f.turn_network).norm() / object.norm();
  g.area_growth_at_horizon =
      area_at_distance_.evaluate(e.z * depth_ratio) / area_at_distance_.evaluate(e.z);
  const StartedMotion& m = f.pending;
  g.object = turned(object - g.move, g.turn);
  g.target = turned(target - g.move, g.turn);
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
    // A point's coordinates one sample earlier: turned(x, -step_turn) + executed, which keeps the
    // form turned(x - move_network, turn_network).
    f.move_network -= turned(executed, step_turn - f.turn_network);
    f.turn_network -= step_turn;
  }
  Eigen::Vector3d move = Eigen::Vector3d::Zero();
  double turn = 0.0;
  for (std::size_t k = 1; k <= std::max<std::size_t>(f.latency, 1); ++k)
  {
    // One sample: the part executed, into the exposure's frame, and the rest into the new one.
    double step_turn = 0.0;
    move += turned(runOneSample(m, keep, &step_turn), -turn);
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
  const Eigen::Vector3d o = turned(object - f.move_network, f.turn_network);
  const Eigen::Vector3d t = turned(target - f.move_network, f.turn_network);
  return beforeTarget(o, t) ? t.norm() : -t.norm();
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
    status_.delta_f3 = areaChangeAtD(area_at_distance_, distance_at_d_,
                                     (*previous_distance_ - distance_to_target) /
                                         static_cast<double>(samples_since_previous_));
  }
  status_.bracket = networks_.bracket(status_.delta_f3);
}

double ServoController::gazeRotation(const Geometry& g, const Eigen::Vector3d& translation, double gain) const
{
  // Eq. (22), (24): E_beta re-aims at the square after this sample's translation; kp weighs the
  // gaze error the motion already under way would leave.
  const double left_by_pending = bearing(turned(g.object - g.pending, g.pending_yaw));
  const double after_translation = bearing(turned(g.object - g.pending - translation, g.pending_yaw));
  return (after_translation - left_by_pending) + gain * left_by_pending;
}

double ServoController::pitchRotation(const Geometry& g, const Eigen::Vector3d& translation, double gain) const
{
  // Eq. (21), (23) likewise about camera x: E_alpha keeps the square's centre at the height of
  // the optical axis after the translation, kp g_alpha corrects what is left. A positive
  // rotation about camera +x (right) turns the line of sight up, so a square below the axis
  // (positive elevation, image y down) needs a negative one.
  // The pitch still under way (the predictive law's model) is counted as done.
  const double left = elevation(pitched(g.object - g.pending, g.pending_pitch));
  const double after_translation = elevation(pitched(g.object - g.pending - translation, g.pending_pitch));
  return -((after_translation - left) + gain * left);
}

CameraIncrement ServoController::approachAlongLineOfSight(const Geometry& g) const
{
  CameraIncrement c;
  const double gaze = bearing(turned(g.object - g.pending, g.pending_yaw));
  // Eq. (14): a gaze error larger than one sample's rotation is turned away first, in place.
  if (std::abs(gaze) < parameters_.max_rotation)
  {
    const Eigen::Vector3d u = g.object.normalized();
    c.translation = parameters_.approach_step * u - across(g.pending, u);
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
  const Eigen::Vector3d u = (g.before_target ? 1.0 : -1.0) * unit(aim - g.pending);
  CameraIncrement c;
  c.translation = target_motion_ + step * u - across(g.pending, u);
  c.rotation.y() = gazeRotation(g, c.translation, parameters_.kp);
  c.rotation.x() = pitchRotation(g, c.translation, parameters_.kp);
  return c;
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

Eigen::Vector3d ServoController::towardSquareThroughTarget(const Geometry& g) const
{
  // On the L path Psi is a step toward the square: toward T before it, away from T past it.
  // Off it, the same along the line through T.
  return g.before_target ? unit(g.target) : Eigen::Vector3d(-unit(g.target));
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
  target_motion_ = turned(target_motion_, g.turn_next);
  expected_target_ = turned(position - g.move_next, g.turn_next) + target_motion_;
  if (parameters_.track && parameters_.predict_target_motion)
    g.target = turned(position - g.move, g.turn);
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

ServoCommand ServoController::update(const features::QuadFeatures& f, const estimation::FuzzyEstimate& e)
{
  observe(f, e);
  return act();
}

bool ServoController::withinTolerances(const estimation::FuzzyEstimate& e, double distance_to_target,
                                       double scale) const
{
  const double angle = scale * parameters_.angle_tolerance;
  // Where pitch and roll are actuated, they must have arrived too.
  const bool level = !parameters_.pitch_and_roll_actuated ||
                     (std::abs(e.alpha) < angle && std::abs(e.g_alpha) < angle && std::abs(e.gamma) < angle);
  return level && distance_to_target < scale * parameters_.position_tolerance && std::abs(e.beta) < angle &&
         std::abs(e.g_beta) < angle;
}

bool ServoController::contradictsArrival(const estimation::FuzzyEstimate& e)
{
  // ARRIVED holds while the images agree with it: the mean of the estimates of the last
  // kArrivalWindow images since it (T as a vector, the signed angles; the camera is at rest,
  // so their frames agree) within kArrivalContradiction times the tolerances. One image's
  // quantisation or noise does not take it back; a camera that goes on moving does.
  since_arrival_.push_back({ geometry_.target_now, e.beta, e.g_beta, e.alpha, e.g_alpha, e.gamma });
  if (since_arrival_.size() > kArrivalWindow)
    since_arrival_.pop_front();
  if (since_arrival_.size() < kArrivalWindow)
    return false;
  ArrivalView mean;
  for (const ArrivalView& v : since_arrival_)
  {
    mean.target += v.target / double(kArrivalWindow);
    mean.beta += v.beta / double(kArrivalWindow);
    mean.g_beta += v.g_beta / double(kArrivalWindow);
    mean.alpha += v.alpha / double(kArrivalWindow);
    mean.g_alpha += v.g_alpha / double(kArrivalWindow);
    mean.gamma += v.gamma / double(kArrivalWindow);
  }
  estimation::FuzzyEstimate averaged = e;
  averaged.beta = mean.beta;
  averaged.g_beta = mean.g_beta;
  averaged.alpha = mean.alpha;
  averaged.g_alpha = mean.g_alpha;
  averaged.gamma = mean.gamma;
  const bool contradicted = !withinTolerances(averaged, mean.target.norm(), kArrivalContradiction);
  if (contradicted)
    since_arrival_.clear();
  return contradicted;
}

bool ServoController::needsTrialStep() const
{
  return observed_ == Observed::Moving && trial_ && status_.phase == ServoPhase::DToT;
}

const ServoStatus& ServoController::observe(const features::QuadFeatures& f, const estimation::FuzzyEstimate& e,
                                            std::size_t image_age)
{
  if (observed_ != Observed::Nothing)
    throw std::logic_error("ServoController::observe: the last image was observed but not acted on (act())");
  const bool seen = usable(f, e);
  status_.limited = false;
  status_.arrival_refused = false;
  advanceModel();
  if (seen)
  {
    // What the image says, at rest too (the experiments compare it with F3^R after arrival).
    geometry_ = predictedGeometry(e, image_age);
    status_.f3 = f.f3;
    status_.position_error = geometry_.distance_to_target_now;
    status_.yaw_error = e.beta;
    status_.gaze_error = e.g_beta;
    // The distance to T counts negative past T, as the area then exceeds F3^T on the L path;
    // with a latency longer than the networks', where the camera will be that much later.
    status_.f3_equivalent = equivalentArea(e, geometry_.network_distance);
    status_.f3_at_horizon = f.f3 * geometry_.area_growth_at_horizon;
  }
  if (predicts() && status_.phase == ServoPhase::Arrived && seen && !parameters_.track && contradictsArrival(e))
  {
    // The predictive law arrives when its model says the motion has run out. Images that go on
    // moving away contradict the model (a robot slower than it, a nudge): the servo takes up
    // D->T again rather than report a place it has left. The paper's law arrives on two images
    // within the tolerances with its motion still under way, as the paper's does, and keeps it.
    previous_distance_.reset();
    enter(ServoPhase::DToT);
  }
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
      previous_distance_.reset();  // the closing speed must be measured over one sample
    }
    observed_ = resting ? Observed::Still : Observed::Lost;
    return status_;
  }
  if (status_.phase == ServoPhase::Lost)
    enter(resume_phase_);

  estimateTargetMotion(geometry_);
  const double distance = geometry_.distance_to_target_now;
  status_.target_motion = target_motion_;
  const bool was_within = previous_distance_ && *previous_distance_ < parameters_.position_tolerance;
  if (status_.phase != ServoPhase::DToT)
    identifyApproach(distance);  // frozen at D
  previous_distance_ = distance;
  samples_since_previous_ = 1;

  // D: where the area crosses F3^D; with a latency longer than the networks', where the area
  // predicted at their horizon does, so that their first step starts where their plant's would
  // have (the same on the paper's plant: the horizon is the image).
  if (status_.phase == ServoPhase::AToD && status_.f3_at_horizon >= parameters_.f3_at_d)
    enter(ServoPhase::DToT);
  if (status_.phase == ServoPhase::DToT && !trial_ && !parameters_.track)
  {
    // At rest: the predictive law knows that all it commanded, the command applied at this image
    // included, has run out; the paper's law only sees that the last image was within the
    // tolerance too.
    const StartedMotion left = unexecutedNow();
    const bool settled = predicts() ? left.translation.norm() < 0.5 * parameters_.position_tolerance &&
                                          std::abs(left.yaw) < 0.5 * parameters_.angle_tolerance &&
                                          std::abs(left.pitch) < 0.5 * parameters_.angle_tolerance &&
                                          std::abs(left.roll) < 0.5 * parameters_.angle_tolerance
                                    : was_within;
    const bool at_target = settled && withinTolerances(e, distance);
    status_.arrival_refused = at_target && !f.reason.empty();
    if (at_target && !status_.arrival_refused)
    {
      since_arrival_.clear();
      enter(ServoPhase::Arrived);
      observed_ = Observed::Arrived;
      return status_;
    }
  }
  estimate_ = e;
  observed_ = Observed::Moving;
  return status_;
}

ServoCommand ServoController::act()
{
  if (needsTrialStep())
    throw std::logic_error("ServoController::act: a learning trial's D->T sample needs its step, act(trial_step)");
  return finish(std::nullopt);
}

ServoCommand ServoController::act(double trial_step)
{
  if (!needsTrialStep())
    throw std::logic_error("ServoController::act(trial_step): only a learning trial's D->T sample takes a step");
  if (!std::isfinite(trial_step))
    throw std::invalid_argument("ServoController::act: trial_step: not finite");
  return finish(trial_step);
}

CameraIncrement ServoController::stopIncrement() const
{
  CameraIncrement c;
  if (!predicts())
    return c;
  // What the model has still to execute when this command starts, in that frame (as
  // predictedGeometry() moves it there), taken back.
  const StartedMotion pending = forecast(0).pending;
  c.translation = -pending.translation;
  c.rotation.y() = -pending.yaw;
  c.rotation.x() = -pending.pitch;
  c.rotation.z() = -pending.roll;
  return c;
}

void ServoController::skipSamples(std::size_t samples)
{
  if (samples == 0)
    return;
  if (observed_ != Observed::Nothing)
    throw std::logic_error("ServoController::skipSamples: the last image was observed but not acted on (act())");
  for (std::size_t i = 0; i < samples; ++i)
  {
    advanceModel();
    remember(CameraIncrement());  // nothing was commanded for the missing image
  }
  samples_since_previous_ += samples;
  expected_target_.reset();  // the tracker predicts one sample ahead; it restarts from the next image
}

void ServoController::discardObservation()
{
  if (observed_ != Observed::Nothing)
    remember(CameraIncrement());
  observed_ = Observed::Nothing;
}

ServoCommand ServoController::finish(std::optional<double> trial_step)
{
  if (observed_ == Observed::Nothing)
    throw std::logic_error("ServoController::act: no image observed (observe())");
  const Observed observed = observed_;
  observed_ = Observed::Nothing;
  ServoCommand out;
  if (observed != Observed::Moving)
  {
    if (observed == Observed::Lost)
    {
      // Stop where the robot will be when this command is executed: what is still under way
      // is taken back, so the camera stops within the one sample the command delay lets it move
      // (the paper's law has no model of it: it commands nothing, and the lag runs out).
      bool limited = false;
      out.increment = limit(stopIncrement(), &limited);
      status_.limited = limited;
    }
    remember(out.increment);
    if (observed != Observed::Arrived)
      ++status_.samples_in_phase;
    out.status = status_;
    return out;
  }

  const Geometry& g = geometry_;
  const estimation::FuzzyEstimate& e = estimate_;
  CameraIncrement c;
  if (status_.phase == ServoPhase::AToD)
    c = approachAlongLineOfSight(g);
  else if (trial_step)
  {
    // A learning trial's step is the paper's deltaX3, toward the square along the line of sight
    // (Eq. 4): past T the line to T would point away and flip the sign Eq. (11) needs.
    status_.approach_step = *trial_step;
    c = approachAlongLine(g, g.object.normalized(), *trial_step);
  }
  else
  {
    const bool leads = parameters_.track && parameters_.predict_target_motion;
    status_.approach_step =
        networkStep(leads ? equivalentArea(e, (g.target_now + trackingLead(g) * target_motion_).norm() *
                                                  (g.before_target ? 1.0 : -1.0))
                          : status_.f3_equivalent);
    std::optional<double> under_way;
    if (predicts() && parameters_.credit_learnt_motion)
    {
      // Within a few arrival tolerances of T the estimate's noise is as large as the distance:
      // crediting the networks' plant's motion there would chase it, one sample at a time, and
      // never settle; there the model's motion is credited and the networks' step finishes.
      const Eigen::Vector3d u = towardSquareThroughTarget(g);
      const double fade = std::clamp((std::abs(g.network_distance) - 2.0 * parameters_.position_tolerance) /
                                         (2.0 * parameters_.position_tolerance),
                                     0.0, 1.0);
      const double model = g.pending.dot(u);
      under_way = model + fade * (learntMotionUnderWay(g.network_distance) - model);
    }
    c = parameters_.track ? trackTarget(g, status_.approach_step)
                          : approachAlongLine(g, towardSquareThroughTarget(g), status_.approach_step, under_way);
  }
  status_.pitch_increment = c.rotation.x();
  // gamma: the square's roll seen from the camera, less the roll still under way.
  if (parameters_.pitch_and_roll_actuated)
    c.rotation.z() = parameters_.roll_gain * (e.gamma - g.pending_roll);
  bool limited = false;
  c = limit(c, &limited);
  status_.limited = status_.limited || limited;
  remember(c);
  ++status_.samples_in_phase;
  out.increment = c;
  out.status = status_;
  return out;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
