#include "fuzzy_visual_servo/estimation/sim_calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fuzzy_visual_servo/estimation/square_pnp.h"
#include "fuzzy_visual_servo/estimation/sweep_views.h"

namespace fuzzy_visual_servo
{
namespace estimation
{
EstimatorTables calibrateInSimulator(sim::ScaraSimulator& simulator, const CalibrationSettings& settings,
                                     const io::Provenance& provenance)
{
  const sim::Scenario& scenario = simulator.scenario();
  const Eigen::Vector3d centre = scenario.object.centre;
  const double object_yaw = scenario.object.yaw, object_pitch = scenario.object.pitch;
  const double target_distance = (scenario.points.target - centre).norm();
  features::FeatureExtractor extractor(settings.detector, simulator.intrinsics());
  extractor.setLens(lensOf(simulator.intrinsics(), simulator.lens()));
  const auto look = [&] { return extractor.extract(simulator.renderImage()); };
  const auto placeCamera = [&](double distance) {
    simulator.reset(centre + distance * frontNormal(object_yaw), object_yaw);
  };

  placeCamera(target_distance);
  io::RuleTable yaw = calibrateYawTable(
      [&](double beta) {
        simulator.setObjectOrientation(object_yaw + beta, object_pitch);
        return look();
      },
      settings.yaw, provenance);
  placeCamera(target_distance);
  io::RuleTable pitch = calibratePitchTable(
      [&](double alpha) {
        simulator.setObjectOrientation(object_yaw, object_pitch + alpha);
        return look();
      },
      settings.pitch, provenance);
  io::RuleTable range = calibrateRangeTable(
      [&](double distance) {
        placeCamera(distance);
        return look();
      },
      settings.range, provenance);
  simulator.reset(scenario.start.position, scenario.start.yaw);
  return EstimatorTables{ std::move(yaw), std::move(pitch), std::move(range) };
}

ErrorStatistics errorStatistics(std::vector<double> errors)
{
  ErrorStatistics s;
  if (errors.empty())
    return s;
  std::sort(errors.begin(), errors.end());
  const auto rank = [&](double q) { return errors[std::min(errors.size() - 1, std::size_t(std::ceil(q * errors.size())) - 1)]; };
  s.median = errors.size() % 2 ? errors[errors.size() / 2] :
                                 0.5 * (errors[errors.size() / 2 - 1] + errors[errors.size() / 2]);
  s.p95 = rank(0.95);
  s.max = errors.back();
  return s;
}

std::vector<ViewPose> accuracyGrid(double max_yaw, double near, double far, int steps, double max_pitch)
{
  steps = std::max(2, steps);
  const auto at = [steps](double lo, double hi, int i) { return lo + (hi - lo) * i / (steps - 1); };
  // Bearings across most of the horizontal field of view (+-23 deg) and heights across the
  // vertical one, so that the square stays whole in the image at the near distance.
  const double max_bearing = 15.0 * M_PI / 180.0;
  std::vector<ViewPose> grid;
  for (int y = 0; y < steps; ++y)
    for (int d = 0; d < steps; ++d)
      for (int b = 0; b < steps; ++b)
        for (double height : { -0.015, 0.0, 0.015 })
          grid.push_back(ViewPose{ at(near, far, d), at(-max_yaw, max_yaw, y), at(-max_bearing, max_bearing, b), height });
  if (max_pitch > 0.0)
    for (int p = 0; p < steps; ++p)
      for (int d = 0; d < steps; ++d)
        for (int b = 0; b < steps; ++b)
          for (double height : { -0.015, 0.0, 0.015 })
            grid.push_back(ViewPose{ at(near, far, d), 0.0, at(-max_bearing, max_bearing, b), height,
                                     at(-max_pitch, max_pitch, p) });
  return grid;
}

AccuracyReport measureAccuracy(sim::ScaraSimulator& simulator, const std::shared_ptr<const EstimatorTables>& tables,
                               const std::vector<ViewPose>& views, const features::QuadDetectorConfig& detector)
{
  const sim::Scenario& scenario = simulator.scenario();
  const CameraIntrinsics& k = simulator.intrinsics();
  // In the pixels of the camera the tables were calibrated with, as the pipeline measures them.
  if (!tables)
    throw std::invalid_argument("measureAccuracy: no tables");
  features::FeatureExtractor extractor(detector, k, calibratedCamera(tables->range, "the range table"));
  extractor.setLens(lensOf(k, simulator.lens()));
  EstimatorParameters parameters;
  const FuzzyPoseEstimator estimator(tables, parameters);
  parameters.perspective_size_correction = false;
  const FuzzyPoseEstimator paper_estimator(tables, parameters);

  std::vector<double> fuzzy_yaw, fuzzy_range, paper_range, pnp_yaw, pnp_range, fuzzy_pitch, pnp_pitch;
  for (const ViewPose& v : views)
  {
    // Camera heading 0 (robot +X); the square at `bearing` to the right, turned by `yaw`.
    const double range = v.distance / std::cos(v.bearing);
    const Eigen::Vector3d camera = scenario.object.centre - range * Eigen::Vector3d(std::cos(-v.bearing),
                                                                                     std::sin(-v.bearing), 0.0) -
                                   Eigen::Vector3d(0.0, 0.0, v.height);
    try
    {
      simulator.reset(camera, 0.0);
    }
    catch (const std::invalid_argument&)
    {
      continue;  // outside the arm's reach: not a view this robot can have
    }
    simulator.setObjectOrientation(v.yaw, scenario.object.pitch + v.pitch);
    const features::QuadFeatures f = extractor.extract(simulator.renderImage());
    if (!f.valid)
      continue;
    const Eigen::Isometry3d camera_to_object = simulator.cameraOpticalPose().inverse() * simulator.objectPose();
    const double true_yaw = relativeYaw(camera_to_object.linear());
    const double true_pitch = relativePitch(camera_to_object.linear());
    const double true_depth = camera_to_object.translation().z();

    const FuzzyEstimate e = estimator.estimate(f);
    if (!e.valid)
      continue;
    fuzzy_yaw.push_back(std::abs(e.beta - true_yaw) * 180.0 / M_PI);
    fuzzy_pitch.push_back(std::abs(e.alpha - true_pitch) * 180.0 / M_PI);
    fuzzy_range.push_back(100.0 * std::abs(e.z / true_depth - 1.0));
    paper_range.push_back(100.0 * std::abs(paper_estimator.estimate(f).z / true_depth - 1.0));

    const Eigen::Isometry3d pnp = squarePoseFromCorners(f, scenario.object.side);
    pnp_yaw.push_back(std::abs(relativeYaw(pnp.linear()) - true_yaw) * 180.0 / M_PI);
    pnp_pitch.push_back(std::abs(relativePitch(pnp.linear()) - true_pitch) * 180.0 / M_PI);
    pnp_range.push_back(100.0 * std::abs(pnp.translation().z() / true_depth - 1.0));
  }
  simulator.reset(scenario.start.position, scenario.start.yaw);
  AccuracyReport report;
  report.views = fuzzy_yaw.size();
  report.fuzzy_yaw_deg = errorStatistics(fuzzy_yaw);
  report.fuzzy_range_percent = errorStatistics(fuzzy_range);
  report.paper_range_percent = errorStatistics(paper_range);
  report.pnp_yaw_deg = errorStatistics(pnp_yaw);
  report.pnp_range_percent = errorStatistics(pnp_range);
  report.fuzzy_pitch_deg = errorStatistics(fuzzy_pitch);
  report.pnp_pitch_deg = errorStatistics(pnp_pitch);
  return report;
}

}  // namespace estimation
}  // namespace fuzzy_visual_servo
