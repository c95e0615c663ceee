#ifndef FUZZY_VISUAL_SERVO_ROS_ROS_SCARA_SIM_H
#define FUZZY_VISUAL_SERVO_ROS_ROS_SCARA_SIM_H

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include <image_transport/image_transport.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include "fuzzy_visual_servo/ros/command_input.h"
#include "fuzzy_visual_servo/ros/image_lockstep.h"
#include "fuzzy_visual_servo/ros/nodelet_diagnostics.h"
#include "fuzzy_visual_servo/ros/reconfigure.h"
#include "fuzzy_visual_servo/ros/sim_state_publisher.h"
#include "fuzzy_visual_servo/LinearMove.h"
#include "fuzzy_visual_servo/ResetCamera.h"
#include "fuzzy_visual_servo/ScaraSimConfig.h"
#include "fuzzy_visual_servo/SetObjectMotion.h"
#include "fuzzy_visual_servo/sim/pipeline_sync.h"
#include "fuzzy_visual_servo/sim/live_simulation.h"

namespace fuzzy_visual_servo
{
/// The Bullet-simulated SCARA and its camera on ROS: drives /clock (use with /use_sim_time),
/// publishes joint_states, TF world -> base_link and world -> object, camera images and
/// camera_info at the visual rate and ground truth; executes camera_motion. While a controller
/// publishes camera_motion, each image waits (up to command_timeout of wall time) for the motion
/// answering it (sim::CommandLockstep), so a run is as deterministic as the headless simulator
/// however fast the machine is; pause_physics, reset, the controller's start, unpause_physics
/// begin a run exactly as the headless runner does. The simulation restarts its clock at every
/// reset; the ROS clock it drives does not: each reset starts the new run on a whole second at
/// least a second after the last stamp published, so that /clock, TF and a recorded bag only
/// ever go forward. Parameters: config/scara_sim.yaml and the README.
///
/// A nodelet, a node or a test holds one; its simulation thread runs from construction to
/// destruction.
class RosScaraSim
{
public:
  /// @throws std::runtime_error or std::invalid_argument naming the parameter or file for a
  ///         missing parameter, a bad scenario or URDF.
  RosScaraSim(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~RosScaraSim();
  RosScaraSim(const RosScaraSim&) = delete;
  RosScaraSim& operator=(const RosScaraSim&) = delete;

private:
  void configure(const ScaraSimConfig& config);
  void run();
  void publishImage(const cv::Mat& image, const ros::Time& stamp);
  /// @return whether the image was answered
  bool awaitCommand(const ros::Time& image_stamp);
  /// One command of the robot driver (camera_motion or camera_twist), answering the image of
  /// header.stamp.
  void command(const CameraIncrement& increment, const std_msgs::Header& header);
  bool resetCb(ResetCamera::Request& req, ResetCamera::Response& res);
  bool moveCb(LinearMove::Request& req, LinearMove::Response& res);
  bool objectCb(SetObjectMotion::Request& req, SetObjectMotion::Response& res);
  bool pausePhysics();
  /// The ROS time of sim time t of the current run; called with sim_mutex_ held.
  /// The ROS time of a LiveSimulation clock reading [ns].
  static ros::Time stampAt(std::int64_t clock);
  ros::Time rosTime(double t) const;
  /// live_'s simulator.
  sim::ScaraSimulator& sim() const { return live_->simulator(); }

  /// The diagnostics' status of the lockstep: images answered, waits that timed out, commands
  /// refused since the last update.
  void lockstepStatus(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, pnh_;
  std::string name_;  ///< for the log
  /// /diagnostics: the images' and commands' rates, the lockstep.
  NodeletDiagnostics diagnostics_{ nh_, pnh_ };
  diagnostic_updater::FrequencyStatus* images_out_ = nullptr;
  diagnostic_updater::FrequencyStatus* commands_in_ = nullptr;
  /// The simulation, its camera faults and its clock (under sim_mutex_, but for the pacing,
  /// which only the simulation thread touches).
  std::unique_ptr<sim::LiveSimulation> live_;
  std::mutex sim_mutex_;
  sensor_msgs::CameraInfo camera_info_;
  std::atomic<double> real_time_factor_{ 0.0 };
  std::atomic<double> command_timeout_{ 5.0 };

  sim::PauseGate pause_;
  ImageLockstep lockstep_{ name_ };
  ros::CallbackQueue pause_queue_;  ///< pause_physics and unpause_physics
  std::unique_ptr<ros::AsyncSpinner> pause_spinner_;
  std::atomic<bool> running_{ false };
  std::thread thread_;

  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraPublisher camera_pub_;
  std::unique_ptr<SimStatePublisher> state_;  ///< clock, joints, TF, ground truth
  ros::Publisher latency_pub_;  ///< ~image_to_motion_latency: wall time from an image to its camera_motion [s]
  std::unique_ptr<CommandInput> commands_;  ///< camera_motion or camera_twist
  ros::ServiceServer reset_srv_, move_srv_, object_srv_, pause_srv_, unpause_srv_;
  /// What reconfigure_ reports is what is in effect: a refused configuration is written back.
  ReconfigureInEffect<ScaraSimConfig> in_effect_{ name_ };
  std::unique_ptr<ReconfigureServer<ScaraSimConfig>> reconfigure_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_ROS_SCARA_SIM_H
