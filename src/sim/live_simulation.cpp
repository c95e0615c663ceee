#include "fuzzy_visual_servo/sim/live_simulation.h"

#include <cmath>
#include <utility>

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr std::int64_t kNanoseconds = 1000000000;
}  // namespace

LiveSimulation::LiveSimulation(const Scenario& scenario, const std::string& urdf_path) : simulator_(scenario, urdf_path)
{
  faults_.setVisualPeriod(scenario.timing.visual_period);
}

Exposure LiveSimulation::expose()
{
  simulator_.setObjectHidden(faults_.occludesNext());
  VisualSample exposure;
  exposure.image = simulator_.renderImage();
  simulator_.setObjectHidden(false);
  exposure.time = simulator_.time();
  exposure.camera = simulator_.cameraPose();
  Exposure e;
  e.time = exposure.time;
  e.camera = exposure.camera;
  e.delivered = faults_.deliver(std::move(exposure));
  return e;
}

LiveSimulation::Step LiveSimulation::step()
{
  Step s;
  const bool visual = simulator_.stepControlPeriod();
  s.time = simulator_.time();
  s.clock = last_clock_ = clockAt(s.time);
  if (visual)
    s.image = expose();
  return s;
}

Exposure LiveSimulation::stepToExposure()
{
  simulator_.stepToVisualSample();  // whole control periods, as step() takes them
  last_clock_ = clockAt(simulator_.time());
  return expose();
}

std::int64_t LiveSimulation::reset(const CameraPose& start)
{
  simulator_.reset(start);
  faults_.reset();
  // The first whole second at least one second after the last clock reading.
  const std::int64_t last_second = last_clock_ / kNanoseconds + (last_clock_ % kNanoseconds > 0 ? 1 : 0);
  epoch_ = (last_second + 1) * kNanoseconds;
  return epoch_;
}

std::int64_t LiveSimulation::clockAt(double t) const
{
  // As ros::Duration(t) rounds seconds to whole seconds and nanoseconds, added to the epoch.
  const double seconds = std::floor(t);
  const std::int64_t nanoseconds = static_cast<std::int64_t>(std::round((t - seconds) * 1e9));
  return epoch_ + static_cast<std::int64_t>(seconds) * kNanoseconds + nanoseconds;
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
