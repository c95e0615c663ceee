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

TrackingMeasure::TrackingMeasure(double start_time, double duration, double recorded_after)
  : start_time_(start_time), duration_(duration), recorded_after_(recorded_after)
{
}

void TrackingMeasure::add(double time, const Eigen::Vector3d& camera, const Eigen::Vector3d& desired,
                          const Eigen::Matrix3d& camera_optical_rotation, bool features_valid)
{
  if (!features_valid)
    ++lost_;
  const double since_start = time - start_time_;
  if (since_start >= 0.5 * duration_ && since_start <= duration_)
  {
    const double e = (camera - desired).norm();
    sum_ += e;
    axes_ += (camera_optical_rotation.transpose() * (camera - desired)).cwiseAbs();
    max_ = std::max(max_, e);
    ++samples_;
  }
}

void TrackingMeasure::finish(TrackingResult* result) const
{
  result->lost_samples = lost_;
  result->steady_state_samples = samples_;
  result->steady_state_error_max = max_;
  if (samples_ > 0)
  {
    result->steady_state_error = sum_ / static_cast<double>(samples_);
    result->steady_state_error_axes = axes_ / static_cast<double>(samples_);
  }
}

void checkTrackingMotion(const ExperimentRig& rig, const TrackingOptions& options)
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
  const double duration = (options.object_end - options.object_start).norm() / options.speed;
  const double samples = (duration / period) + static_cast<double>(options.extra_samples);
  if (!(samples <= static_cast<double>(options.max_samples)))
    throw std::invalid_argument("tracking: the square's motion would take " + std::to_string(samples) +
                                " visual samples, more than the " + std::to_string(options.max_samples) +
                                " allowed (path too long or speed too low)");
}

void trackingStart(const ExperimentRig& rig, const TrackingOptions& options, TrackingResult* result)
{
  // The object's z axis, into the face, is robot +X turned by the yaw; T is Z_T in front.
  const Eigen::Vector3d into_face(std::cos(options.object_yaw), std::sin(options.object_yaw), 0.0);
  result->motion_duration = (options.object_end - options.object_start).norm() / options.speed;
  if (options.camera_start)
  {
    result->camera_start = *options.camera_start;
    const Eigen::Vector3d to_square = options.object_start - result->camera_start;
    result->camera_start_yaw = std::atan2(to_square.y(), to_square.x());
  }
  else
  {
    result->camera_start = options.object_start - rig.targetDistance() * into_face;
    result->camera_start_yaw = options.object_yaw;
  }
}

TrackingResult runTracking(ExperimentRig& rig, const learning::FmfnnSet& networks,
                           const learning::TrajectoryLibrary& library, control::ServoParameters parameters,
                           const TrackingOptions& options)
{
  checkTrackingMotion(rig, options);
  const double period = rig.scenario().timing.visual_period;
  TrackingResult result;
  trackingStart(rig, options, &result);
  parameters.track = true;
  ServoRunner runner(rig, networks, library, parameters);
  runner.begin(result.camera_start, result.camera_start_yaw, [&](sim::ScaraSimulator& sim) {
    sim.setObjectOrientation(options.object_yaw, 0.0);
    sim.setObjectMotion(options.object_start, options.object_end, options.speed);
  });
  TrackingMeasure measure(rig.simulator().time(), result.motion_duration,
                          static_cast<double>(options.extra_samples) * period);
  while (measure.running(rig.simulator().time()))
  {
    result.samples.push_back(runner.step());
    const ServoSample& s = result.samples.back();
    measure.add(s.time, s.camera.position, s.desired.position, s.camera_optical.linear(), s.features_valid);
  }
  measure.finish(&result);
  return result;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
