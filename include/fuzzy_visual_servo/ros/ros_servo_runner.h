#ifndef FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_RUNNER_H
#define FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_RUNNER_H

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ros/ros.h>

#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fuzzy_visual_servo
{
/// How a RosServoRunner runs a servo.
struct RosServoOptions
{
  std::string controller = "servo_controller";  ///< the ServoController nodelet's name (its start service)
  /// the ScaraSim nodelet's name (its reset, pause_physics and unpause_physics services)
  std::string simulator = "scara_sim";
  std::size_t max_samples = 300;                ///< give up after this many visual samples
  std::size_t settle_samples = 6;               ///< recorded after the first ARRIVED
  double wall_timeout = 300.0;                  ///< [s] of wall time for each wait, should the pipeline stall
  /// [s] of wall time without a new servo_state during a run after which it ends as stalled (a
  /// simulator or component gone), instead of waiting out wall_timeout; above the
  /// ServoController's ~stale_timeout (2 s), which answers a missing estimate with a LOST state
  double stall_timeout = 4.0;
  /// consecutive servo_states LOST because an input went stale ("stale: ..." reasons) after
  /// which the run ends as a lost component; one is already ~stale_timeout without an answer
  std::size_t stale_samples = 1;
  /// [s] of wall time between the services' appearance and the simulator's first unpause, e.g.
  /// for a recorder started beside the pipeline to connect to its topics
  double start_delay = 0.0;
};

/// A servo through ROS, recorded as the headless runner records one.
struct RosServoRun
{
  std::vector<experiments::ServoSample> samples;  ///< from the first image of the trial
  std::string failure;                            ///< empty when the run was recorded
  /// The pipeline lost a part during the run (a stall, or inputs gone stale), naming it in
  /// failure: the next run would fail the same way. The samples up to then are kept.
  bool pipeline_lost = false;
};

/// Servos a running pipeline (ScaraSim, a ServoController) from a start and records the trial as
/// the headless runner does: with the simulator paused (its ~pause_physics), its ~reset to the
/// start and the controller's ~start, then ~unpause_physics and every servo_state of the new run with
/// the simulator's ground truth (ground_truth/camera_pose) at its image, until ARRIVED plus
/// settle_samples, max_samples, or the controller's stop (IDLE, as a learning trial ends).
/// Spins the global callback queue itself (spinUntil()); single-threaded use only.
class RosServoRunner
{
public:
  RosServoRunner(ros::NodeHandle nh, const sim::Scenario& scenario, RosServoOptions options);

  /// Waits until the simulator's pause_physics, unpause_physics, reset and the controller's start
  /// services exist, unpauses the simulator (which may have started paused) and waits until the
  /// controller answers images.
  /// @return empty, or what did not appear
  std::string waitForPipeline();

  /// One servo from the camera at rest at `start` [m] with heading `yaw` [rad]; returns with the
  /// simulator paused where the run ended. The samples' time is the run's simulation time (its
  /// ROS stamp less the reset's start_time).
  RosServoRun servoFrom(const Eigen::Vector3d& start, double yaw = 0.0);
  /// The same from a pose with pitch and roll (the free camera).
  RosServoRun servoFrom(const sim::CameraPose& start);

  /// The simulator's ~pause_physics, ~unpause_physics.
  /// @return whether the call succeeded
  bool pause();
  bool unpause();

  /// Where the camera should end: at T, looking at the square's centre.
  static sim::CameraPose desiredPose(const sim::Scenario& scenario);

private:
  /// One of the simulator's services, relative to nh_.
  std::string simulatorService(const std::string& name) const { return options_.simulator + "/" + name; }

  ros::NodeHandle nh_;
  sim::Scenario scenario_;
  RosServoOptions options_;
  ros::Subscriber state_sub_, truth_sub_;
  std::vector<ServoState::ConstPtr> states_;  ///< not yet looked at
  std::map<ros::Time, sim::CameraPose> truth_;  ///< of the current run
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_RUNNER_H
