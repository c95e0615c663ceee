#include "fuzzy_visual_servo/ros/rig_description.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"

namespace fuzzy_visual_servo
{
RigDescription rigDescription(const sim::Scenario& scenario, const std_msgs::Header& header)
{
  RigDescription msg;
  msg.header = header;
  // The file name only, as tables' provenance.scenario records it: a bag is the same wherever it was made.
  msg.scenario = std::filesystem::path(scenario.source).filename().string();
  msg.robot = sim::toString(scenario.robot.kind);
  msg.object_side = scenario.object.side;
  const CameraIntrinsics k = scenario.camera.intrinsics();
  msg.fx = k.fx;
  msg.fy = k.fy;
  msg.cx = k.cx;
  msg.cy = k.cy;
  msg.width = static_cast<std::uint32_t>(k.width);
  msg.height = static_cast<std::uint32_t>(k.height);
  return msg;
}

void checkRigDescription(const RigDescription& msg, const std::string& where)
{
  if (msg.robot != "scara" && msg.robot != "free_camera")
    throw std::invalid_argument(where + ": robot: '" + msg.robot + "' is neither scara nor free_camera");
  if (!(std::isfinite(msg.object_side) && msg.object_side > 0.0))
    throw std::invalid_argument(where + ": object_side: " + std::to_string(msg.object_side) + " is not a side > 0 [m]");
  CameraIntrinsics k;
  k.fx = msg.fx;
  k.fy = msg.fy;
  k.cx = msg.cx;
  k.cy = msg.cy;
  k.width = msg.width > 1000000u ? 0 : static_cast<int>(msg.width);
  k.height = msg.height > 1000000u ? 0 : static_cast<int>(msg.height);
  checkIntrinsics(k, where);
}

}  // namespace fuzzy_visual_servo
