#ifndef FUZZY_VISUAL_SERVO_ROS_SIM_STATE_PUBLISHER_H
#define FUZZY_VISUAL_SERVO_ROS_SIM_STATE_PUBLISHER_H

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "fuzzy_visual_servo/sim/scara_simulator.h"

namespace fuzzy_visual_servo
{
/// The simulated world's state on ROS at every control period, as a robot's driver and a motion
/// capture would give it: /clock; joint_states (the SCARA, for robot_state_publisher) or the TF
/// world -> camera_link (the free camera, which has no joints); the TF world -> object; the
/// ground truth ground_truth/camera_pose (the optical frame) and ground_truth/object_pose in
/// world. Static TF world -> base_link and, on the free camera, camera_link ->
/// camera_optical_frame (the URDF's camera_optical_joint), sent once at construction, and the
/// latched rig_description (the scenario's robot, square and camera: what a recording was made
/// on, which retrain checks against the tables').
class SimStatePublisher
{
public:
  /// @param nh where the topics go (ground truth with deep queues: a recorder or a slow
  ///        subscriber must not miss the truth of an image)
  SimStatePublisher(ros::NodeHandle& nh, const sim::ScaraSimulator& sim);

  /// The simulator's state now, stamped `stamp`.
  void publish(const ros::Time& stamp);

private:
  const sim::ScaraSimulator& sim_;
  ros::Publisher clock_pub_, joint_pub_, camera_truth_pub_, object_truth_pub_, rig_pub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_SIM_STATE_PUBLISHER_H
