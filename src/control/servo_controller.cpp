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
namespace
{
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

/// Why usable() refused an image, for ServoStatus::reason.
std::string unusableBecause(const features::QuadFeatures& f, const estimation::FuzzyEstimate& e)
{
  if (!f.valid)
    return f.reason.empty() ? std::string("features not valid") : f.reason;
  if (!e.valid)
    return e.reason.empty() ? std::string("estimate not valid") : e.reason;
  return "estimate out of range (not finite, not in front, or a gaze angle of 90 degrees or more)";
}
}  // namespace

double ServoController::closingAt(double delta_f3) const
{
  return detail::closingForAreaChange(area_at_distance_, distance_at_d_, delta_f3);
}

ServoController::ServoController(learning::FmfnnSet networks, const io::RuleTable& range_table,
                                 const ServoParameters& parameters)
  : networks_(std::move(networks)), area_at_distance_(detail::invertRangeTable(range_table)), distance_at_area_(range_table.table)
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
  at_rest_.clear();
  rest_views_since_correction_ = 0;
  since_rest_view_.setIdentity();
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

bool ServoController::withinTolerances(const RestViews::Bound& b, double scale) const
{
  return withinTolerances(b.angles, b.distance, scale);
}

bool ServoController::contradictsArrival(const estimation::FuzzyEstimate& e)
{
  // ARRIVED holds while the images agree with it: the mean of the estimates of the last
  // kArrivalWindow images since it (T as a vector, the signed angles; the camera is at rest,
  // so their frames agree) within kArrivalContradiction times the tolerances. One image's
  // quantisation or noise does not take it back; a camera that goes on moving does. With the
  // images at rest averaged, also their mean plus its standard error: an arrival that noise
  // made, the mean of more images takes back.
  since_arrival_.add(e, geometry_.target_now);
  if (since_arrival_.size() < kArrivalWindow)
    return false;
  const estimation::FuzzyEstimate mean = since_arrival_.meanEstimate();
  bool contradicted = !withinTolerances(mean, since_arrival_.meanTarget().norm(), kArrivalContradiction);
  if (averagesAtRest() && at_rest_.size() >= kRestViewsToContradict)
    contradicted = contradicted || !withinTolerances(at_rest_.bound(at_rest_.standardErrorsFor84Percent()),
                                                         kArrivalContradiction);
  if (contradicted)
    since_arrival_.clear();
  return contradicted;
}

bool ServoController::modelAtRest() const
{
  const StartedMotion left = unexecutedNow();
  return left.translation.norm() < 0.5 * parameters_.position_tolerance &&
         std::abs(left.yaw) < 0.5 * parameters_.angle_tolerance &&
         std::abs(left.pitch) < 0.5 * parameters_.angle_tolerance &&
         std::abs(left.roll) < 0.5 * parameters_.angle_tolerance;
}

bool ServoController::averagesAtRest() const
{
  return predicts() && parameters_.average_at_rest && !trial_ && !parameters_.track;
}

bool ServoController::carriesRestViews() const
{
  return averagesAtRest() && parameters_.carry_rest_views && !parameters_.pitch_and_roll_actuated;
}

bool ServoController::keepsRestViewsThroughCorrection() const
{
  // Views, and none added since the last correction: only a correction that kept them leaves
  // that (one that did not cleared them).
  return carriesRestViews() && !at_rest_.empty() && rest_views_since_correction_ == 0;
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
  status_.reason = seen ? std::string() : unusableBecause(f, e);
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
  // The images at rest near T, for the arrival and the corrections there: an arrived servo's
  // here, before they are checked against it; a servo in D->T's (or from D on) below.
  bool collected = false, added_at_rest = false;
  const auto collectAtRest = [&] {
    if (collected || !seen || !averagesAtRest())
      return;
    collected = true;
    // They begin within kRestRadius tolerances of T, and go on while the camera stays at rest,
    // whatever one image says.
    const double radius = kRestRadius * parameters_.position_tolerance;
    if (modelAtRest() && (!at_rest_.empty() || geometry_.distance_to_target_now < radius))
    {
      // Views kept through a correction are moved into the frame it ended in.
      if (!at_rest_.empty() && since_rest_view_.matrix() != Eigen::Matrix4d::Identity())
        at_rest_.moveFrame(since_rest_view_);
      at_rest_.add(e, geometry_.target_now);
      since_rest_view_.setIdentity();
      ++rest_views_since_correction_;
      added_at_rest = true;
    }
    else if (!(keepsRestViewsThroughCorrection() && since_rest_view_.translation().norm() < radius))
    {
      at_rest_.clear();
      rest_views_since_correction_ = 0;
    }
  };
  if (status_.phase == ServoPhase::Arrived)
    collectAtRest();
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
    collectAtRest();
    // At rest: the predictive law knows that all it commanded, the command applied at this image
    // included, has run out; the paper's law only sees that the last image was within the
    // tolerance too.
    const bool settled = predicts() ? modelAtRest() : was_within;
    // Near T at rest, on the images at rest: two at least (one says nothing of its noise), their
    // mean within the tolerances by its standard error.
    // (Views kept through a correction under way do not decide until it has run out.)
    const bool averaged = added_at_rest;
    const bool at_target = averaged ? at_rest_.size() >= kRestViewsToCorrect &&
                                          withinTolerances(at_rest_.bound(at_rest_.standardErrorsFor84Percent()), 1.0)
                                    : settled && withinTolerances(e, distance);
    status_.arrival_refused = at_target && !f.reason.empty();
    if (status_.arrival_refused)
      status_.reason = f.reason;
    if (at_target && !status_.arrival_refused)
    {
      since_arrival_.clear();
      enter(ServoPhase::Arrived);
      observed_ = Observed::Arrived;
      return status_;
    }
    if (averaged)
    {
      // At rest, not arrived. Until the mean of the images at rest shows T or an angle beyond
      // the tolerance by more than its standard error, or is outside it and known to half a
      // tolerance (or has kRestViewsMax images), an offset may be noise: hold still for another
      // image. Then correct toward the mean.
      const double k = at_rest_.standardErrorsFor84Percent();
      const bool known = withinTolerances(at_rest_.errors(k), 0.5) && !withinTolerances(at_rest_.bound(0.0), 1.0);
      const bool tells = rest_views_since_correction_ >= kRestViewsMax ||
                         (at_rest_.size() >= kRestViewsToCorrect &&
                          (known || !withinTolerances(at_rest_.bound(-k), 1.0)));
      if (!tells)
      {
        observed_ = Observed::Still;
        return status_;
      }
      const estimation::FuzzyEstimate mean = at_rest_.meanEstimate();
      geometry_ = predictedGeometry(mean, image_age);
      status_.f3_equivalent = equivalentArea(mean, geometry_.network_distance);
      if (!carriesRestViews())
        at_rest_.clear();
      rest_views_since_correction_ = 0;
      estimate_ = mean;
      from_rest_mean_ = true;
      observed_ = Observed::Moving;
      return status_;
    }
  }
  estimate_ = e;
  from_rest_mean_ = false;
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
      // Within a few arrival tolerances of T one image's noise is as large as the distance:
      // crediting the networks' plant's motion there would chase it, one sample at a time, and
      // never settle; there the model's motion is credited and the networks' step finishes. The
      // mean of the images at rest is not one image: a correction toward it is credited in full
      // (else, where the networks' step near T is small, it never closes the last tenths of a mm).
      const Eigen::Vector3d u = towardSquareThroughTarget(g);
      const double fade = from_rest_mean_ ? 1.0
                                          : std::clamp((std::abs(g.network_distance) -
                                                        2.0 * parameters_.position_tolerance) /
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
