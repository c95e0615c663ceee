#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_TRAINING_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_TRAINING_H

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"
#include "fuzzy_visual_servo/learning/online_learning.h"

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
  std::size_t index_of_d = 0;  ///< the image nearest in time to the move's t_D
  double speed_at_d = 0.0;     ///< distance covered in the sample before D per second [m/s]
  learning::DesiredTrajectory trajectory;  ///< F3^R of this start: from D on, F3 >= F3^D
};

struct RecordingOptions
{
  std::size_t settle_samples = 4;  ///< images kept after the move has arrived (F3^T is the last one)
  std::size_t max_samples = 400;   ///< a move that has not arrived by then is an error
};

/// Records the linear move from each start to the scenario's T with the camera heading along
/// robot +X (at the square), measuring F3 at every visual sample, and cuts out its desired
/// trajectory: D is the image nearest in time to where the move starts to decelerate (t_D of
/// the trapezoidal profile), F3^D the area measured there, and the samples from D on with
/// F3 >= F3^D its F3^R (learning::DesiredTrajectory::fromLinearMove()).
/// @throws std::invalid_argument for an unusable start, std::runtime_error for a move that does
///         not arrive or whose images do not show the square.
std::vector<LinearMoveRecording> recordLinearMoves(ExperimentRig& rig, const std::vector<Eigen::Vector3d>& starts,
                                                   const RecordingOptions& options = RecordingOptions());

/// The recordings ordered by their delta_F3 at D, as a library keys them.
/// @throws std::invalid_argument naming both starts when two keys are equal.
std::vector<LinearMoveRecording> sortByDeltaF3(std::vector<LinearMoveRecording> recordings);

/// The trajectories of sorted recordings as a library (sample period of the scenario).
learning::TrajectoryLibrary makeLibrary(const std::vector<LinearMoveRecording>& sorted, double sample_period);

/// The class the servo switches on: the one whose move passes D fastest, i.e. with the largest
/// approach step at D (the full-speed class of a start far from T); its F3^D is the threshold.
/// @throws std::invalid_argument for an empty library.
std::size_t fullSpeedClass(const learning::TrajectoryLibrary& library);

struct TrainingOptions
{
  std::size_t trials = 10;                 ///< learning trials per class (paper: within 30)
  learning::LearningParameters learning;   ///< rule, eta, credit delay; default Eq. (11), d = 1
  learning::FmfnnLayout layout;            ///< rule count and centres of the initial networks
  double slope = 1.0;                      ///< k of g(u) = k u, Eq. (7)
  /// D->T samples per trial after F3^R has ended
  std::size_t hold_samples = learning::OnlineLearning::Options().hold_samples;
  std::size_t max_a_to_d_samples = 100;    ///< a trial that has not reached F3^D by then is an error
  /// Convergence: the final F3 error is below this fraction of F3^T.
  double convergence_fraction = 0.01;
};

/// One learning trial of one class.
struct TrialResult
{
  std::size_t trajectory_class = 0;
  std::size_t trial = 0;           ///< from 1
  double rms_f3_error = 0.0;       ///< over the D->T samples, F3^R(t) - F3(t) [px^2]
  double final_f3_error = 0.0;     ///< |F3 - F3^T| at the last sample [px^2]
  std::vector<ServoSample> samples;  ///< the whole trial, A->D included
};

struct ClassTraining
{
  std::vector<TrialResult> trials;
  std::size_t trials_to_converge = 0;  ///< trialsToConverge() of the final errors; 0 = not converged
};

struct TrainingResult
{
  learning::FmfnnSet networks;       ///< the learnt G_i, keyed like the library
  std::vector<ClassTraining> classes;
  std::size_t trials_to_converge = 0;  ///< the largest of the classes'; 0 when one has not converged
};

/// The first trial (from 1) from which every later final error is below the tolerance, or 0.
std::size_t trialsToConverge(const std::vector<double>& final_errors, double tolerance);

/// Fig. 9: trains one network per class of the library. Each trial puts the camera at rest at
/// the class's start heading along robot +X, servos A->D at full speed until F3 >= F3^D of the
/// class, then D->T with the step of the class's FmfnnTrainer (Eq. 11) for the length of F3^R
/// plus hold_samples. Networks start from Fmfnn::initial() (Eq. 3). `progress` is called after
/// every trial. starts[i] is the start of library class i.
/// @throws std::invalid_argument for sizes that do not match, std::runtime_error for a trial
///         that does not reach D.
TrainingResult trainNetworks(ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                             const std::vector<Eigen::Vector3d>& starts, const TrainingOptions& options,
                             const std::function<void(const TrialResult&)>& progress = nullptr);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_TRAINING_H
