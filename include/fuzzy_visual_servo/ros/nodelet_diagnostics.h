#ifndef FUZZY_VISUAL_SERVO_ROS_NODELET_DIAGNOSTICS_H
#define FUZZY_VISUAL_SERVO_ROS_NODELET_DIAGNOSTICS_H

#include <functional>
#include <list>
#include <memory>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/io/provenance.h"

namespace fuzzy_visual_servo
{
/// [Hz] below which a nodelet's input or output rate warns (~diagnostic_min_rate of each).
constexpr double kDefaultDiagnosticMinRate = 1.0;

/// A nodelet's /diagnostics through diagnostic_updater, as robot_localization's and the drivers'
/// are: the rate of each input and output it names, and statuses of its own. Each status is named
/// "<nodelet>: <what>" with the nodelet's name as hardware id, and published once per
/// ~diagnostic_period (diagnostic_updater's parameter; 1 s of ROS time by default, so under
/// /use_sim_time at the simulator's pace, and nothing while the simulation is paused).
class NodeletDiagnostics
{
public:
  /// @param pnh the nodelet's private handle: its name, ~diagnostic_period and ~diagnostic_min_rate
  NodeletDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);

  /// The rate of a topic, reported in Hz: tick() the result at each message (thread-safe).
  /// Its status warns below ~diagnostic_min_rate [Hz] (default kDefaultDiagnosticMinRate; 0:
  /// never) and is an error when no message came between two updates. Add every rate and
  /// status before messages flow.
  diagnostic_updater::FrequencyStatus& addRate(const std::string& what);

  /// A status of the nodelet's own, filled at each update (on the nodelet's callback queue).
  void addStatus(const std::string& what, std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)> fill);

private:
  struct Rate
  {
    double min = 0.0, max = 0.0;
    std::unique_ptr<diagnostic_updater::FrequencyStatus> status;
  };
  std::string name_;
  double min_rate_;  ///< ~diagnostic_min_rate [Hz]
  diagnostic_updater::Updater updater_;
  std::list<Rate> rates_;  ///< a list: the statuses hold pointers to min and max
  ros::WallTimer timer_;
};

/// A table file in a status: "<what>" its path, "<what> made by" the tool, scenario and date of
/// its provenance block.
void addTableProvenance(diagnostic_updater::DiagnosticStatusWrapper& status, const std::string& what,
                        const std::string& path, const io::Provenance& provenance);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_NODELET_DIAGNOSTICS_H
