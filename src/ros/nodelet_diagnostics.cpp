#include "fuzzy_visual_servo/ros/nodelet_diagnostics.h"

#include <limits>
#include <utility>

namespace fuzzy_visual_servo
{
NodeletDiagnostics::NodeletDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh)
  : name_(pnh.getNamespace())
  , min_rate_(pnh.param("diagnostic_min_rate", kDefaultDiagnosticMinRate))
  , updater_(nh, pnh, pnh.getNamespace())
{
  updater_.setHardwareID(name_);
  // update() publishes only once per ~diagnostic_period of ROS time; asking often in wall time
  // follows a simulation that runs faster than the wall clock.
  timer_ = nh.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) { updater_.update(); });
}

diagnostic_updater::FrequencyStatus& NodeletDiagnostics::addRate(const std::string& what)
{
  rates_.emplace_back();
  Rate& r = rates_.back();
  r.min = min_rate_;
  r.max = std::numeric_limits<double>::infinity();
  r.status = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&r.min, &r.max, 0.1, 5), what);
  updater_.add(*r.status);
  return *r.status;
}

void NodeletDiagnostics::addStatus(const std::string& what,
                                   std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)> fill)
{
  updater_.add(what, std::move(fill));
}

void addTableProvenance(diagnostic_updater::DiagnosticStatusWrapper& status, const std::string& what,
                        const std::string& path, const io::Provenance& provenance)
{
  status.add(what, path);
  status.add(what + " made by", provenance.tool + " on " + provenance.scenario + ", " + provenance.date);
}

}  // namespace fuzzy_visual_servo
