#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_SERVO_RUNNER_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_SERVO_RUNNER_H

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/control/servo_session.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// One visual sample of an experiment: the time series row written for plots.
struct ServoSample
{
  std::size_t index = 0;  ///< visual samples since the camera was placed, from 1
  double time = 0.0;      ///< sim time of the sample [s]
  /// An image reached the controller at this sample (sim::CameraFaults); without one, nothing
  /// was commanded and status is the last one.
  bool delivered = true;
  double image_time = 0.0;  ///< exposure time of the image the controller saw [s] (time unless delayed or repeated)
  bool features_valid = false;
  control::ServoStatus status;           ///< phase, F3, delta_F3, Psi, estimated errors after the update
  sim::CameraPose camera;                ///< ground truth at the image
  Eigen::Vector3d object_centre = Eigen::Vector3d::Zero();  ///< ground truth at the image [m]
  sim::CameraPose desired;               ///< T relative to the square at the image (ExperimentRig::desiredCameraPose)
  std::optional<double> f3_reference;    ///< F3^R in D->T (control::SessionSample) [px^2]
  /// The D->T record of the sample (control::SessionSample): what a bag's trajectory_samples holds.
  std::optional<learning::TrajectorySample> trajectory_sample;
  std::size_t trial = 0;                 ///< the session's trial
  bool trial_ended = false;              ///< the sample ended a learning or evaluation trial
  features::QuadFeatures features;      ///< of the image, as the controller saw them
  estimation::FuzzyEstimate estimate;     ///< of the image
  Eigen::Isometry3d camera_optical = Eigen::Isometry3d::Identity();  ///< ground truth, robot frame
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();     ///< ground truth, robot frame
  CameraIncrement command;               ///< sent to the robot
  /// Wall time of the session's update for this image [us] (0 without an image); not in the CSV,
  /// which stays deterministic.
  double compute_us = 0.0;

  /// Ground-truth distance between the camera and where it should be [m].
  double positionError() const { return (camera.position - desired.position).norm(); }
};

/// The closed loop of the ROS pipeline without ROS, one visual sample per step():
/// simulator image -> FeatureExtractor -> FuzzyPoseEstimator -> control::ServoSession (the
/// ServoController nodelet's core) -> ScaraSimulator::command, executed from the next sample on,
/// as ScaraSim does it in lockstep. Deterministic for a given scenario (its seed fixes the image
/// noise).
class ServoRunner
{
public:
  /// @param learning with a value, each begin() is a learning trial (control::ServoSession)
  ServoRunner(ExperimentRig& rig, std::shared_ptr<const control::ServoTables> tables,
              const control::ServoParameters& parameters,
              std::optional<learning::OnlineLearning::Options> learning = std::nullopt);
  /// The networks with the library they were learnt on and the rig's range table.
  ServoRunner(ExperimentRig& rig, learning::FmfnnSet networks, learning::TrajectoryLibrary library,
              const control::ServoParameters& parameters);

  /// Places the camera at rest (ExperimentRig::placeCamera) and starts the session's next trial
  /// (ServoSession::start()), whose motion model begins with the robot at rest.
  /// @throws std::invalid_argument for a start out of reach or without the square in view.
  void begin(const Eigen::Vector3d& position, double yaw,
             const std::function<void(sim::ScaraSimulator&)>& arrange_scene = nullptr);
  /// The same from a pose with pitch and roll (the free camera).
  void begin(const sim::CameraPose& start, const std::function<void(sim::ScaraSimulator&)>& arrange_scene = nullptr);
  /// The same for an evaluation run (ServoSession::startEvaluation(); a learning runner only).
  void beginEvaluation(const Eigen::Vector3d& position, double yaw,
                       learning::StepChange change = learning::StepChange());

  /// One visual sample.
  /// @throws std::logic_error before begin().
  ServoSample step();

  const control::ServoController& controller() const { return session_.controller(); }
  const control::ServoSession& session() const { return session_; }
  ExperimentRig& rig() { return rig_; }
  const control::ServoParameters& parameters() const { return session_.parameters(); }

private:
  ExperimentRig& rig_;
  control::ServoSession session_;
  bool begun_ = false;
  std::size_t index_ = 0;
};

/// How long a servo from a start may take.
struct ServoRunOptions
{
  std::size_t max_samples = 300;   ///< give up (arrived = false) after this many samples
  /// Recorded after ARRIVED, while the robot's lag runs out; with a library, at least until the
  /// desired trajectory has ended (ServoMetrics::f3_rms_error_pct).
  std::size_t settle_samples = 6;
  /// The desired trajectories the networks were learnt on; when given, the metrics include the
  /// F3 error against them (ServoMetrics::f3_rms_error_pct).
  const learning::TrajectoryLibrary* library = nullptr;
};

/// How close to T the ground truth must put the camera for an arrival to be one: the 0.5 mm of
/// the experiments' goals. A run that reports ARRIVED farther away is a false arrival [m].
constexpr double kTrueArrivalTolerance = 0.0005;

/// What Fig. 10 shows of one servo, from the ground truth.
struct ServoMetrics
{
  bool arrived = false;
  std::size_t samples_to_arrive = 0;  ///< visual samples from the start to ARRIVED (0 when not)
  std::size_t samples_a_to_d = 0;     ///< visual samples in A->D
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< start [m]
  Eigen::Vector3d d = Eigen::Vector3d::Zero();  ///< camera when the robot begins the first D->T command [m]
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  ///< desired camera position at the end [m]
  double final_error = 0.0;       ///< camera to T at the last sample [m]
  double final_yaw_error = 0.0;   ///< heading error at the last sample [rad]
  double final_pitch_error = 0.0; ///< pitch error at the last sample [rad] (0 on the SCARA)
  double final_roll_error = 0.0;  ///< roll error at the last sample [rad] (0 on the SCARA)
  /// The largest of the three [rad].
  double finalAngleError() const { return std::max({ final_yaw_error, final_pitch_error, final_roll_error }); }
  /// ARRIVED reported while the ground truth puts the camera farther than kTrueArrivalTolerance
  /// from T: a silent wrong answer, which the tools report as a failure (issue 26).
  bool falseArrival() const { return arrived && !(final_error <= kTrueArrivalTolerance); }
  double dt_path_error_mean = 0.0;  ///< mean distance of the D->T samples from the segment D-T [m]
  double dt_path_error_max = 0.0;   ///< largest such distance [m]
  double ad_path_ratio = 0.0;     ///< A->D path length (sample to sample) / |D - A| [1]
  /// The same with D at the image on which the controller switched to D->T, one command delay
  /// earlier: the camera then still runs on along the line of sight for a sample, so the
  /// segment from there to T is not the path the D->T commands can follow.
  Eigen::Vector3d d_switch = Eigen::Vector3d::Zero();  ///< [m]
  double dt_path_error_mean_from_switch = 0.0;         ///< [m]
  double dt_path_error_max_from_switch = 0.0;          ///< [m]
  /// Farthest the camera got past T along the approach line D -> T, over the D->T samples [m], >= 0.
  double overshoot = 0.0;
  /// The networks Eq. (12) blended on this servo (fixed at D) and the weight of the upper one.
  learning::ClassBracket eq12;
  /// D->T samples (up to arrival) on which the robot's per-sample limits changed the command:
  /// the only cap either law puts on the networks' step.
  std::size_t cap_bound_samples = 0;
  /// RMS of F3 - F3^R(t) over the desired trajectory, in % of F3^T: the quantity the FMFNN is
  /// trained to minimise. F3 is the area the networks are evaluated on (ServoStatus::
  /// f3_equivalent, the measured F3 on the L path), F3^R the desired trajectories of the two
  /// classes Eq. (12) blends, blended with its weights, both on the time since the area crossed
  /// F3^D (for a servo that began beyond F3^D, since F3^R reached its first area), over the
  /// images from that crossing until F3^R has ended, whether the servo arrived before or not;
  /// NaN without a library or when the area never reached F3^D.
  double f3_rms_error_pct = std::numeric_limits<double>::quiet_NaN();
  std::size_t f3_reference_samples = 0;  ///< samples in f3_rms_error_pct
  /// Largest commanded translation on any axis [m] and heading change [rad] of one sample: never
  /// beyond the robot's per-sample limits (ServoParameters::max_translation, max_rotation).
  double largest_translation_command = 0.0;
  double largest_rotation_command = 0.0;
  std::size_t samples_without_image = 0;  ///< no image reached the controller (sim::CameraFaults)
  std::size_t lost_samples = 0;           ///< the controller's phase was LOST
  control::ServoPhase final_phase = control::ServoPhase::Idle;
};

/// Metrics of a servo that started at rest at `a` [m]. The controller switches to D->T on an
/// image; the robot executes that command `command_delay_samples` later, and the camera's
/// position then is D. The D->T samples are those from D on (up to arrival when it arrived),
/// the A->D path runs from a to D. With a library, also the F3 error against F3^R.
/// @throws std::invalid_argument when the series is empty or never reached D->T.
ServoMetrics servoMetrics(const std::vector<ServoSample>& samples, const Eigen::Vector3d& a,
                          std::size_t command_delay_samples, const learning::TrajectoryLibrary* library = nullptr);

/// The desired area of a servo whose Eq. (12) bracket is b, tau visual samples after its area
/// crossed F3^D: the two classes' DesiredTrajectory::referenceSinceCrossing() blended with the
/// bracket's weights [px^2].
double blendedReference(const learning::TrajectoryLibrary& library, const learning::ClassBracket& b, double tau);

/// Distance of p from the segment a-b [m] (from a when the segment is a point).
double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// One servo of Fig. 10.
struct ServoRun
{
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  double start_yaw = 0.0;
  double start_pitch = 0.0;  ///< the free camera's [rad]
  double start_roll = 0.0;   ///< the free camera's [rad]
  std::vector<ServoSample> samples;
  ServoMetrics metrics;
  sim::FaultCounts faults;            ///< what the camera faults did (ExperimentRig::setFaults)
  std::size_t saturated_commands = 0; ///< commands the simulator had to clip (sim::CommandStatistics::saturated)
};

/// Servos from a start at rest to T with the learnt networks until ARRIVED (plus
/// settle_samples) or max_samples.
/// @throws std::invalid_argument for a start out of reach or without the square in view, or a
///         servo that never reached D->T.
ServoRun runServo(ServoRunner& runner, const Eigen::Vector3d& start, double yaw,
                  const ServoRunOptions& options = ServoRunOptions());
/// The same from a pose with pitch and roll (the free camera).
ServoRun runServo(ServoRunner& runner, const sim::CameraPose& start, const ServoRunOptions& options = ServoRunOptions());
/// The samples of runServo(), without the metrics of Fig. 10 (`metrics` left empty): for runs
/// judged otherwise (`experiment compare`, `experiment benchmark`), which are results also when
/// the servo never reached D->T.
/// @throws std::invalid_argument for a start out of reach or without the square in view.
ServoRun recordServo(ServoRunner& runner, const sim::CameraPose& start, const ServoRunOptions& options = ServoRunOptions());

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_SERVO_RUNNER_H
