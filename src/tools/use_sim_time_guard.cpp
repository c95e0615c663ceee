// use_sim_time_guard: puts the master's /use_sim_time back as a launch file found it, when that
// launch ends (issue 24: sim.launch left it true on a master it did not start, so the next launch
// warned "no clock published" and waited for a clock nobody sent).
//
// A launch file that sets /use_sim_time starts this node with ~before, the value the master had
// when roslaunch read the file (launch/use_sim_time.launch reads it with a command parameter,
// before roslaunch sets its own): true or false, or "unset". On SIGINT or SIGTERM, as roslaunch
// sends at its end, the node sets /use_sim_time to that value, or deletes it, and exits 0.
#include <atomic>
#include <csignal>
#include <iostream>
#include <string>

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "tool_support.h"

namespace
{
std::atomic<bool> g_stop{ false };

void requestStop(int)
{
  g_stop = true;
}

/// What the master had: its value, or nothing. Throws for a ~before that is neither.
std::optional<bool> valueBefore(const ros::NodeHandle& pnh)
{
  XmlRpc::XmlRpcValue before;
  if (!pnh.getParam("before", before))
    throw std::invalid_argument(pnh.resolveName("before") + " is not set (true, false or unset)");
  if (before.getType() == XmlRpc::XmlRpcValue::TypeBoolean)
    return bool(before);
  if (before.getType() == XmlRpc::XmlRpcValue::TypeString)
  {
    std::string text = before;
    text.erase(text.find_last_not_of(" \n\r\t") + 1);
    if (text == "true" || text == "false")
      return text == "true";
    if (text == "unset")
      return std::nullopt;
  }
  throw std::invalid_argument(pnh.resolveName("before") + " is '" + before.toXml() +
                              "', neither true, false nor unset");
}
}  // namespace

int main(int argc, char** argv)
{
  const char* const usage =
      "usage: use_sim_time_guard [name:=value ...]\n"
      "A ROS node (launch/use_sim_time.launch starts it beside a /use_sim_time it sets): on SIGINT or\n"
      "SIGTERM, the end of the launch, sets /use_sim_time back to ~before (true or false), or deletes it\n"
      "(~before unset), and exits 0.\n";
  return fuzzy_visual_servo::tools::runNode(
      argc, argv, "use_sim_time_guard", usage,
      [] {
        std::signal(SIGINT, requestStop);
        std::signal(SIGTERM, requestStop);
        ros::NodeHandle pnh("~");
        const std::optional<bool> before = valueBefore(pnh);
        // Wall time: with /use_sim_time true and the simulator gone, ROS time would stand still.
        while (!g_stop && ros::ok())
          ros::WallDuration(0.05).sleep();
        // A master gone before this node (a roscore stopped first) has nothing to put back, and
        // ros::param would wait for it.
        if (!ros::master::check())
        {
          std::cerr << "use_sim_time_guard: the master is gone; nothing to put back\n";
          return 0;
        }
        if (before)
          ros::param::set("/use_sim_time", *before);
        else
          ros::param::del("/use_sim_time");
        ROS_INFO("/use_sim_time put back as the launch found it: %s", before ? (*before ? "true" : "false") : "unset");
        return 0;
      },
      ros::init_options::NoSigintHandler);
}
