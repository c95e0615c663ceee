#ifndef FUZZY_VISUAL_SERVO_SIM_SCARA_SIMULATOR_H
#define FUZZY_VISUAL_SERVO_SIM_SCARA_SIMULATOR_H

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "fuzzy_visual_servo/sim/bullet_free_camera.h"
#include "fuzzy_visual_servo/sim/bullet_scara.h"
#include "fuzzy_visual_servo/sim/command_statistics.h"
#include "fuzzy_visual_servo/sim/camera_renderer.h"
#include "fuzzy_visual_servo/sim/linear_move.h"
#include "fuzzy_visual_servo/sim/scara_model.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "fuzzy_visual_servo/sim/target_object.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// One image of the eye-in-hand camera.
struct VisualSample
{
  cv::Mat image;      ///< mono8, intrinsics().width x height
  double time = 0.0;  ///< sim time of the exposure [s]
  CameraPose camera;  ///< camera pose at the exposure (ground truth)
  /// From the exposure to the image's delivery by the camera [s]: 0 from the simulator;
  /// CameraFaults sets it (a delay, jitter, a repeated frame's age).
  double delivery_delay = 0.0;
};

/// A linear move as planned (paper Fig. 6). Times are sim times [s]; positions in the robot
/// frame [m]. A and D are where the camera itself is at t_A and t_D, i.e. the trapezoidal
/// reference passed through the first-order lag, predicted when the move starts.
struct LinearMoveInfo
{
  CameraPose start;
  CameraPose target;
  double start_time = 0.0;
  double acceleration_end_time = 0.0;   ///< t_A: the reference stops accelerating
  double deceleration_start_time = 0.0; ///< t_D: the reference starts decelerating
  double reference_end_time = 0.0;      ///< the reference reaches the target
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< camera position at t_A
  Eigen::Vector3d d = Eigen::Vector3d::Zero();  ///< camera position at t_D
  Eigen::Vector3d reference_a = Eigen::Vector3d::Zero();  ///< reference position at t_A
  Eigen::Vector3d reference_d = Eigen::Vector3d::Zero();  ///< reference position at t_D
  bool active = false;     ///< still running
  bool done = false;       ///< arrived within the scenario's arrival tolerances
  bool cancelled = false;  ///< superseded by a command, a hold or a workspace limit
};

/// Headless simulation of the paper's set-up: the SCARA of urdf/scara.urdf as a Bullet multibody,
/// its eye-in-hand camera, and the square target, on three clocks (scenario `timing`):
///
/// - physics step (1 ms): computed-torque joint servos track the joint set points, Bullet
///   integrates the arm;
/// - control period (40 ms): the camera reference is passed through the first-order lag
///   a/(s + a) of each actuated axis (x, y, z and heading; paper Fig. 6), converted to joint set
///   points by inverse kinematics, and linearly interpolated over the next period;
/// - visual period (160 ms): commands take effect, images are taken.
///
/// Commands are camera-frame increments per visual sample (CameraIncrement). The SCARA executes
/// δX1..δX3 and δX5; each translation is saturated at motion.max_translation_per_sample and δX5 at
/// motion.max_rotation_per_sample. A command given after the image of sample n is executed at
/// sample n + timing.command_delay_samples (at the next sample boundary if that has passed).
/// NaN/inf commands are refused and hold the robot still. Goals beyond the reach or the joint
/// limits are cut where the camera leaves the reachable set.
///
/// With `robot.kind: free_camera` (config/scenario_free_camera.yaml) the same simulator flies a
/// free camera body instead (BulletFreeCamera): on the same clocks, the reference of all six
/// axes (position, heading, pitch and roll) passes through the same lag, and the same servo,
/// on the body's pose instead of the joints, tracks it. It executes all six increments, each
/// saturated at the same per-sample limits (rotations at g_βm), and has no workspace limits.
/// Not thread-safe.
class ScaraSimulator
{
public:
  /// Builds the robot from the URDF and resets to scenario.start.
  /// @throws std::runtime_error for an unusable URDF, std::invalid_argument for a bad scenario or
  ///         an unreachable start.
  ScaraSimulator(const Scenario& scenario, const std::string& urdf_path);

  /// Puts the camera at rest at the given position [m] and heading [rad] and restarts the clock
  /// at 0: pending commands and any linear move are dropped, statistics cleared, the object put
  /// back at rest in its scenario pose, and the camera noise restarted from the scenario seed.
  /// @throws std::invalid_argument when the pose is out of reach.
  void reset(const Eigen::Vector3d& camera_position, double yaw);
  /// The same with pitch and roll, which must be 0 on the SCARA.
  /// @throws std::invalid_argument when the pose is out of reach, or not finite.
  void reset(const CameraPose& pose);

  /// Queues one visual sample's increment (see class comment). Returns false, counts it and
  /// queues a hold instead when any component is NaN or infinite.
  bool command(const CameraIncrement& increment);

  /// Starts a linear move to `target` [m] (heading kept) from the next control tick, from where
  /// the camera reference is then; drops pending commands. A later command cancels it.
  /// @throws std::invalid_argument for a non-finite or unreachable target.
  const LinearMoveInfo& startLinearMove(const Eigen::Vector3d& target);
  /// Same, turning the heading to `yaw` [rad] along the way (the short way round).
  const LinearMoveInfo& startLinearMove(const Eigen::Vector3d& target, double yaw);
  /// The last linear move started since the reset, if any.
  const std::optional<LinearMoveInfo>& linearMove() const { return move_info_; }

  /// The object moves from `start` to `end` [m] at `speed` [m/s] from now on.
  void setObjectMotion(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double speed);
  /// The object rests at `centre` [m].
  void setObjectCentre(const Eigen::Vector3d& centre);
  /// Yaw about the vertical and pitch about the face's horizontal axis [rad] (see TargetObject).
  void setObjectOrientation(double yaw, double pitch);

  /// One physics step.
  void advance();
  /// Runs physics up to the end of the current control period.
  /// @return whether that is a visual sample, whose image is due now
  bool stepControlPeriod();
  /// Runs whole control periods up to the next visual sample (a visual period is a whole number
  /// of them, as the scenario checks), without taking its image.
  void stepToVisualSample();
  /// stepToVisualSample(), then takes the sample's image.
  VisualSample stepVisualSample();
  /// Takes an image now (advances the noise sequence).
  cv::Mat renderImage();
  /// Views averaged over an exposure (RenderSettings::exposure_time > 0): the square's corners at
  /// the middle of each, interpolated linearly between the start of the last control period and
  /// now, which is exact for a camera and square moving uniformly over it.
  static constexpr int kExposureSubframes = 8;
  /// Images show the background only, as if something covered the square (CameraFaults); a
  /// reset does not change it.
  void setObjectHidden(bool hidden) { object_hidden_ = hidden; }
  bool objectHidden() const { return object_hidden_; }

  double time() const { return static_cast<double>(step_) * dt_; }  ///< sim time [s]
  std::uint64_t physicsSteps() const { return step_; }
  /// The robot carrying the camera (Scenario::robot).
  RobotKind robotKind() const { return scenario_.robot.kind; }
  /// The SCARA's joints; none (and zeros) for the free camera.
  std::vector<std::string> jointNames() const;
  JointVector jointPositions() const;   ///< [rad, rad, m, rad]
  JointVector jointVelocities() const;  ///< [rad/s, rad/s, m/s, rad/s]
  JointVector jointSetpoint() const;  ///< the servo reference now

  CameraPose cameraPose() const;                ///< optical centre and heading, from the joints
  Eigen::Isometry3d cameraLinkPose() const;     ///< camera_link (REP 103 body: x forward, z up)
  Eigen::Isometry3d cameraOpticalPose() const;  ///< camera_optical_frame (z forward, x right, y down)
  CameraPose cameraGoal() const;                ///< the reference the lag is following now
  Eigen::Isometry3d objectPose() const;         ///< object frame (see TargetObject) in the robot frame
  std::array<Eigen::Vector3d, 4> objectCornersInCamera() const;  ///< optical frame [m], TargetObject order

  const CameraIntrinsics& intrinsics() const { return renderer_.intrinsics(); }
  /// The lens the images are taken through (camera.distortion; a pinhole by default).
  const LensDistortion& lens() const { return renderer_.lens(); }
  const Scenario& scenario() const { return scenario_; }
  const ScaraModel& model() const { return model_; }
  const CommandStatistics& commandStatistics() const { return stats_; }
  std::size_t endStopEvents() const;
  CameraRenderer& renderer() { return renderer_; }

private:
  struct Pending
  {
    std::uint64_t due_sample;
    CameraIncrement increment;
    bool hold;
  };

  void onVisualSample(std::uint64_t sample);
  void onControlTick();
  void advanceFreeCamera();
  void applyIncrement(const CameraIncrement& increment);
  void hold();
  void cancelMove();
  CameraPose referenceAt(double t) const;
  CameraPose lag(const CameraPose& y, const CameraPose& r_now, const CameraPose& r_next) const;
  bool feasible(const CameraPose& pose, JointVector* q) const;
  const LinearMoveInfo& beginMove(const CameraPose& target);
  double nextTickTime() const;

  Scenario scenario_;
  ScaraModel model_;
  std::unique_ptr<BulletScara> bullet_;       ///< RobotKind::Scara
  std::unique_ptr<BulletFreeCamera> free_;   ///< RobotKind::FreeCamera
  CameraRenderer renderer_;
  TargetObject object_;

  double dt_;
  double control_period_;
  std::uint64_t steps_per_control_;
  std::uint64_t steps_per_visual_;
  double kp_;
  double kd_;
  std::uint64_t step_ = 0;
  /// The square's corners in the camera at the start of the current control period, for the
  /// motion during an exposure (RenderSettings::exposure_time); unset after a reset or a jump.
  std::optional<std::array<Eigen::Vector3d, 4>> corners_at_period_start_;

  CameraPose goal_;       ///< lag input while no linear move runs
  CameraPose tick_pose_;  ///< lag output at the end of the current control period
  CameraPose segment_from_;  ///< free camera: reference at the start of the control period
  CameraPose segment_to_;    ///< ... and at its end
  JointVector q_from_ = JointVector::Zero();
  JointVector q_to_ = JointVector::Zero();
  std::uint64_t segment_start_ = 0;
  Eigen::Matrix4d inertia_ = Eigen::Matrix4d::Identity();
  JointVector gravity_effort_ = JointVector::Zero();

  std::deque<Pending> pending_;
  std::optional<LinearMoveProfile> move_;
  std::optional<LinearMoveInfo> move_info_;
  CommandStatistics stats_;
  bool object_hidden_ = false;
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_SCARA_SIMULATOR_H
