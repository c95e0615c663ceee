#include "fuzzy_visual_servo/experiments/tracking.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace experiments
{
TrackingOptions TrackingOptions::fromScenario(const sim::Scenario& scenario)
{
  TrackingOptions o;
  o.object_start = scenario.tracking.object_start;
  o.object_end = scenario.tracking.object_end;
  o.speed = scenario.tracking.object_speed;
  o.object_yaw = scenario.tracking.object_yaw;
  return o;
}

TrackingResult runTracking(ExperimentRig& rig, const learning::FmfnnSet& networks,
                           control::ServoParameters parameters, const TrackingOptions& options)
{
  if (!(options.speed > 0.0) || !std::isfinite(options.speed))
    throw std::invalid_argument("tracking: speed: must be positive and finite");
  if (!options.object_start.allFinite() || !options.object_end.allFinite() || !std::isfinite(options.object_yaw))
    throw std::invalid_argument("tracking: object start, end and yaw must be finite");
  parameters.track = true;
  parameters.predict_target_motion = options.predict_target;
  ServoRunner runner(rig, networks, parameters);
  const double period = rig.scenario().timing.visual_period;
  // The object's z axis, into the face, is robot +X turned by the yaw; T is Z_T in front.
  const Eigen::Vector3d into_face(std::cos(options.object_yaw), std::sin(options.object_yaw), 0.0);
  TrackingResult result;
  result.camera_start = options.object_start - rig.targetDistance() * into_face;
  result.camera_start_yaw = options.object_yaw;
  result.motion_duration = (options.object_end - options.object_start).norm() / options.speed;
  runner.begin(result.camera_start, result.camera_start_yaw, [&](sim::ScaraSimulator& sim) {
    sim.setObjectOrientation(options.object_yaw, 0.0);
    sim.setObjectMotion(options.object_start, options.object_end, options.speed);
  });
  const double start_time = rig.simulator().time();
  const double end_time = start_time + result.motion_duration + static_cast<double>(options.extra_samples) * period;

  double sum = 0.0;
  while (rig.simulator().time() < end_time)
  {
    result.samples.push_back(runner.step());
    const ServoSample& s = result.samples.back();
    if (!s.features_valid)
      ++result.lost_samples;
    const double since_start = s.time - start_time;
    if (since_start >= 0.5 * result.motion_duration && since_start <= result.motion_duration)
    {
      const double e = s.positionError();
      sum += e;
      result.steady_state_error_max = std::max(result.steady_state_error_max, e);
      ++result.steady_state_samples;
    }
  }
  if (result.steady_state_samples > 0)
    result.steady_state_error = sum / static_cast<double>(result.steady_state_samples);
  return result;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
