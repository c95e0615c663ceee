#ifndef FUZZY_VISUAL_SERVO_ROS_COMMAND_INPUT_H
#define FUZZY_VISUAL_SERVO_ROS_COMMAND_INPUT_H

#include <functional>
#include <memory>
#include <string>

#include <ros/ros.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "fuzzy_visual_servo/common/camera_increment.h"

namespace fuzzy_visual_servo
{
/// A robot driver's command input, as the simulator takes it (~command_interface):
/// fuzzy_visual_servo/CameraMotion increments on camera_motion, or the standard velocity command
/// geometry_msgs/TwistStamped on camera_twist, held over one visual period. A twist in a frame
/// other than the camera's (the tool frame a driver moves) is read back to the camera through
/// TF; one whose frame TF cannot give is logged and commands the robot to hold still.
class CommandInput
{
public:
  /// One command in the camera frame, with the header of the message (its stamp: the image it answers).
  using Callback = std::function<void(const CameraIncrement&, const std_msgs::Header&)>;

  /// @param visual_period [s] that a twist is held over
  /// @throws std::invalid_argument naming ~command_interface when it is neither camera_motion nor camera_twist
  CommandInput(ros::NodeHandle& nh, const ros::NodeHandle& pnh, double visual_period, const std::string& camera_frame,
               Callback callback);

  /// How many publishers the input has (the lockstep waits only for a connected controller).
  std::uint32_t publishers() const { return sub_.getNumPublishers(); }

private:
  std::string name_;  ///< for the log
  ros::Subscriber sub_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_COMMAND_INPUT_H
