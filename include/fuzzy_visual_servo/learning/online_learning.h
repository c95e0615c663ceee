#ifndef FUZZY_VISUAL_SERVO_LEARNING_ONLINE_LEARNING_H
#define FUZZY_VISUAL_SERVO_LEARNING_ONLINE_LEARNING_H

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// A change to one step of an evaluation run (experiments::areaResponseToCommand()).
struct StepChange
{
  std::size_t at = 0;   ///< the D->T sample whose step changes, from 0
  double change = 0.0;  ///< added to its deltaX3 [m]
};

/// The paper's learning trials (§3) as a running servo makes them, one after the other, over a
/// set of networks: a trial trains one class's network with an FmfnnTrainer started from the
/// class's current weights (Eq. 11 online on the D->T samples), and ends after the class's
/// desired trajectory plus hold_samples, when the learnt network replaces the class's. Nothing
/// carries from one trial to the next but the weights, so this learns what one trainer running
/// the same trials learns (experiments::trainNetworks), bit for bit.
class OnlineLearning
{
public:
  struct Options
  {
    /// The class every trial trains; -1: the class nearest the delta F3 measured at D.
    int trajectory_class = -1;
    LearningParameters parameters;
    /// D->T samples per trial after F3^R has ended, at the set point F3^T: they teach the stop
    /// (the weights around F3^T), so about as many as the trajectory has.
    std::size_t hold_samples = 15;
  };

  /// @throws std::invalid_argument for a set that does not match the library, a class outside
  ///         it, or invalid learning parameters.
  OnlineLearning(TrajectoryLibrary library, FmfnnSet networks, Options options);

  /// Starts a learning trial; one that had not ended is dropped and teaches nothing.
  void beginTrial();
  /// Starts an evaluation run: a trial of the same class and length whose steps are the class's
  /// network as it is, nothing learnt and nothing replaced (the frozen runs of Fig. 9); `change`
  /// alters one of its steps. One that had not ended is dropped.
  void beginEvaluation(StepChange change = StepChange());
  /// Drops the trial under way; it teaches nothing.
  void abortTrial() { trial_.reset(); }
  /// A trial (learning or evaluation) has begun and not yet ended.
  bool inTrial() const { return trial_.has_value(); }
  /// The trial under way is an evaluation run.
  bool inEvaluation() const { return trial_ && !trial_->learns; }

  /// D->T samples a trial of class c takes: its desired trajectory plus hold_samples.
  std::size_t trialLength(std::size_t c) const { return library_.trajectory(c).size() + options_.hold_samples; }

  /// The class every trial trains; none when it is chosen at D.
  std::optional<std::size_t> trajectoryClass() const;

  /// One D->T sample of the trial: F3 measured [px^2] and delta F3 at D [px^2/sample] (used by
  /// the first sample to choose the class). Returns the trainer's record, its trial the number
  /// of the class's learning trials begun before; commanded_dx3 is the step to command. The last
  /// sample of the trial ends it; a learning trial's network then replaces the class's.
  /// @throws std::logic_error outside a trial, std::invalid_argument as FmfnnTrainer::step().
  TrajectorySample step(double f3, double delta_f3_at_d);

  /// The networks with what the ended trials taught.
  const FmfnnSet& networks() const { return networks_; }
  /// Trials ended so far.
  std::size_t completedTrials() const { return completed_; }
  const Options& options() const { return options_; }

private:
  struct Trial
  {
    std::size_t trajectory_class = 0;
    std::unique_ptr<FmfnnTrainer> trainer;  ///< from the trial's first D->T sample on
    std::size_t samples = 0;
    std::size_t number = 0;  ///< learning trials of the class begun before this one
    bool learns = true;      ///< false: an evaluation run
    StepChange change;       ///< of an evaluation run
  };

  TrajectoryLibrary library_;
  FmfnnSet networks_;
  Options options_;
  std::optional<Trial> trial_;
  std::size_t completed_ = 0;
  std::vector<std::size_t> trials_of_class_;  ///< trials begun per class, aborted ones included
};

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_ONLINE_LEARNING_H
