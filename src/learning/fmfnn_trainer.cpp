#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
// Eq. (9)-(11): sgn(dF3/dlambda_i), taken as +1, see LearningRule. A larger weight commands a
// larger step toward the object (k > 0), which makes the image of the object larger.
constexpr double kAreaGrowsWithWeight = 1.0;

void requireFiniteArea(double value, const char* field)
{
  if (!std::isfinite(value))
    throw std::invalid_argument(std::string("FmfnnTrainer: ") + field + ": not a finite area");
}

}  // namespace

std::string toString(LearningRule rule)
{
  switch (rule)
  {
    case LearningRule::Printed:
      return "printed";
    case LearningRule::PaperSign:
      return "paper_sign";
    case LearningRule::MembershipWeighted:
      return "membership_weighted";
  }
  throw std::invalid_argument("LearningRule: unknown value " + std::to_string(static_cast<int>(rule)));
}

LearningRule parseLearningRule(const std::string& text)
{
  for (LearningRule rule : { LearningRule::Printed, LearningRule::PaperSign, LearningRule::MembershipWeighted })
    if (text == toString(rule))
      return rule;
  throw std::invalid_argument("learning_rule: \"" + text + "\" is none of printed, paper_sign, membership_weighted");
}

void LearningParameters::validate() const
{
  if (!std::isfinite(eta) || !(eta > 0.0) || !(eta <= kMaxEta))
    throw std::invalid_argument("LearningParameters: eta: must be a rate in (0, " + std::to_string(kMaxEta) +
                                "] m/px^2, not " + std::to_string(eta));
  if (credit_delay > kMaxCreditDelay)
    throw std::invalid_argument("LearningParameters: credit_delay: " + std::to_string(credit_delay) +
                                " samples, must be in [0, " + std::to_string(kMaxCreditDelay) + "]");
  toString(rule);
}

bool TrajectorySample::operator==(const TrajectorySample& other) const
{
  return trial == other.trial && trajectory_class == other.trajectory_class && t == other.t &&
         time_since_d == other.time_since_d && f3 == other.f3 && f3_reference == other.f3_reference &&
         delta_f3_at_d == other.delta_f3_at_d && commanded_dx3 == other.commanded_dx3;
}

FmfnnTrainer::FmfnnTrainer(Fmfnn network, DesiredTrajectory trajectory, std::size_t trajectory_class,
                           double sample_period, LearningParameters parameters)
  : network_(std::move(network))
  , trajectory_(std::move(trajectory))
  , trajectory_class_(trajectory_class)
  , sample_period_(sample_period)
  , parameters_(parameters)
{
  trajectory_.validate();
  parameters_.validate();
  if (!std::isfinite(sample_period_) || !(sample_period_ > 0.0))
    throw std::invalid_argument("FmfnnTrainer: sample_period: must be a finite period > 0 [s]");
}

void FmfnnTrainer::beginTrial()
{
  trial_ = trial_count_;
  ++trial_count_;
  next_t_ = 0;
  forgetAreas();
}

std::size_t FmfnnTrainer::nextSample(double f3, const char* caller)
{
  if (trial_count_ == 0)
    throw std::logic_error(std::string("FmfnnTrainer: ") + caller + "() before beginTrial()");
  requireFiniteArea(f3, "f3");
  return next_t_++;
}

TrajectorySample FmfnnTrainer::step(double f3)
{
  const std::size_t t = nextSample(f3, "step");
  return advance(trial_, t, f3, trajectory_.reference(t));
}

TrajectorySample FmfnnTrainer::evaluate(double f3)
{
  const std::size_t t = nextSample(f3, "evaluate");
  return record(trial_, t, f3, trajectory_.reference(t));
}

TrajectorySample FmfnnTrainer::replay(const TrajectorySample& recorded)
{
  if (recorded.trajectory_class != trajectory_class_)
    throw std::invalid_argument("FmfnnTrainer: trajectory_class: record of class " +
                                std::to_string(recorded.trajectory_class) + " given to the trainer of class " +
                                std::to_string(trajectory_class_));
  requireFiniteArea(recorded.f3, "f3");
  requireFiniteArea(recorded.f3_reference, "f3_reference");
  if (trial_count_ == 0 || recorded.trial != trial_)
  {
    ++trial_count_;
    forgetAreas();
  }
  else if (recent_count_ > 0 && recorded.t <= previous_t_)
  {
    throw std::invalid_argument("FmfnnTrainer: t: sample " + std::to_string(recorded.t) + " of trial " +
                                std::to_string(recorded.trial) + " follows sample " + std::to_string(previous_t_) +
                                "; records must be in the order they were taken");
  }
  trial_ = recorded.trial;
  next_t_ = recorded.t + 1;
  return advance(recorded.trial, recorded.t, recorded.f3, recorded.f3_reference);
}

TrajectorySample FmfnnTrainer::advance(std::size_t trial, std::size_t t, double f3, double f3_reference)
{
  constexpr std::size_t kRing = LearningParameters::kMaxCreditDelay;
  // The areas kept are those of consecutive samples; after a gap F3(t − d) is unknown.
  if (recent_count_ > 0 && t != previous_t_ + 1)
    forgetAreas();
  const std::size_t d = parameters_.credit_delay;
  if (d == 0)
    learn(f3, f3_reference - f3);
  else if (recent_count_ >= d)
    learn(recent_f3_[(t - d) % kRing], f3_reference - f3);
  recent_f3_[t % kRing] = f3;
  recent_count_ = std::min(recent_count_ + 1, kRing);
  previous_t_ = t;
  return record(trial, t, f3, f3_reference);
}

TrajectorySample FmfnnTrainer::record(std::size_t trial, std::size_t t, double f3, double f3_reference) const
{
  TrajectorySample sample;
  sample.trial = trial;
  sample.trajectory_class = trajectory_class_;
  sample.t = t;
  sample.time_since_d = (static_cast<double>(t) + trajectory_.crossing_offset) * sample_period_;
  sample.f3 = f3;
  sample.f3_reference = f3_reference;
  sample.delta_f3_at_d = trajectory_.delta_f3_at_d;
  sample.commanded_dx3 = network_.step(f3);
  return sample;
}

void FmfnnTrainer::learn(double credited_f3, double error)
{
  const double gain = network_.slope() * parameters_.eta * error;
  if (parameters_.rule == LearningRule::Printed)
  {
    // Eq. (11) as printed: every weight by the same step.
    for (std::size_t i = 0; i < network_.size(); ++i)
      network_.addToWeight(i, gain * kAreaGrowsWithWeight);
    return;
  }
  // The rules that fired for F3(t − d) produced the command whose effect F3(t) measures.
  for (const fuzzy::Membership& m : network_.activeMemberships(credited_f3))
  {
    if (!(m.weight > 0.0))
      continue;
    switch (parameters_.rule)
    {
      case LearningRule::Printed:
        break;
      case LearningRule::PaperSign:
        // Eq. (11): sign-based weight update.
        network_.addToWeight(m.index, gain * kAreaGrowsWithWeight);
        break;
      case LearningRule::MembershipWeighted:
        // Eq. (8) with dF3/dlambda_i proportional to Phi_i(F3(t − d)).
        network_.addToWeight(m.index, gain * kAreaGrowsWithWeight * m.weight);
        break;
    }
  }
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
