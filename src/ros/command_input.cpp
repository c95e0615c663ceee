#include "fuzzy_visual_servo/ros/command_input.h"

#include <optional>
#include <stdexcept>
#include <utility>

#include <geometry_msgs/TwistStamped.h>

#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/twist_frames.h"
#include "fuzzy_visual_servo/CameraMotion.h"

namespace fuzzy_visual_servo
{
CommandInput::CommandInput(ros::NodeHandle& nh, const ros::NodeHandle& pnh, double visual_period,
                           const std::string& camera_frame, Callback callback)
  : name_(pnh.getNamespace())
{
  const std::string interface = pnh.param<std::string>("command_interface", "camera_motion");
  if (interface == "camera_motion")
  {
    sub_ = nh.subscribe<CameraMotion>("camera_motion", 10, [callback](const CameraMotion::ConstPtr& m) {
      callback(fromMsg(*m), m->header);
    });
    return;
  }
  if (interface != "camera_twist")
    throw std::invalid_argument(pnh.resolveName("command_interface") + ": '" + interface +
                                "' is neither camera_motion nor camera_twist");
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  sub_ = nh.subscribe<geometry_msgs::TwistStamped>(
      "camera_twist", 10, [this, visual_period, camera_frame, callback](const geometry_msgs::TwistStamped::ConstPtr& m) {
        const CameraIncrement twist = fromTwistMsg(*m, visual_period);
        const std::string& frame = m->header.frame_id.empty() ? camera_frame : m->header.frame_id;
        std::string why;
        const std::optional<CameraIncrement> in_camera = incrementInFrame(*tf_buffer_, twist, frame, camera_frame, &why);
        if (!in_camera)
          ROS_ERROR_THROTTLE_NAMED(5.0, name_, "camera_twist in %s: %s; the robot holds still", frame.c_str(),
                                   why.c_str());
        callback(in_camera ? *in_camera : CameraIncrement(), m->header);
      });
}

}  // namespace fuzzy_visual_servo
