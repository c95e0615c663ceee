#include "fuzzy_visual_servo/experiments/experiment_rig.h"

#include <cmath>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace experiments
{
std::vector<sim::CameraPose> testStarts(const sim::Scenario& scenario)
{
  std::vector<sim::CameraPose> starts;
  for (std::size_t i = 0; i < scenario.points.test_starts.size(); ++i)
  {
    sim::CameraPose start;
    start.position = scenario.points.test_starts[i];
    if (i < scenario.points.test_start_angles.size())
    {
      start.yaw = scenario.points.test_start_angles[i].x();
      start.pitch = scenario.points.test_start_angles[i].y();
      start.roll = scenario.points.test_start_angles[i].z();
    }
    starts.push_back(start);
  }
  return starts;
}

std::string describePose(const Eigen::Vector3d& position, double yaw)
{
  return sim::describePose(sim::CameraPose::heading(position, yaw));
}

ExperimentRig::ExperimentRig(const sim::Scenario& scenario, const std::string& urdf_path,
                             std::shared_ptr<const estimation::EstimatorTables> tables,
                             const features::QuadDetectorConfig& detector)
  : live_(scenario, urdf_path)
  , tracker_(detector, live_.simulator().intrinsics(), true,
             tables ? std::optional<CameraIntrinsics>(estimation::calibratedCamera(tables->range, "the range table"))
                    : std::nullopt)
  , estimator_(std::move(tables), estimation::EstimatorParameters())
{
  // A lens that is no pinhole: the corners found are undistorted before Eq. (1), as the
  // FeatureExtractor nodelet does with camera_info's D.
  tracker_.setLens(lensOf(simulator().intrinsics(), simulator().lens()));
}

learning::RecordingRig ExperimentRig::recordingRig() const
{
  learning::RecordingRig rig;
  rig.robot = sim::toString(scenario().robot.kind);
  rig.object_side = scenario().object.side;
  rig.camera = extractor().intrinsics();
  return rig;
}

double ExperimentRig::targetDistance() const
{
  return (scenario().points.target - scenario().object.centre).norm();
}

sim::CameraPose ExperimentRig::desiredCameraPose() const
{
  const Eigen::Isometry3d object = simulator().objectPose();
  // The object's z axis points into the face; the viewer stands on the other side.
  const Eigen::Vector3d into_face = object.linear().col(2);
  if (simulator().robotKind() == sim::RobotKind::FreeCamera)
    return sim::CameraPose::facing(object, targetDistance(), simulator().cameraPose().yaw);
  sim::CameraPose pose;
  pose.position = object.translation() - targetDistance() * into_face;
  pose.yaw = std::atan2(into_face.y(), into_face.x());
  return pose;
}

void ExperimentRig::placeCamera(const Eigen::Vector3d& position, double yaw,
                                const std::function<void(sim::ScaraSimulator&)>& arrange_scene)
{
  placeCamera(sim::CameraPose::heading(position, yaw), arrange_scene);
}

void ExperimentRig::placeCamera(const sim::CameraPose& pose,
                                const std::function<void(sim::ScaraSimulator&)>& arrange_scene)
{
  const std::string start = "start " + describePose(pose);
  if (!pose.allFinite())
    throw StartRefused(StartRefused::Reason::NotFinite, start + ": not a finite pose");
  if (simulator().robotKind() == sim::RobotKind::Scara && (pose.pitch != 0.0 || pose.roll != 0.0))
    throw StartRefused(StartRefused::Reason::Unactuated,
                       start + ": the SCARA's line of sight stays horizontal (pitch and roll must be 0; "
                               "robot.kind free_camera has all six)");
  try
  {
    live_.reset(pose);  // the faults restarted too
  }
  catch (const std::invalid_argument&)
  {
    throw StartRefused(StartRefused::Reason::OutOfReach, start + ": outside the workspace (out of reach of the robot)");
  }
  tracker_.reset();  // a new view: the first image is searched whole
  if (arrange_scene)
    arrange_scene(simulator());
  const CameraIntrinsics& k = simulator().intrinsics();
  for (const Eigen::Vector3d& corner : simulator().objectCornersInCamera())
  {
    Eigen::Vector2d pixel;
    // One pixel of margin: the detector refuses a square that touches the border.
    if (!k.project(corner, &pixel) || pixel.x() < 1.0 || pixel.y() < 1.0 || pixel.x() > k.width - 2.0 ||
        pixel.y() > k.height - 2.0)
      throw StartRefused(StartRefused::Reason::NotInView,
                         start + ": the target is not in view (the square is not wholly inside the image)");
  }
}

Observation ExperimentRig::observe()
{
  Observation o;
  sim::Exposure exposure = live_.stepToExposure();
  o.sample.time = exposure.time;
  o.sample.camera = exposure.camera;
  std::optional<sim::VisualSample>& delivered = exposure.delivered;
  if (!delivered)
  {
    o.delivered = false;
    return o;
  }
  o.sample = std::move(*delivered);
  o.features = tracker_.extract(o.sample.image, o.sample.time);
  o.estimate = estimator_.estimate(o.features);
  return o;
}

control::ServoParameters ExperimentRig::servoParameters(double f3_at_d) const
{
  const sim::Scenario& s = scenario();
  control::ServoParameters p;
  p.approach_step = s.motion.max_translation_per_sample;
  p.max_translation = s.motion.max_translation_per_sample;
  p.max_rotation = s.motion.max_rotation_per_sample;
  p.f3_at_d = f3_at_d;
  p.target_distance = targetDistance();
  p.lag_pole = s.motion.lag_pole;
  p.command_delay_samples = s.timing.command_delay_samples;
  p.pitch_and_roll_actuated = s.robot.kind == sim::RobotKind::FreeCamera;
  p.sample_period = s.timing.visual_period;
  p.predictive_trials = predictive_trials_;
  return plant_model_ ? control::withPlantModel(p, *plant_model_) : p;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
