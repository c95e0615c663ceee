#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_TRAINING_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_TRAINING_H

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"
#include "fuzzy_visual_servo/learning/online_learning.h"
#include "fuzzy_visual_servo/learning/plant_identification.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// The robot's own linear move from one start L_i to T (§3, Fig. 5, 6), as measured.
struct LinearMoveRecording
{
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< L_i [m]
  sim::LinearMoveInfo move;                         ///< as planned: t_A, t_D, A, D
  std::vector<double> time;                         ///< of each image [s]
  std::vector<double> f3;                           ///< measured area [px^2]
  std::vector<double> distance_to_target;           ///< ground-truth camera to T [m]
  std::vector<Eigen::Vector3d> camera;              ///< ground-truth camera position [m]
  /// D of this move: for the move that defines D (L_1) the image nearest in time to its t_D, for
  /// the others the first image whose area reaches that F3^D
  std::size_t index_of_d = 0;
  double speed_at_d = 0.0;     ///< distance covered in the sample before D per second [m/s]
  learning::DesiredTrajectory trajectory;  ///< F3^R of this start: from D on, F3 >= F3^D
};

struct RecordingOptions
{
  std::size_t settle_samples = 4;  ///< images kept after the move has arrived (F3^T is the last one)
  std::size_t max_samples = 400;   ///< a move that has not arrived by then is an error
};

/// Records the linear move from each start to the scenario's T with the camera heading along
/// robot +X (at the square), measuring F3 at every visual sample, and cuts out the desired
/// trajectories of §5 with one D: the move from the first start (L_1) defines it, as the image
/// nearest in time to where that move starts to decelerate (t_D of the trapezoidal profile),
/// and F3^D as the area measured there; every move, that one included, passes the same D at its
/// own speed, and its F3^R are its samples from the first one reaching F3^D on, keyed by δF3
/// at the crossing (learning::DesiredTrajectory::fromLinearMovePassing()).
/// @throws std::invalid_argument for an unusable start or a move that does not pass D with two
///         images before it, std::runtime_error for a move that does not arrive or whose images
///         do not show the square.
std::vector<LinearMoveRecording> recordLinearMoves(ExperimentRig& rig, const std::vector<Eigen::Vector3d>& starts,
                                                   const RecordingOptions& options = RecordingOptions());

/// The recordings ordered by their delta_F3 at D, as a library keys them.
/// @throws std::invalid_argument naming both starts when two keys are equal.
std::vector<LinearMoveRecording> sortByDeltaF3(std::vector<LinearMoveRecording> recordings);

/// The trajectories of sorted recordings as a library (sample period of the scenario).
learning::TrajectoryLibrary makeLibrary(const std::vector<LinearMoveRecording>& sorted, double sample_period);

/// The A->D step of a learning trial of class c [m] (control::learningTrialParameters()).
double classApproachStep(const ExperimentRig& rig, const learning::TrajectoryLibrary& library, std::size_t c);

struct StartSearchOptions
{
  std::size_t run_up_samples = 8;  ///< start this many steps before D, to reach it at a steady speed
  std::size_t iterations = 6;      ///< corrections of the start at most
  double tolerance = 2e-5;         ///< [m] of the first image past F3^D from where the class's move took it
  /// [m] at least this far past where F3 = F3^D, so that image noise cannot put it before
  double threshold_margin = 2e-4;
  std::size_t max_samples = 100;   ///< an approach that has not reached F3^D by then is an error
};

/// Where the learning trials of each class start, on the L path (the line from T back through
/// path_start, L_1): a servo at the class's speed (classApproachStep()) from there takes its first
/// image with F3 >= F3^D where the class's own linear move took it, distance_to_target[0] from
/// T, so that a trial begins D->T in the state F3^R(0) was measured in, at the class's speed.
/// A trial that predicts a late plant's delay begins D->T where the area at the networks'
/// horizon crosses F3^D: it is the camera's place that horizon later that is put there.
/// @throws std::invalid_argument for a trajectory without distances, std::runtime_error when
///         a servo does not reach F3^D.
std::vector<Eigen::Vector3d> trainingStarts(ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                                            const Eigen::Vector3d& path_start,
                                            const StartSearchOptions& options = StartSearchOptions());

struct TrainingOptions
{
  std::size_t trials = 10;                 ///< learning trials per class (paper: within 30)
  /// After every trial (and once before the first), an evaluation run with learning frozen: the
  /// class's network as it stands, over the whole D->T trajectory (Fig. 9 as the paper means it).
  bool evaluate = true;
  learning::LearningParameters learning;   ///< rule, eta, credit delay; default Eq. (11), d = 1
  learning::FmfnnLayout layout;            ///< rule count and centres of the initial networks
  double slope = 1.0;                      ///< k of g(u) = k u, Eq. (7)
  /// D->T samples per trial after F3^R has ended
  std::size_t hold_samples = learning::OnlineLearning::Options().hold_samples;
  std::size_t max_a_to_d_samples = 100;    ///< a trial that has not reached F3^D by then is an error
  /// Convergence: the RMS of the frozen evaluation run is below this fraction of F3^T.
  double convergence_fraction = 0.01;
  /// What a run that does not complete D->T (a rule that has driven the weights so far that the
  /// camera no longer reaches T) does: throw (true), or end that class's training and record it
  /// in ClassTraining::failure (false, to compare rules).
  bool throw_on_failed_run = true;
};

/// A learning trial's or an evaluation run's D->T samples against F3^R(t).
struct TrialErrors
{
  double rms_f3_error = 0.0;    ///< RMS of F3^R(t) - F3(t) over the trial's D->T samples [px^2]
  double final_f3_error = 0.0;  ///< |F3 - F3^T| at the last sample [px^2]
};

/// One learning trial of one class.
struct TrialResult
{
  std::size_t trajectory_class = 0;
  std::size_t trial = 0;           ///< from 1
  double rms_f3_error = 0.0;       ///< over the D->T samples while learning, F3^R(t) - F3(t) [px^2]
  double final_f3_error = 0.0;     ///< |F3 - F3^T| at the last sample [px^2]
  /// The evaluation run after this trial, learning frozen (TrainingOptions::evaluate).
  std::optional<TrialErrors> evaluation;
  std::vector<ServoSample> samples;  ///< the whole trial, A->D included
};

struct ClassTraining
{
  std::optional<TrialErrors> initial_evaluation;  ///< the network of Eq. (3), before any trial
  std::vector<TrialResult> trials;
  /// trialsToConverge() of the evaluation runs' RMS (of the final errors without evaluation);
  /// 0 = not converged
  std::size_t trials_to_converge = 0;
  /// Why the class's training ended early (TrainingOptions::throw_on_failed_run false); empty when
  /// every trial ran.
  std::string failure;
};

struct TrainingResult
{
  learning::FmfnnSet networks;       ///< the learnt G_i, keyed like the library
  std::vector<ClassTraining> classes;
  std::size_t trials_to_converge = 0;  ///< the largest of the classes'; 0 when one has not converged
  /// The plant identified from the identification moves (recordIdentificationMoves()), where the
  /// caller identified it; in summary.json as `plant`.
  std::optional<learning::PlantIdentification> plant;
};

/// The identification moves of `experiment train` (issue 22, "the plant identified from the
/// recording"): from rest at L1 and L3, `samples` commands along the line of sight, each +-25 mm/s
/// about +6 mm/s over the visual period (signs seeded by `seed`), the gaze held, recorded as a
/// bag holds them (PoseEstimate.z, CameraMotion.translation.z), nothing of the ground truth. The
/// servo's own trials do not serve: over an approach from far with the gaze turning, the fuzzy
/// distance estimate's error changes enough to bend the fitted lag by 20 %, where on these
/// moves it is found within 1 %.
std::vector<learning::IdentificationRun> recordIdentificationMoves(ExperimentRig& rig, std::size_t samples,
                                                                   unsigned seed);

/// Why Eq. (11) must charge an error to the command of some samples back (docs/paper_notes.md):
/// runs class c's trial with `network` frozen twice, the second time with `change` [m] added to
/// the command of D->T sample `at`, and returns how the measured area differed at samples at,
/// at + 1, ..., at + samples - 1 per metre of the change [px^2/m]. The deterministic simulator
/// makes the difference exact; with a command delay of one sample the first two are zero.
/// @throws std::invalid_argument for a zero or non-finite change.
std::vector<double> areaResponseToCommand(ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                                          std::size_t c, const Eigen::Vector3d& start, const learning::Fmfnn& network,
                                          std::size_t at, double change, std::size_t samples);

/// The first trial (from 1) from which every later final error is below the tolerance, or 0.
std::size_t trialsToConverge(const std::vector<double>& final_errors, double tolerance);

/// Fig. 9: trains one network per class of the library. Each trial puts the camera at rest at
/// the class's start heading along robot +X (trainingStarts()) and servos A->D at the class's
/// speed at D (classApproachStep(); for the full-speed class the paper's "maximum velocity
/// unless F3 < F3^D"), the way a servo from anywhere reaches D; from the first image with
/// F3 >= F3^D on, the step is the class's FmfnnTrainer's (Eq. 11), along the line of sight, for
/// the length of F3^R plus hold_samples. The law is the paper's (nothing predicted), except on a
/// plant with more command delay than the networks' (control::learningTrialParameters). Networks
/// start from Fmfnn::initial() (Eq. 3). With `evaluate`, every trial is followed by the same run
/// with the network frozen. `progress` is called after every trial. starts[i] is the start of
/// library class i.
/// @throws std::invalid_argument for sizes that do not match, std::runtime_error for a trial
///         that does not reach D.
TrainingResult trainNetworks(ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                             const std::vector<Eigen::Vector3d>& starts, const TrainingOptions& options,
                             const std::function<void(const TrialResult&)>& progress = nullptr);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_TRAINING_H
