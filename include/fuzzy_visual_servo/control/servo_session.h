#ifndef FUZZY_VISUAL_SERVO_CONTROL_SERVO_SESSION_H
#define FUZZY_VISUAL_SERVO_CONTROL_SERVO_SESSION_H

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/control/trajectory_sample_recorder.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/online_learning.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"

namespace fuzzy_visual_servo
{
namespace control
{
/// Where the three tables of a servo are read from.
struct ServoTablePaths
{
  std::string fmfnn;               ///< the FMFNN set (learning::FmfnnSetFile)
  std::string trajectory_library;  ///< its desired trajectories (learning::TrajectoryLibraryFile)
  std::string range_table;         ///< the estimator's F3_hat -> Z table (io::RuleTable)
};

/// The three tables a servo runs on. They belong together: network i was learnt on trajectory i.
struct ServoTables
{
  learning::FmfnnSetFile fmfnn;
  learning::TrajectoryLibraryFile trajectories;
  io::RuleTable range;
  ServoTablePaths paths;  ///< where they were read; empty for tables made in memory

  /// @throws std::invalid_argument naming both files unless the networks match the classes.
  void validate() const;
};

/// The plant the tables were learnt on, as the trajectory library records it; for a library made
/// before the tables recorded their plant, the paper's (§5: one sample of command delay, the
/// 6.5/(s + 6.5) lag, 11 mm and g_beta_m per sample) at the library's sample period.
Plant recordedPlant(const ServoTables& tables);

/// Loads and validates all three; nothing is returned unless all are good.
/// @throws as the loaders (naming the file and field) and ServoTables::validate().
std::shared_ptr<const ServoTables> loadServoTables(const ServoTablePaths& paths);

/// Tables made in memory (experiments): the networks under the name "fmfnn", the library under
/// "trajectories", no provenance.
/// @throws as ServoTables::validate().
std::shared_ptr<const ServoTables> makeServoTables(learning::FmfnnSet networks, learning::TrajectoryLibrary library,
                                                   io::RuleTable range);

/// What one visual sample of a session gives: the command, and what ServoState and a bag's
/// trajectory_samples record of it.
struct SessionSample
{
  ServoCommand command;
  std::size_t trial = 0;      ///< the session's trial the image belongs to (0 before the first start)
  double f3_reference = 0.0;  ///< F3^R at this sample in D->T, else 0 [px^2]
  /// The D->T record of §3: a learning (or evaluation) trial's trainer record, which retraining
  /// replays exactly; for any other servo TrajectorySampleRecorder's, from F3^D on.
  std::optional<learning::TrajectorySample> trajectory_sample;
  bool trial_ended = false;  ///< this sample ended a learning or evaluation trial; the servo has stopped
  /// The image is not newer than the last one (a repeated frame): ignored, no motion.
  bool stale = false;
  std::size_t missed_samples = 0;  ///< visual samples without an image since the last one (dropped or occluded upstream)
};

/// One servo session over a set of tables: the controller, the learning trials of §3 as an
/// explicit mode, the D->T records, the trial count and the provenance of what was learnt. The
/// ServoController nodelet, `experiment` (train, servo, track) and the bags they write all run
/// servos through it, so that a run's records do not depend on where it ran.
///
/// Without learning, start() begins a servo. With learning, start() begins a learning trial
/// (learning::OnlineLearning): its D->T step is the trainer's deltaX3 of Eq. (11), along the line
/// of sight, for the class's trajectory plus the hold samples; then its network replaces the
/// class's and the servo stops. A fixed learning class is run as `experiment train` runs it
/// (control::learningTrialParameters()); startEvaluation() runs the class's network frozen.
class ServoSession
{
public:
  /// @param parameters the servo's (F3^D, limits, law, ...)
  /// @param learning with a value, every start() is a learning trial with these options
  /// @param trials_before trials counted before this session (one that replaces another keeps counting)
  /// @throws std::invalid_argument for parameters or learning options the tables do not allow
  ServoSession(std::shared_ptr<const ServoTables> tables, const ServoParameters& parameters,
               std::optional<learning::OnlineLearning::Options> learning = std::nullopt,
               std::size_t trials_before = 0);

  /// Begins the next trial with the robot at rest: a learning trial with learning, else a servo.
  /// @return "trial N" or "learning trial N"
  std::string start();
  /// Begins an evaluation run (learning only): as a learning trial, with the steps of the class's
  /// network as it is, nothing learnt; `change` alters one step.
  /// @throws std::logic_error without learning.
  std::string startEvaluation(learning::StepChange change = learning::StepChange());
  /// Stops the servo; an unfinished learning trial teaches nothing.
  /// @return "stopped in trial N"
  std::string stop();
  /// The clock went back (a bag played in a loop): what was seen of the D->T phase is forgotten.
  void clockWentBack()
  {
    recorder_.reset();
    last_time_.reset();
  }

  /// One visual sample at time `time` [s] (sim or ROS time of the image's exposure). The
  /// controller's robot model counts the visual samples since the last image from the times:
  /// for those without an image the robot executed no new command. An image not newer than the
  /// last by half a sample period is a repeated frame and gives no motion (SessionSample::stale).
  /// `now` [s], when known (finite), is when the image reached the servo: the image is then
  /// (now - time) / sample_period samples old, rounded down (the whole samples it missed), at
  /// most kMaxImageAgeSamples, and the
  /// predictive law plans over that age too (ServoController::observe()).
  SessionSample update(const features::QuadFeatures& features, const estimation::FuzzyEstimate& estimate,
                       double time, double now = std::numeric_limits<double>::quiet_NaN());

  /// Sets the servo's parameters. A servo under way keeps the F3^D, A->D step, law and target
  /// prediction its start gave it (a learning trial its class's); the rest applies at once.
  /// @throws std::invalid_argument (ServoController::setParameters()), nothing changed then.
  void setParameters(const ServoParameters& parameters);
  /// The parameters set, which the next start() uses.
  const ServoParameters& parameters() const { return parameters_; }

  const ServoController& controller() const { return controller_; }
  const ServoTables& tables() const { return *tables_; }
  std::shared_ptr<const ServoTables> sharedTables() const { return tables_; }
  std::size_t trial() const { return trial_; }
  /// Null without learning.
  const learning::OnlineLearning* learning() const { return learning_ ? &*learning_ : nullptr; }

  /// The tables' networks with what the ended learning trials taught, as a file whose
  /// provenance says so: tool, initial_table, learning_trials, the learning parameters, `date`.
  /// @throws std::logic_error without learning.
  learning::FmfnnSetFile learnedTables(const std::string& date) const;

private:
  ServoParameters trialParameters() const;
  const learning::OnlineLearning& requireLearning(const char* what) const;

  std::shared_ptr<const ServoTables> tables_;
  ServoParameters parameters_;
  ServoController controller_;
  std::optional<learning::OnlineLearning> learning_;
  TrajectorySampleRecorder recorder_;  ///< over tables_->trajectories
  std::size_t trial_ = 0;
  std::optional<double> last_time_;  ///< of the last image servoed in this trial [s]
};

}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_CONTROL_SERVO_SESSION_H
