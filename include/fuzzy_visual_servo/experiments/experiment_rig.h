#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_EXPERIMENT_RIG_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_EXPERIMENT_RIG_H

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/learning/recording_rig.h"
#include "fuzzy_visual_servo/sim/live_simulation.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// What one visual sample gives the control loop: the image and where the camera was (the
/// robot's own kinematics), and what the feature extractor and the fuzzy estimator made of it.
/// Why ExperimentRig::placeCamera() refused a start: an std::invalid_argument whose reason a
/// caller that draws starts (`experiment benchmark`) can count.
class StartRefused : public std::invalid_argument
{
public:
  enum class Reason
  {
    NotFinite,
    Unactuated,  ///< pitch or roll on the SCARA
    OutOfReach,
    NotInView,
  };
  StartRefused(Reason reason, const std::string& message) : std::invalid_argument(message), reason_(reason) {}
  Reason reason() const { return reason_; }

private:
  Reason reason_;
};

struct Observation
{
  /// Whether the camera delivered an image at this sample (sim::CameraFaults); without one,
  /// sample holds the time and camera pose of the exposure only, features and estimate are empty.
  bool delivered = true;
  /// The image delivered (with its own exposure time and pose: an earlier one when delayed or
  /// repeated).
  sim::VisualSample sample;
  features::QuadFeatures features;
  estimation::FuzzyEstimate estimate;
};

/// The headless set-up of the paper's §5 with the same core objects the nodelets chain
/// (ScaraSim -> FeatureExtractor -> FuzzyEstimator): the simulator, the feature extractor with
/// the scenario's intrinsics, and the fuzzy estimator on a set of rule tables.
class ExperimentRig
{
public:
  /// @throws as sim::ScaraSimulator and estimation::FuzzyPoseEstimator.
  ExperimentRig(const sim::Scenario& scenario, const std::string& urdf_path,
                std::shared_ptr<const estimation::EstimatorTables> tables,
                const features::QuadDetectorConfig& detector = features::QuadDetectorConfig());

  sim::ScaraSimulator& simulator() { return live_.simulator(); }
  const sim::ScaraSimulator& simulator() const { return live_.simulator(); }
  const sim::Scenario& scenario() const { return live_.simulator().scenario(); }
  const estimation::EstimatorTables& tables() const { return *estimator_.tables(); }
  const features::FeatureExtractor& extractor() const { return tracker_.extractor(); }
  /// What learned steps made on this rig hold for: the scenario's robot kind and square, and
  /// the camera the extractor measures the features in (the tables' reference camera).
  learning::RecordingRig recordingRig() const;
  /// How observe() finds the square: tracked from image to image (features::FeatureTracker), or
  /// each image searched whole; the tracker's counts. Tracking is on unless switched off here.
  void setFeatureTracking(bool enabled) { tracker_.setEnabled(enabled); }
  const features::FeatureTracker& tracker() const { return tracker_; }
  const estimation::FuzzyPoseEstimator& estimator() const { return estimator_; }

  /// Z_T: how far T of the scenario lies in front of the square [m].
  double targetDistance() const;

  /// Where the camera should be now: Z_T in front of the square's centre along the normal of its
  /// face, looking at it (for the resting square of the scenario, T itself). On the SCARA the
  /// heading of the face's normal (pitch and roll 0, which it cannot change); on the free camera
  /// its optical frame is the square's frame (facing it squarely, its edges along the image's).
  sim::CameraPose desiredCameraPose() const;

  /// Puts the camera at rest at `position` [m] with heading `yaw` [rad] (sim::ScaraSimulator::
  /// reset), then lets `arrange_scene` place or move the square, then checks that the whole
  /// square is in front of the camera and inside the image.
  /// @throws StartRefused "start (x, y, z) m, yaw Y rad: ..." naming the reason: out of
  ///         reach of the robot, or the square not in view.
  void placeCamera(const Eigen::Vector3d& position, double yaw,
                   const std::function<void(sim::ScaraSimulator&)>& arrange_scene = nullptr);
  /// The same with the start's pitch and roll (the free camera; 0 on the SCARA).
  void placeCamera(const sim::CameraPose& start,
                   const std::function<void(sim::ScaraSimulator&)>& arrange_scene = nullptr);

  /// Runs the simulator to the next visual sample and passes the image the camera delivers
  /// (all of them, unless faults are set) through the extractor and the estimator.
  Observation observe();

  /// Camera faults from now on, restarted at every placeCamera(); none by default.
  /// @throws std::invalid_argument (sim::validateFaultSettings)
  void setFaults(const sim::FaultSettings& faults) { live_.faults().setSettings(faults); }
  sim::CameraFaults& faults() { return live_.faults(); }
  const sim::CameraFaults& faults() const { return live_.faults(); }

  /// The control law's parameters for this scenario: maximum speed and rotation per sample, Z_T,
  /// the robot's lag and the visual sampling period (or the model set by setPlantModel()); F3^D
  /// as given [px^2], the rest defaults.
  control::ServoParameters servoParameters(double f3_at_d) const;

  /// The plant servoParameters() gives the law to model (its period, command delay and lag pole)
  /// instead of the scenario's: e.g. the one `experiment train` identified, as a robot's servo
  /// knows only that.
  void setPlantModel(const Plant& model) { plant_model_ = model; }
  /// Whether the learning trials of servoParameters() predict a late plant's delay away
  /// (control::ServoParameters::predictive_trials; default on, off for its ablation).
  void setPredictiveTrials(bool on) { predictive_trials_ = on; }

private:
  std::optional<Plant> plant_model_;
  bool predictive_trials_ = true;
  /// The simulator with its camera faults, as the ScaraSim nodelet runs it.
  sim::LiveSimulation live_;
  features::FeatureTracker tracker_;
  estimation::FuzzyPoseEstimator estimator_;
};

/// A1..A4 of the scenario with their angles (points.test_start_angles; 0 without them).
std::vector<sim::CameraPose> testStarts(const sim::Scenario& scenario);

/// "(x, y, z) m, yaw Y rad", for messages.
std::string describePose(const Eigen::Vector3d& position, double yaw);
/// The same, with ", pitch P rad, roll R rad" when either is not 0.
using sim::describePose;

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_EXPERIMENT_RIG_H
