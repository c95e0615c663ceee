#ifndef FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_MARKERS_H
#define FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_MARKERS_H

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <sensor_msgs/CameraInfo.h>
#include <visualization_msgs/Marker.h>

#include "fuzzy_visual_servo/ros/nodelet_diagnostics.h"
#include "fuzzy_visual_servo/ServoState.h"

namespace fuzzy_visual_servo
{
/// What a person looks at in rviz while the servo runs (or a bag plays): servo_markers with the
/// target T, the point D, the desired line D->T, the camera's path so far, the square's face and
/// the phase; labels of the simulator's object and of the FuzzyEstimator's TF frame
/// object_estimate; and the camera's view frustum (its image's corners at frustum_depth along
/// the rays camera_info gives), which for the free camera, a body without a robot model, is
/// what shows it in rviz. Needs only servo_state, camera_info and TF, so it works from a bag too.
/// Parameters: config/servo_markers.yaml.
class RosServoMarkers
{
public:
  RosServoMarkers(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void stateCb(const ServoState& state);
  visualization_msgs::Marker marker(const std::string& ns, int type, const std::string& frame,
                                    const ros::Time& stamp) const;
  void publish(const ServoState& state);

  ros::NodeHandle nh_, pnh_;
  std::string name_;  ///< for the log
  /// /diagnostics: the servo_state rate, and whether the camera is in TF.
  NodeletDiagnostics diagnostics_{ nh_, pnh_ };
  diagnostic_updater::FrequencyStatus* states_in_ = nullptr;
  std::atomic<bool> camera_in_tf_now_{ false };  ///< at the last servo_state
  std::string world_frame_, object_frame_, camera_frame_;
  double target_distance_ = 0.247, object_side_ = 0.04;
  std::size_t max_path_points_ = 4000;
  double frustum_depth_ = 0.05;  ///< [m], 0: no frustum
  /// The image corners' rays of the first camera_info that is a camera (imageCornerRays()).
  std::optional<std::array<Eigen::Vector3d, 4>> frustum_rays_;
  ros::Subscriber info_sub_;
  tf2_ros::Buffer buffer_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  ros::Publisher markers_pub_;
  ros::Subscriber state_sub_;
  std::vector<Eigen::Vector3d> path_;
  std::optional<Eigen::Vector3d> d_;
  std::uint8_t last_phase_ = ServoState::IDLE;
  /// Whether world -> camera has been in TF yet: until then (the robot's transforms still on
  /// their way at start-up) a missing chain is waited for quietly, afterwards it is warned of.
  bool camera_in_tf_ = false;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_ROS_SERVO_MARKERS_H
