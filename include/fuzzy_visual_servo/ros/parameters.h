#ifndef FUZZY_VISUAL_SERVO_ROS_PARAMETERS_H
#define FUZZY_VISUAL_SERVO_ROS_PARAMETERS_H

#include <cstddef>
#include <stdexcept>
#include <string>

#include <ros/node_handle.h>

/// Reading the parameter server with errors that name the parameter, for the Ros* classes.
namespace fuzzy_visual_servo
{
namespace ros_parameters
{
/// A path parameter that must be set.
/// @throws std::runtime_error "<resolved name>: parameter not set (path of a table file)".
inline std::string requiredPath(const ros::NodeHandle& nh, const std::string& name)
{
  std::string path;
  if (!nh.getParam(name, path) || path.empty())
    throw std::runtime_error(nh.resolveName(name) + ": parameter not set (path of a table file)");
  return path;
}

/// A string parameter turned into a value by parse(text), fallback_text when unset.
/// @throws std::invalid_argument "<resolved name>: <parse's message>".
template <class Parse>
auto parsed(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback_text, Parse parse)
{
  const std::string text = nh.param(name, fallback_text);
  try
  {
    return parse(text);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument(nh.resolveName(name) + ": " + e.what());
  }
}

/// An integer parameter >= 0, fallback when unset.
/// @throws std::invalid_argument naming the parameter for a negative value.
inline std::size_t count(const ros::NodeHandle& nh, const std::string& name, std::size_t fallback)
{
  const int value = nh.param(name, static_cast<int>(fallback));
  if (value < 0)
    throw std::invalid_argument(nh.resolveName(name) + ": " + std::to_string(value) + " is negative, a count is >= 0");
  return static_cast<std::size_t>(value);
}

}  // namespace ros_parameters
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_PARAMETERS_H
