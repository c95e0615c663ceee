#include "fuzzy_visual_servo/learning/online_learning.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "fuzzy_visual_servo/learning/class_keys.h"

namespace fuzzy_visual_servo
{
namespace learning
{
OnlineLearning::OnlineLearning(TrajectoryLibrary library, FmfnnSet networks, Options options)
  : library_(std::move(library)), networks_(std::move(networks)), options_(std::move(options))
{
  if (networks_.size() != library_.size())
    throw std::invalid_argument("OnlineLearning: " + std::to_string(networks_.size()) + " networks for " +
                                std::to_string(library_.size()) + " trajectory classes");
  if (options_.trajectory_class < -1 || options_.trajectory_class >= static_cast<int>(library_.size()))
    throw std::invalid_argument("OnlineLearning: trajectory_class: " + std::to_string(options_.trajectory_class) +
                                " is no class of the library (0.." + std::to_string(library_.size() - 1) +
                                ", or -1 for the class nearest delta F3 at D)");
  options_.parameters.validate();
  trials_of_class_.assign(library_.size(), 0);
}

void OnlineLearning::beginTrial()
{
  trial_.emplace(Trial{});
}

void OnlineLearning::beginEvaluation(StepChange change)
{
  trial_.emplace(Trial{});
  trial_->learns = false;
  trial_->change = change;
}

std::optional<std::size_t> OnlineLearning::trajectoryClass() const
{
  if (options_.trajectory_class < 0)
    return std::nullopt;
  return static_cast<std::size_t>(options_.trajectory_class);
}


TrajectorySample OnlineLearning::step(double f3, double delta_f3_at_d)
{
  if (!trial_)
    throw std::logic_error("OnlineLearning::step: no trial under way (beginTrial)");
  Trial& trial = *trial_;
  if (!trial.trainer)
  {
    if (options_.trajectory_class >= 0)
      trial.trajectory_class = static_cast<std::size_t>(options_.trajectory_class);
    else
    {
      const ClassBracket b = networks_.bracket(delta_f3_at_d);
      trial.trajectory_class = b.upper_weight >= 0.5 ? b.upper : b.lower;
    }
    trial.trainer = std::make_unique<FmfnnTrainer>(networks_.network(trial.trajectory_class),
                                                   library_.trajectory(trial.trajectory_class),
                                                   trial.trajectory_class, library_.samplePeriod(),
                                                   options_.parameters);
    trial.trainer->beginTrial();
    trial.number = trials_of_class_[trial.trajectory_class];
    if (trial.learns)
      ++trials_of_class_[trial.trajectory_class];
  }
  TrajectorySample record = trial.learns ? trial.trainer->step(f3) : trial.trainer->evaluate(f3);
  record.trial = trial.number;  // as one trainer running every trial of the class numbers them
  if (!trial.learns && trial.samples == trial.change.at)
    record.commanded_dx3 += trial.change.change;
  if (++trial.samples >= trialLength(trial.trajectory_class))
  {
    if (trial.learns)
    {
      networks_.replaceNetwork(trial.trajectory_class, trial.trainer->network());
      ++completed_;
    }
    trial_.reset();
  }
  return record;
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
