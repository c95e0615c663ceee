#ifndef FUZZY_VISUAL_SERVO_SIM_SCENARIO_H
#define FUZZY_VISUAL_SERVO_SIM_SCENARIO_H

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/common/lens_distortion.h"
#include "fuzzy_visual_servo/common/plant.h"
#include "fuzzy_visual_servo/sim/camera_renderer.h"
#include "fuzzy_visual_servo/sim/scara_model.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// The shortest Bullet step a scenario may ask for [s]: at 1e-5 s a start already takes about
/// 1.4 s of wall time per visual sample's worth of servo, so the work of any accepted scenario
/// stays bounded.
constexpr double kMinPhysicsStep = 1e-5;

/// The most physics steps one visual sample may take (timing.visual_period over
/// timing.physics_step): with kMinPhysicsStep, the work of one image of any accepted scenario is
/// bounded by a count, the same on every machine (the paper's scenario takes 160).
constexpr long kMaxPhysicsStepsPerVisualSample = 20000;

/// The most pixels a scenario's camera may have (width x height; 8192 x 8192, more than the
/// largest machine-vision sensors): one rendered image stays a bounded allocation (64 MiB of
/// mono8), where 100000 x 100000 would ask for 10 GB.
constexpr long long kMaxCameraPixels = 8192LL * 8192LL;

/// Clocks of the simulation (paper Sec. 5).
struct TimingConfig
{
  double physics_step = 0.001;    ///< [s]
  double control_period = 0.040;  ///< [s] joint set points; an integer multiple of physics_step
  double visual_period = 0.160;   ///< [s] images and commands; an integer multiple of control_period
  int command_delay_samples = 1;  ///< [samples] from the image a command answers to its execution
};

/// Cartesian behaviour of the camera (paper Sec. 3 and 5).
struct MotionConfig
{
  double lag_pole = 6.5;                     ///< translation lag a in a/(s + a) [1/s]
  double rotation_lag_pole = 6.5;            ///< heading lag [1/s]
  double max_translation_per_sample = 0.011; ///< per axis per visual sample [m]
  double max_rotation_per_sample = 0.0873;   ///< g_βm, heading change per visual sample [rad]
  double linear_move_acceleration = 0.25;    ///< [m/s^2]
  double arrival_position_tolerance = 1e-5;  ///< [m]
  double arrival_yaw_tolerance = 1e-5;       ///< [rad]
};

/// Joint servos: computed torque with critically damped (by default) error dynamics.
struct ServoConfig
{
  double bandwidth = 200.0;  ///< natural frequency of the joint error [rad/s]
  double damping_ratio = 1.0;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< [m/s^2], robot frame
  JointVector home_joints = JointVector(1.8, -1.6, 0.3, 0.0);  ///< posture before the first reset
};

/// Pinhole camera from lens and sensor data.
struct CameraConfig
{
  double focal_length = 0.0075;   ///< [m]
  double sensor_width = 0.0064;   ///< [m]
  double sensor_height = 0.0048;  ///< [m]
  int width = 640;                ///< [px]
  int height = 480;               ///< [px]
  /// Principal point minus the image centre, x right, y down [px]; optional in files (0, 0).
  Eigen::Vector2d principal_point_offset = Eigen::Vector2d::Zero();
  /// The lens's distortion, `camera.distortion: [k1, k2, p1, p2, k3]` (plumb_bob, as camera_info's
  /// D); optional in files, all zero (a pinhole) by default.
  LensDistortion distortion;

  CameraIntrinsics intrinsics() const
  {
    CameraIntrinsics k = CameraIntrinsics::fromSensor(focal_length, sensor_width, sensor_height, width, height);
    k.cx += principal_point_offset.x();
    k.cy += principal_point_offset.y();
    return k;
  }
};

/// The square target at rest.
struct ObjectConfig
{
  double side = 0.04;                                          ///< [m]
  Eigen::Vector3d centre = Eigen::Vector3d(0.500, 0.558, 0.108);  ///< [m], robot frame
  double yaw = 0.0;                                            ///< [rad]
  double pitch = 0.0;                                          ///< [rad]
};

/// Points of the paper's experiments, robot frame [m].
struct PaperPoints
{
  Eigen::Vector3d target = Eigen::Vector3d(0.253, 0.558, 0.108);  ///< T
  std::vector<Eigen::Vector3d> learning_starts;                   ///< L1..L4
  std::vector<Eigen::Vector3d> test_starts;                       ///< A1..A4
  /// [yaw, pitch, roll] of each test start [rad]; optional in files (all 0), 4 when given.
  std::vector<Eigen::Vector3d> test_start_angles;
};

/// The moving-object experiment of Fig. 11.
struct TrackingConfig
{
  Eigen::Vector3d object_start = Eigen::Vector3d(0.430, 0.558, 0.430);  ///< [m]
  Eigen::Vector3d object_end = Eigen::Vector3d(0.447, 0.552, 0.412);    ///< [m]
  double object_speed = 0.003;                                          ///< [m/s]
  double object_yaw = 0.0;                                              ///< [rad]
  Eigen::Vector3d camera_start = Eigen::Vector3d(0.390, 0.800, 0.390);  ///< [m]
};

/// Where `experiment benchmark` draws its seeded random starts: each coordinate uniform in its
/// closed range [low, high]. Robot frame [m], angles [rad]; pitch and roll on the free camera
/// only (the SCARA's are 0).
struct BenchmarkEnvelope
{
  Eigen::Vector2d x = Eigen::Vector2d::Zero(), y = Eigen::Vector2d::Zero(), z = Eigen::Vector2d::Zero();
  Eigen::Vector2d yaw = Eigen::Vector2d::Zero();
  Eigen::Vector2d pitch = Eigen::Vector2d::Zero();
  Eigen::Vector2d roll = Eigen::Vector2d::Zero();
};

/// What carries the camera.
enum class RobotKind
{
  /// The paper's four-axis SCARA of urdf/scara.urdf: x, y, z and heading; the line of sight
  /// stays horizontal (pitch and roll increments are not executed).
  Scara,
  /// A camera body flying free in the same Bullet world: all six increments executed, each
  /// with the same lag and per-sample limits; no workspace limits.
  FreeCamera,
};

/// "scara" or "free_camera", as in scenario files.
std::string toString(RobotKind kind);
/// @throws std::invalid_argument naming the text for any other.
RobotKind parseRobotKind(const std::string& text);

/// The scenario's `robot:` entry; optional in files (the SCARA).
struct RobotConfig
{
  RobotKind kind = RobotKind::Scara;
  double mass = 0.3;   ///< free camera: mass of the camera body [kg]
  double size = 0.05;  ///< free camera: edge of the cube the body's inertia is that of [m]
};

/// Everything the simulator and the headless experiments read from config/scenario_paper.yaml.
struct Scenario
{
  std::string source;  ///< file (or label) it was read from, for messages
  TimingConfig timing;
  MotionConfig motion;
  ServoConfig servo;
  CameraConfig camera;
  RenderSettings render;
  std::uint64_t seed = 1;
  RobotConfig robot;
  ObjectConfig object;
  /// Camera pose after construction and reset(); pitch and roll (start.camera_pitch,
  /// start.camera_roll, optional in files) on the free camera only.
  CameraPose start;
  PaperPoints points;
  TrackingConfig tracking;
  /// The `benchmark:` block, optional in files; `experiment benchmark` refuses a scenario without.
  std::optional<BenchmarkEnvelope> benchmark;

  /// The plant this scenario simulates: its visual period, command delay, lag poles and
  /// per-sample limits.
  Plant plant() const;
};

/// Reads and validates a scenario file. A file may begin with `extends: OTHER.yaml` (a path
/// relative to the file): it then holds only what differs from OTHER, whose mappings it
/// overrides key by key (lists and values whole), e.g. another camera.
/// @throws std::runtime_error naming the file when it cannot be read or is not YAML, or when
///         `extends` chains more than 8 files deep;
///         std::invalid_argument naming the file and the field (e.g. "timing.control_period")
///         when a field is missing, of the wrong type or out of range.
Scenario loadScenario(const std::string& path);

/// Same, from YAML text; `source` names it in messages and is the directory an `extends` path
/// is relative to.
Scenario parseScenario(const std::string& yaml_text, const std::string& source);

/// Checks the ranges and relations of all fields.
/// @throws std::invalid_argument "<source>: field '<name>' ..." for the first bad field.
void validateScenario(const Scenario& scenario);

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_SCENARIO_H
