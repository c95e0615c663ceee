#include "fuzzy_visual_servo/experiments/comparison.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "../experiments/report_support.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
using namespace report_support;

namespace
{
constexpr double kDegree = 180.0 / M_PI;

double median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double wrapAngle(double a)
{
  return std::atan2(std::sin(a), std::cos(a));
}

/// The square's corners in the camera's optical frame now, in the features' corner order [m].
std::array<Eigen::Vector3d, 4> trueCorners(const ExperimentRig& rig)
{
  const Eigen::Isometry3d camera_to_object =
      rig.simulator().cameraOpticalPose().inverse() * rig.simulator().objectPose();
  std::array<Eigen::Vector3d, 4> corners = estimation::squareCorners(rig.scenario().object.side);
  for (Eigen::Vector3d& c : corners)
    c = camera_to_object * c;
  return corners;
}

/// Teaching by showing: the camera at rest at T, the corners of `images` images averaged (one
/// image's noise would bias every baseline's goal: PBVS's by some 0.3 deg of yaw), and the
/// features and estimate of the mean corners.
std::pair<features::QuadFeatures, estimation::FuzzyEstimate> viewFromTarget(ExperimentRig& rig, std::size_t images)
{
  const sim::CameraPose t = rig.desiredCameraPose();
  rig.placeCamera(t);
  features::QuadCorners mean = { Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                 Eigen::Vector2d::Zero() };
  for (std::size_t i = 0; i < std::max<std::size_t>(images, 1); ++i)
  {
    const Observation o = rig.observe();
    if (!o.features.valid)
      throw std::invalid_argument("the view from T " + describePose(t) +
                                  " shows no square to teach the baselines: " + o.features.reason);
    for (std::size_t k = 0; k < 4; ++k)
      mean[k] += o.features.corners[k] / static_cast<double>(std::max<std::size_t>(images, 1));
  }
  const features::QuadFeatures f = features::computeImageFeatures(mean, rig.extractor().intrinsics());
  return { f, rig.estimator().estimate(f) };
}

ComparedSample fromServoSample(const ServoSample& s)
{
  ComparedSample c;
  c.index = s.index;
  c.time = s.time;
  c.features_valid = s.features_valid;
  c.camera = s.camera;
  c.error = s.positionError();
  c.command = s.command;
  c.compute_us = c.control_law_us = s.compute_us;
  return c;
}

/// The largest of the yaw, pitch and roll errors of the camera [rad].
double angleError(const sim::CameraPose& camera, const sim::CameraPose& desired)
{
  return std::max({ std::abs(wrapAngle(camera.yaw - desired.yaw)), std::abs(camera.pitch - desired.pitch),
                    std::abs(wrapAngle(camera.roll - desired.roll)) });
}

ComparisonRun runFuzzy(ExperimentRig& rig, const ComparedController& controller, const sim::CameraPose& start,
                       const learning::FmfnnSet& networks, const learning::TrajectoryLibrary& library,
                       const ComparisonOptions& options)
{
  ServoRunner runner(rig, networks, library, *controller.fuzzy);
  ServoRunOptions run_options;
  run_options.max_samples = options.max_samples;
  run_options.library = &library;
  const ServoRun servo = recordServo(runner, start, run_options);
  ComparisonRun run;
  for (const ServoSample& s : servo.samples)
    run.samples.push_back(fromServoSample(s));
  const ServoSample& last = servo.samples.back();
  run.target = last.desired.position;
  run.final_yaw_error = wrapAngle(last.camera.yaw - last.desired.yaw);
  run.final_angle_error = angleError(last.camera, last.desired);
  run.saturated_commands = servo.saturated_commands;
  // What the servo reports at the end: an arrival it took back is not one.
  run.reported_arrival = last.status.phase == control::ServoPhase::Arrived;
  return run;
}

ComparisonRun runBaseline(ExperimentRig& rig, baselines::VispBaseline& controller, const sim::CameraPose& start,
                          const ComparisonOptions& options)
{
  rig.placeCamera(start);
  ComparisonRun run;
  const sim::CameraPose desired = rig.desiredCameraPose();
  run.target = desired.position;
  std::size_t within = 0;
  for (std::size_t i = 1; i <= options.max_samples && within < options.settle_samples; ++i)
  {
    const Observation o = rig.observe();
    ComparedSample s;
    s.index = i;
    s.time = rig.simulator().time();
    s.camera = rig.simulator().cameraPose();
    s.error = (s.camera.position - desired.position).norm();
    s.features_valid = o.delivered && o.features.valid;
    if (i == 1 && !s.features_valid && !rig.faults().settings().any())
      throw std::invalid_argument("start " + describePose(start) + ": the target is not detected in the first image");
    if (o.delivered)
    {
      s.command = controller.update(o.features, o.estimate, trueCorners(rig));
      s.compute_us = controller.lastUpdateMicros();
      s.control_law_us = controller.lastControlLawMicros();
      rig.simulator().command(s.command);
    }
    within = s.error <= options.arrival_tolerance ? within + 1 : 0;
    run.samples.push_back(s);
  }
  run.final_yaw_error = wrapAngle(run.samples.back().camera.yaw - desired.yaw);
  run.final_angle_error = angleError(run.samples.back().camera, desired);
  run.saturated_commands = rig.simulator().commandStatistics().saturated;
  run.reported_arrival = within >= options.settle_samples;
  return run;
}
}  // namespace

ComparedController comparedController(const std::string& name, const control::ServoParameters& paper,
                                      const control::ServoParameters& predictive)
{
  ComparedController c;
  c.name = name;
  if (name == "fuzzy-paper")
    c.fuzzy = paper;
  else if (name == "fuzzy-predictive")
    c.fuzzy = predictive;
  else
  {
    const std::vector<std::string> known = baselines::BaselineSpec::names();
    if (std::find(known.begin(), known.end(), name) == known.end())
    {
      std::string list = "fuzzy-predictive, fuzzy-paper";
      for (const std::string& k : known)
        list += ", " + k;
      throw std::invalid_argument("unknown controller '" + name + "' (known: " + list + ")");
    }
    c.baseline = baselines::BaselineSpec::parse(name);
  }
  return c;
}

void judgeRun(ComparisonRun& run, const ComparisonOptions& options)
{
  if (run.samples.empty())
    throw std::invalid_argument("judgeRun: a run without samples");
  const auto last_out = std::find_if(run.samples.rbegin(), run.samples.rend(), [&](const ComparedSample& s) {
    return !(s.error <= options.arrival_tolerance);
  });
  run.arrived = last_out != run.samples.rbegin();
  run.samples_to_arrive = !run.arrived ? 0 : last_out == run.samples.rend() ? run.samples.front().index
                                                                             : last_out->index + 1;
  run.final_error = run.samples.back().error;
  double length = 0.0;
  Eigen::Vector3d previous = run.start;
  run.max_deviation = 0.0;
  std::vector<double> compute, law;
  for (const ComparedSample& s : run.samples)
  {
    length += (s.camera.position - previous).norm();
    previous = s.camera.position;
    run.max_deviation = std::max(run.max_deviation, distanceToSegment(s.camera.position, run.start, run.target));
    if (run.robot == sim::RobotKind::Scara)
      run.largest_unactuated_rotation = std::max(
          { run.largest_unactuated_rotation, std::abs(s.command.rotation.x()), std::abs(s.command.rotation.z()) });
    if (s.compute_us > 0.0)
    {
      compute.push_back(s.compute_us);
      law.push_back(s.control_law_us);
    }
  }
  const double straight = (run.target - run.start).norm();
  run.path_ratio = straight > 0.0 ? length / straight : 0.0;
  run.compute_us_median = median(compute);
  run.control_law_us_median = median(law);
}

TaughtControllers::TaughtControllers(ExperimentRig& rig, std::vector<ComparedController> controllers,
                                     const learning::FmfnnSet& networks, const learning::TrajectoryLibrary& library,
                                     const ComparisonOptions& options)
  : rig_(rig), controllers_(std::move(controllers)), networks_(networks), library_(library), options_(options)
{
  // The baselines are taught once, from T: what the camera sees there is their desired image.
  taught_.resize(controllers_.size());
  for (std::size_t c = 0; c < controllers_.size(); ++c)
  {
    if (!controllers_[c].baseline)
      continue;
    taught_[c] = std::make_unique<baselines::VispBaseline>(*controllers_[c].baseline, options.gains,
                                                           rig.scenario().robot.kind == sim::RobotKind::Scara
                                                               ? baselines::RobotAxes::scara()
                                                               : baselines::RobotAxes::all(),
                                                           rig.scenario().object.side,
                                                           rig.scenario().timing.visual_period);
    const auto [features, estimate] = viewFromTarget(rig, options.teaching_images);
    taught_[c]->teach(features, estimate, trueCorners(rig));
  }
}

TaughtControllers::~TaughtControllers() = default;

ComparisonRun TaughtControllers::run(std::size_t c, const sim::CameraPose& start)
{
  ComparisonRun run = controllers_.at(c).fuzzy ? runFuzzy(rig_, controllers_[c], start, networks_, library_, options_)
                                               : runBaseline(rig_, *taught_[c], start, options_);
  run.controller = controllers_[c].name;
  run.start = start.position;
  run.start_yaw = start.yaw;
  run.start_pitch = start.pitch;
  run.start_roll = start.roll;
  run.robot = rig_.scenario().robot.kind;
  judgeRun(run, options_);
  return run;
}

TrackingResult TaughtControllers::track(std::size_t c, const TrackingOptions& options)
{
  const ComparedController& controller = controllers_.at(c);
  if (controller.fuzzy)
    return runTracking(rig_, networks_, library_, *controller.fuzzy, options);
  checkTrackingMotion(rig_, options);
  TrackingResult result;
  trackingStart(rig_, options, &result);
  rig_.placeCamera(result.camera_start, result.camera_start_yaw, [&](sim::ScaraSimulator& sim) {
    sim.setObjectOrientation(options.object_yaw, 0.0);
    sim.setObjectMotion(options.object_start, options.object_end, options.speed);
  });
  TrackingMeasure measure(rig_.simulator().time(), result.motion_duration,
                          static_cast<double>(options.extra_samples) * rig_.scenario().timing.visual_period);
  while (measure.running(rig_.simulator().time()))
  {
    const Observation o = rig_.observe();
    if (o.delivered)
      rig_.simulator().command(taught_[c]->update(o.features, o.estimate, trueCorners(rig_)));
    measure.add(rig_.simulator().time(), rig_.simulator().cameraPose().position, rig_.desiredCameraPose().position,
                rig_.simulator().cameraOpticalPose().linear(), o.delivered && o.features.valid);
  }
  measure.finish(&result);
  return result;
}

std::vector<ComparisonRun> runComparison(ExperimentRig& rig, const std::vector<ComparedController>& controllers,
                                         const std::vector<sim::CameraPose>& starts,
                                         const learning::FmfnnSet& networks, const learning::TrajectoryLibrary& library,
                                         const ComparisonOptions& options)
{
  TaughtControllers taught(rig, controllers, networks, library, options);
  std::vector<ComparisonRun> runs;
  for (const sim::CameraPose& start : starts)
    for (std::size_t c = 0; c < taught.size(); ++c)
      runs.push_back(taught.run(c, start));
  return runs;
}

std::string comparisonSummaryJson(const std::vector<ComparisonRun>& runs, const std::vector<std::string>& series_files,
                                  const ComparisonOptions& options, const RunSettings& settings)
{
  YAML::Emitter out;
  configureForJson(out);
  out << YAML::BeginMap;
  settingsBlock(out, "compare", settings);
  number(out, "arrival_tolerance_mm", options.arrival_tolerance * kMillimetre);
  key(out, "gains") << YAML::BeginMap;
  number(out, "ibvs", options.gains.ibvs);
  number(out, "pbvs", options.gains.pbvs);
  number(out, "adaptive_at_zero", options.gains.adaptive_at_zero);
  number(out, "adaptive_at_infinity", options.gains.adaptive_at_infinity);
  number(out, "adaptive_slope", options.gains.adaptive_slope);
  out << YAML::EndMap;
  key(out, "runs") << YAML::BeginSeq;
  for (std::size_t i = 0; i < runs.size(); ++i)
  {
    const ComparisonRun& r = runs[i];
    out << YAML::BeginMap;
    key(out, "controller");
    text(out, r.controller);
    key(out, "start");
    if (r.start_pitch != 0.0 || r.start_roll != 0.0)
      io::emitDoubles(out, { r.start.x(), r.start.y(), r.start.z(), r.start_yaw, r.start_pitch, r.start_roll });
    else
      io::emitDoubles(out, { r.start.x(), r.start.y(), r.start.z(), r.start_yaw });
    vector3(out, "target", r.target);
    key(out, "arrived") << r.arrived;
    optionalCount(out, "samples_to_arrive", r.samples_to_arrive);
    number(out, "final_error_mm", r.final_error * kMillimetre);
    number(out, "final_yaw_error_deg", r.final_yaw_error * kDegree);
    number(out, "final_angle_error_deg", r.final_angle_error * kDegree);
    number(out, "max_deviation_mm", r.max_deviation * kMillimetre);
    number(out, "path_ratio", r.path_ratio);
    number(out, "compute_us_per_iteration", r.compute_us_median);
    number(out, "control_law_us_per_iteration", r.control_law_us_median);
    count(out, "saturated_commands", r.saturated_commands);
    number(out, "largest_unactuated_rotation", r.largest_unactuated_rotation);
    if (i < series_files.size())
    {
      key(out, "series");
      text(out, series_files[i]);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return io::emittedText(out);
}

std::string comparisonMarkdown(const std::vector<ComparisonRun>& runs, const ComparisonOptions& options)
{
  std::ostringstream out;
  out << "| start [cm] | controller | samples to arrive (" << fixed(options.arrival_tolerance * kMillimetre, 1)
      << " mm) | final error [mm] | final angle error [°] | max deviation from start–T [mm] | path ratio | "
         "controller update [µs] | of it vpServo::computeControlLaw [µs] |\n";
  out << "|---|---|---|---|---|---|---|---|---|\n";
  for (const ComparisonRun& r : runs)
    out << "| (" << fixed(r.start.x() * 100, 2) << ", " << fixed(r.start.y() * 100, 2) << ", "
        << fixed(r.start.z() * 100, 2) << ") | " << r.controller << " | "
        << (r.arrived ? std::to_string(r.samples_to_arrive) : std::string("not arrived")) << " | "
        << fixed(r.final_error * kMillimetre, 3) << " | " << fixed(r.final_angle_error * kDegree, 3) << " | "
        << fixed(r.max_deviation * kMillimetre, 2) << " | "
        << fixed(r.path_ratio, 3) << " | " << fixed(r.compute_us_median, 1) << " | "
        << (r.controller.rfind("fuzzy", 0) == 0 ? std::string("–") : fixed(r.control_law_us_median, 1)) << " |\n";
  return out.str();
}

std::string formatComparisonCsv(const ComparisonRun& run)
{
  std::string csv = "sample,time,features_valid,x,y,z,yaw,error_mm,dx1,dx2,dx3,dx4,dx5,dx6\n";
  for (const ComparedSample& s : run.samples)
  {
    csv += std::to_string(s.index) + "," + cell(s.time) + "," + (s.features_valid ? "1" : "0") + "," +
           cell(s.camera.position.x()) + "," + cell(s.camera.position.y()) + "," + cell(s.camera.position.z()) + "," +
           cell(s.camera.yaw) + "," + cell(s.error * kMillimetre);
    for (int a = 0; a < 3; ++a)
      csv += "," + cell(s.command.translation(a));
    for (int a = 0; a < 3; ++a)
      csv += "," + cell(s.command.rotation(a));
    csv += "\n";
  }
  return csv;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
