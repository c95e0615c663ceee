#ifndef FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_CONTROLLER_H
#define FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_CONTROLLER_H

#include <memory>
#include <mutex>
#include <map>
#include <set>
#include <string>

#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/ros/nodelet_diagnostics.h"
#include "fuzzy_visual_servo/ros/reconfigure.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/ServoControllerConfig.h"
#include "fuzzy_visual_servo/control/servo_session.h"
#include "fuzzy_visual_servo/ros/exact_stamp_pairing.h"
#include "fuzzy_visual_servo/ros/reload_service.h"

namespace fuzzy_visual_servo
{
/// The ServoController on ROS: a control::ServoSession fed by the features and the estimate of
/// the same image (paired by stamp), publishing camera_motion (stamped with that image, which is
/// what ScaraSim's lockstep waits for), servo_state, trajectory_samples in D->T and the latched
/// reference_trajectories. Every image is answered, with zero motion when idle, arrived or lost.
/// Services ~start, ~stop, ~reload_tables, ~save_tables; dynamic_reconfigure on pnh
/// (cfg/ServoController.cfg). Parameters: config/servo_controller.yaml and the README.
///
/// A nodelet, a node or a test holds one; it is ready when constructed.
class RosServoController
{
public:
  /// @param nh topics; @param pnh parameters, services and dynamic_reconfigure
  /// @throws std::runtime_error or std::invalid_argument naming the parameter or file when a
  ///         table is missing or bad or a parameter is invalid: there is nothing to fall back on.
  RosServoController(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  /// A session on the tables and fixed parameters ~ names now (what start-up and ~reload_tables
  /// read), with the tunable parameters of `tunable`, counting trials after trials_before.
  /// @throws naming the parameter or file; nothing is changed then.
  std::unique_ptr<control::ServoSession> makeSession(const control::ServoParameters& tunable,
                                                      std::size_t trials_before) const;
  control::ServoTablePaths tablePaths() const;
  void publishReferenceTrajectories();
  void configure(const ServoControllerConfig& config);
  bool start(std::string* message);
  bool stop(std::string* message);
  bool reload(std::string* message);
  bool save(std::string* message);
  void answer(const ImageFeatures& features, const PoseEstimate& estimate);
  /// The wall-clock watch over the inputs (~stale_timeout): features that wait too long for
  /// their estimate are answered as a lost target (LOST on servo_state, the robot stops); no
  /// features at all while a servo runs is logged (there is no image to answer). Called by
  /// stale_timer_.
  void watchInputs();
  template <class Arrival>
  void arrived(const Arrival& a, const char* topic);

  /// The diagnostics' statuses: the servo's phase (a lost target warns), and the tables with
  /// the robot model against the plant they were learnt on. Called with mutex_ not held.
  void servoStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  void tablesStatus(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, pnh_;
  std::string name_;  ///< for the log
  /// /diagnostics: the features' and commands' rates, the servo, the tables.
  NodeletDiagnostics diagnostics_{ nh_, pnh_ };
  diagnostic_updater::FrequencyStatus* features_in_ = nullptr;
  diagnostic_updater::FrequencyStatus* commands_out_ = nullptr;
  std::mutex mutex_;
  std::unique_ptr<control::ServoSession> session_;  ///< swapped under mutex_
  ServoState last_state_;            ///< the last servo_state published (phase IDLE before any)
  std::string last_features_reason_;  ///< the reason its features carried
  ExactStampPairing<ImageFeatures, PoseEstimate> pairing_;

  /// What reconfigure_ reports is what is in effect: a refused configuration is written back.
  ReconfigureInEffect<ServoControllerConfig> in_effect_{ name_ };
  std::unique_ptr<ReconfigureServer<ServoControllerConfig>> reconfigure_;
  ros::Publisher motion_pub_, twist_pub_, state_pub_, sample_pub_, reference_pub_;
  /// Publishes the command on camera_motion and, as geometry_msgs/TwistStamped, on camera_twist
  /// (in ~twist_frame).
  void publishCommand(const CameraIncrement& increment, const std_msgs::Header& header);
  /// ~twist_frame: the frame camera_twist is expressed in, e.g. the robot's tool frame; empty:
  /// the image's (camera) frame. Another frame is looked up in TF (tf_), rigidly on the camera.
  std::string twist_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber features_sub_, estimate_sub_;
  ros::ServiceServer start_srv_, stop_srv_, save_srv_;
  /// ~reload_tables, served on its own thread: reading the files never delays an image.
  std::unique_ptr<OffPathTriggerService> reload_srv_;
  std::size_t configure_generation_ = 0;  ///< dynamic_reconfigure calls so far
  /// ~image_age_from_stamp: the image's age is now - its stamp (false: every image is fresh).
  bool image_age_from_stamp_ = true;
  /// ~stale_timeout: wall time features may wait for their estimate, or a servo for features,
  /// before the input is stale [s]. Below ScaraSim's command_timeout, so that the lockstep hears
  /// of it first.
  double stale_after_ = 2.0;
  ros::WallTimer stale_timer_;
  /// When each features message still unpaired arrived, by stamp: without the lockstep (a real
  /// camera) the next features often come before the estimate of the last, so that some are
  /// always waiting, and the staleness is that of the oldest of them.
  std::map<ros::Time, ros::WallTime> features_arrival_;
  ros::WallTime last_features_;           ///< when the last features arrived
  /// Stamps answered as stale; their estimate, should it still come, pairs with nothing.
  std::set<ros::Time> stale_answered_;
  bool reported_stale_ = false;           ///< the staleness was logged (once per episode)
  bool reported_no_features_ = false;     ///< "no features" said on servo_state (once until features come)
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_CONTROLLER_H
