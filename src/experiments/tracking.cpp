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
  o.camera_start = scenario.tracking.camera_start;
  return o;
}

TrackingResult runTracking(ExperimentRig& rig, const learning::FmfnnSet& networks,
                           const learning::TrajectoryLibrary& library, control::ServoParameters parameters,
                           const TrackingOptions& options)
{
  if (!(options.speed > 0.0) || !std::isfinite(options.speed))
    throw std::invalid_argument("tracking: speed: must be positive and finite");
  if (!options.object_start.allFinite() || !options.object_end.allFinite() || !std::isfinite(options.object_yaw) ||
      (options.camera_start && !options.camera_start->allFinite()))
    throw std::invalid_argument("tracking: object start, end and yaw and the camera start must be finite");
  if (!((options.object_end - options.object_start).norm() > 1e-6))
    throw std::invalid_argument("tracking: the square's start and end are the same point: there is no motion to track");
  // What the robot can follow: its largest translation per visual sample.
  const double fastest = rig.scenario().motion.max_translation_per_sample / rig.scenario().timing.visual_period;
  if (options.speed > fastest)
    throw std::invalid_argument("tracking: speed " + std::to_string(options.speed) + " m/s is more than the robot's " +
                                std::to_string(fastest) + " m/s (motion.max_translation_per_sample per visual period)");
  const double period = rig.scenario().timing.visual_period;
  TrackingResult result;
  result.motion_duration = (options.object_end - options.object_start).norm() / options.speed;
  const double samples = (result.motion_duration / period) + static_cast<double>(options.extra_samples);
  if (!(samples <= static_cast<double>(options.max_samples)))
    throw std::invalid_argument("tracking: the square's motion would take " + std::to_string(samples) +
                                " visual samples, more than the " + std::to_string(options.max_samples) +
                                " allowed (path too long or speed too low)");
  parameters.track = true;
  ServoRunner runner(rig, networks, library, parameters);
  // The object's z axis, into the face, is robot +X turned by the yaw; T is Z_T in front.
  const Eigen::Vector3d into_face(std::cos(options.object_yaw), std::sin(options.object_yaw), 0.0);
  if (options.camera_start)
  {
    result.camera_start = *options.camera_start;
    const Eigen::Vector3d to_square = options.object_start - result.camera_start;
    result.camera_start_yaw = std::atan2(to_square.y(), to_square.x());
  }
  else
  {
    result.camera_start = options.object_start - rig.targetDistance() * into_face;
    result.camera_start_yaw = options.object_yaw;
  }
  runner.begin(result.camera_start, result.camera_start_yaw, [&](sim::ScaraSimulator& sim) {
    sim.setObjectOrientation(options.object_yaw, 0.0);
    sim.setObjectMotion(options.object_start, options.object_end, options.speed);
  });
  const double start_time = rig.simulator().time();
  const double end_time = start_time + result.motion_duration + static_cast<double>(options.extra_samples) * period;

  double sum = 0.0;
  Eigen::Vector3d axes = Eigen::Vector3d::Zero();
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
      axes += (s.camera_optical.linear().transpose() * (s.camera.position - s.desired.position)).cwiseAbs();
      result.steady_state_error_max = std::max(result.steady_state_error_max, e);
      ++result.steady_state_samples;
    }
  }
  if (result.steady_state_samples > 0)
  {
    result.steady_state_error = sum / static_cast<double>(result.steady_state_samples);
    result.steady_state_error_axes = axes / static_cast<double>(result.steady_state_samples);
  }
  return result;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
