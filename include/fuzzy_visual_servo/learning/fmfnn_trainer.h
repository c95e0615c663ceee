#ifndef FUZZY_VISUAL_SERVO_LEARNING_FMFNN_TRAINER_H
#define FUZZY_VISUAL_SERVO_LEARNING_FMFNN_TRAINER_H

#include <array>
#include <cstddef>
#include <string>

#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// How much each weight a learning step changes.
///
/// The update is Eq. (11),
///   lambda_i(t+1) = lambda_i(t) + k eta (F3^R(t) − F3(t)) sgn((F3(t) − F3(t−1)) / (lambda_i(t) − lambda_i(t−1))).
/// Read literally, the sign term is sgn(F3(t) − F3(t−1)) sgn(lambda_i(t) − lambda_i(t−1)): F3
/// grows on every approach, so it would repeat the direction of each weight's last change
/// whatever the error, and it is undefined for a weight that did not change. The text says what
/// it stands for, the sign of dF3/dlambda_i, "the size of the object in the image plane is
/// always increasing when the camera is approaching": with k > 0 a larger weight gives a larger
/// step toward the object and so a larger area, hence the sign is +1 and is taken as +1.
///
/// Eq. (11) is printed for every i: Printed does that. But a weight whose basis function was
/// zero when the command was computed did not contribute to the motion that produced F3(t), and
/// changing it would corrupt the command for areas the camera has not reached yet. The other
/// two rules therefore update only the rules that fired for the area F3(t − d) whose command the
/// error is charged to (at most two), d = LearningParameters::credit_delay; d = 0 is the
/// current sample, as printed.
enum class LearningRule
{
  /// Eq. (11) as printed: every lambda_i gets the full step k eta e(t), whichever rule fired.
  Printed,
  /// Eq. (11) on the firing rules: each gets the full step k eta e(t).
  PaperSign,
  /// The gradient of E(t) (Eq. 5, 8) with dF3/dlambda_i taken proportional to Phi_i(F3(t − d)):
  /// lambda_i += k eta e(t) Phi_i(F3(t − d)). The two firing rules share the step in proportion
  /// to how much each produced the command, so the rule nearest the area learns most and its
  /// neighbour is not pulled along at full strength.
  MembershipWeighted,
};

/// "printed", "paper_sign" or "membership_weighted", as in files and parameters.
std::string toString(LearningRule rule);
/// @throws std::invalid_argument naming the text when it is none of the names.
LearningRule parseLearningRule(const std::string& text);

struct LearningParameters
{
  /// Largest credit_delay accepted [samples].
  static constexpr std::size_t kMaxCreditDelay = 16;
  /// Largest eta accepted [m/px²]: with it an error of 1 % of a 10⁴ px² area changes a weight by
  /// 1 cm in one sample, beyond any useful rate (docs/file_formats.md).
  static constexpr double kMaxEta = 1e-4;

  LearningRule rule = LearningRule::PaperSign;
  /// Learning rate eta of Eq. (11), > 0 [m/px²] for k = 1 (lambda is in m/k, so in general eta
  /// is in m/(k² px²)). The default suits areas of about 10⁴ px², the paper's 4 cm square seen
  /// through a 7.5 mm lens at 25-35 cm.
  double eta = 5.0e-7;
  /// d in [0, kMaxCreditDelay] [visual samples]: the error e(t) is charged to the rules that
  /// fired for F3(t − d); 0 is the current sample, as Eq. (11) is printed. A command given after
  /// image t is executed from image t + 1 on, and the robot follows it through a lag of about one
  /// visual sample (the 6.5/(s+6.5) of Fig. 6 has a time constant of 154 ms, the sample is
  /// 160 ms), so it shows mostly at t + 2 and t + 3 (docs/paper_notes.md, Eq. 11). Ignored by
  /// LearningRule::Printed, which changes every weight.
  std::size_t credit_delay = 1;

  /// @throws std::invalid_argument "LearningParameters: <field>: ..." for a non-finite or
  ///         non-positive eta, a credit_delay above kMaxCreditDelay, an unknown rule.
  void validate() const;
};

/// One visual sample of a learning trial: everything Eq. (11) needs, so that a recording of
/// these records (e.g. a bag) can be replayed to the same weights, and what was commanded.
struct TrajectorySample
{
  std::size_t trial = 0;             ///< learning trial, numbered from 0 by the trainer
  std::size_t trajectory_class = 0;  ///< index of the desired trajectory in its library
  std::size_t t = 0;                 ///< visual samples since D
  /// Time since the area crossed F3^D [s]: (t + the trajectory's crossing_offset) times the visual
  /// sampling period, so that f3_reference is DesiredTrajectory::referenceSinceCrossing() there.
  double time_since_d = 0.0;
  double f3 = 0.0;                   ///< measured area F3(t) [px²]
  double f3_reference = 0.0;         ///< desired area F3^R(t) [px²]
  double delta_f3_at_d = 0.0;        ///< δF3 at D of the desired trajectory [px²/sample]
  double commanded_dx3 = 0.0;        ///< approach step δX3(t) commanded for the next sample [m]

  bool operator==(const TrajectorySample& other) const;
  bool operator!=(const TrajectorySample& other) const { return !(*this == other); }
};

/// Trains one network G_i on its desired trajectory, trial after trial (§3, Eq. 11).
///
/// At each visual sample t of a trial the trainer first learns from the error
/// e(t) = F3^R(t) − F3(t) of the sample, charging it to the rules that produced the command of
/// sample t − d (those firing for F3(t − d), d = 1 in the paper), and then commands the step
/// δX3(t) for the area F3(t) with the updated weights. The update depends on nothing but t, the
/// areas F3(t), ..., F3(t − d) of the trial, F3^R(t) and the weights, so the same trainer runs
///  (a) online, in a closed loop with a simulator or the robot: step(f3), and
///  (b) open loop, on the records (a) produced, read back from a bag: replay(record),
/// and (b) reproduces the weights of (a) bit for bit.
class FmfnnTrainer
{
public:
  /// @param network initial G_i, e.g. Fmfnn::initial() or a network learnt before.
  /// @param trajectory the desired trajectory of class trajectory_class, valid.
  /// @param sample_period visual sampling period [s], > 0.
  /// @throws std::invalid_argument for an invalid trajectory, period or parameters.
  FmfnnTrainer(Fmfnn network, DesiredTrajectory trajectory, std::size_t trajectory_class, double sample_period,
               LearningParameters parameters);

  /// Starts the next trial, camera at D: t restarts at 0 and nothing is learnt across the
  /// boundary, since the areas before it belong to another approach.
  void beginTrial();

  /// Online: the area measured at the next visual sample of the current trial, t = 0, 1, ...
  /// F3^R(t) comes from the trajectory (held at its last value after the end).
  /// @returns the record of the sample; commanded_dx3 is the step to execute now [m].
  /// @throws std::logic_error before the first beginTrial(), std::invalid_argument for a
  ///         non-finite f3 (nothing is learnt then).
  TrajectorySample step(double f3);

  /// The record step() would give for the next sample, with the weights left as they are: a run
  /// of the network frozen (the evaluation after a trial, Fig. 9).
  /// @throws as step().
  TrajectorySample evaluate(double f3);

  /// Open loop: learns from a recorded sample exactly as step() did when it was recorded and
  /// returns the record with the command the current weights give. A record of another trial
  /// number than the one before starts a new trial. A sample missing from the recording (t not
  /// following the previous t of the trial) leaves the areas before it unknown, so learning
  /// resumes only d samples after the gap.
  /// @throws std::invalid_argument for a record of another trajectory class, a t not after the
  ///         previous one of the same trial, or non-finite areas.
  TrajectorySample replay(const TrajectorySample& recorded);

  const Fmfnn& network() const { return network_; }
  const DesiredTrajectory& trajectory() const { return trajectory_; }
  const LearningParameters& parameters() const { return parameters_; }
  /// Number of trials begun, by beginTrial() or by replay().
  std::size_t trialCount() const { return trial_count_; }

private:
  /// t of the next online sample; @throws as step().
  std::size_t nextSample(double f3, const char* caller);
  TrajectorySample advance(std::size_t trial, std::size_t t, double f3, double f3_reference);
  TrajectorySample record(std::size_t trial, std::size_t t, double f3, double f3_reference) const;
  void learn(double credited_f3, double error);
  void forgetAreas() { recent_count_ = 0; }

  Fmfnn network_;
  DesiredTrajectory trajectory_;
  std::size_t trajectory_class_;
  double sample_period_;
  LearningParameters parameters_;

  std::size_t trial_count_ = 0;
  std::size_t trial_ = 0;
  std::size_t next_t_ = 0;
  std::size_t previous_t_ = 0;
  /// F3 of the last recent_count_ consecutive samples of the trial, ring-indexed by t.
  std::array<double, LearningParameters::kMaxCreditDelay> recent_f3_{};
  std::size_t recent_count_ = 0;
};

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_FMFNN_TRAINER_H
