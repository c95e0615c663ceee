#ifndef FUZZY_VISUAL_SERVO_ROS_TWIST_FRAMES_H
#define FUZZY_VISUAL_SERVO_ROS_TWIST_FRAMES_H

// The camera's command as a twist in another frame through TF (issue 24, item 2): the
// ServoController expresses it in ~twist_frame (a robot's tool frame, which its driver moves),
// ScaraSim takes a twist in whatever frame its header names back to the camera.
#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>

#include "fuzzy_visual_servo/common/camera_increment.h"

namespace fuzzy_visual_servo
{
/// The latest pose of `source` in `target` from TF, or nothing, with why in *why.
inline std::optional<Eigen::Isometry3d> latestPose(const tf2_ros::Buffer& tf, const std::string& target,
                                                   const std::string& source, std::string* why)
{
  try
  {
    return tf2::transformToEigen(tf.lookupTransform(target, source, ros::Time()));
  }
  catch (const tf2::TransformException& e)
  {
    *why = "no TF " + target + " -> " + source + ": " + e.what();
    return std::nullopt;
  }
}

/// `increment`, a command of the frame `from`, as the same motion commanded in `to` (the camera
/// and a frame rigidly on it), or nothing when TF does not link them.
inline std::optional<CameraIncrement> incrementInFrame(const tf2_ros::Buffer& tf, const CameraIncrement& increment,
                                                       const std::string& from, const std::string& to,
                                                       std::string* why)
{
  if (from == to)
    return increment;
  const std::optional<Eigen::Isometry3d> from_in_to = latestPose(tf, to, from, why);
  if (!from_in_to)
    return std::nullopt;
  return expressedIn(increment, *from_in_to);
}

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_TWIST_FRAMES_H
