// The control law per visual sample, with the shipped tables, on a simulator image taken in D->T:
// ServoController::update alone (goal <= 20 us), and features + fuzzy estimate + control on the
// 640x480 frame (goal <= 0.2 ms).
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <benchmark/benchmark.h>

#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
const std::string kSource = FVS_SOURCE_DIR;
const std::string kRules = kSource + "/config/rules/";

/// The rig with the shipped tables, the camera 4 cm before T and 1 cm aside, turned a little:
/// a view of the D->T phase.
struct ControlSetup
{
  ControlSetup()
    : rig(fvs::sim::loadScenario(kSource + "/config/scenario_paper.yaml"), kSource + "/urdf/scara.urdf",
          fvs::estimation::loadEstimatorTables({ kRules + "yaw.yaml", kRules + "pitch.yaml", kRules + "range.yaml" }))
    , networks(fvs::learning::loadFmfnnSet(kRules + "fmfnn.yaml").set)
  {
    const fvs::learning::TrajectoryLibrary library = fvs::learning::loadTrajectoryLibrary(kRules + "trajectories.yaml").library;
    f3_at_d = library.fullSpeedF3AtD();
    rig.placeCamera(rig.scenario().points.target + Eigen::Vector3d(-0.04, 0.01, 0.0), -0.05);
    image = rig.simulator().renderImage();
  }

  fvs::control::ServoController controller() const
  {
    fvs::control::ServoController c(networks, rig.tables().range, rig.servoParameters(f3_at_d));
    c.start();
    return c;
  }

  fvs::experiments::ExperimentRig rig;
  fvs::learning::FmfnnSet networks;
  double f3_at_d = 0.0;
  cv::Mat image;
};

void BM_ControlStep(benchmark::State& state)
{
  const ControlSetup setup;
  const fvs::features::QuadFeatures f = setup.rig.extractor().extract(setup.image);
  const fvs::estimation::FuzzyEstimate e = setup.rig.estimator().estimate(f);
  if (!f.valid || !e.valid)
  {
    state.SkipWithError("the square is not seen in the benchmark view");
    return;
  }
  fvs::control::ServoController controller = setup.controller();
  for (auto _ : state)
  {
    const fvs::control::ServoCommand c = controller.update(f, e);
    benchmark::DoNotOptimize(c.increment.translation.data());
  }
  if (controller.phase() != fvs::control::ServoPhase::DToT)
    state.SkipWithError("the benchmark view is not in D->T");
}
BENCHMARK(BM_ControlStep)->Unit(benchmark::kMicrosecond);

void BM_FeaturesEstimateControl640x480(benchmark::State& state)
{
  const ControlSetup setup;
  fvs::control::ServoController controller = setup.controller();
  for (auto _ : state)
  {
    const fvs::features::QuadFeatures f = setup.rig.extractor().extract(setup.image);
    const fvs::estimation::FuzzyEstimate e = setup.rig.estimator().estimate(f);
    const fvs::control::ServoCommand c = controller.update(f, e);
    benchmark::DoNotOptimize(c.increment.translation.data());
  }
  if (controller.phase() != fvs::control::ServoPhase::DToT)
    state.SkipWithError("the benchmark view is not in D->T");
}
BENCHMARK(BM_FeaturesEstimateControl640x480)->Unit(benchmark::kMicrosecond);

/// The same with the square's region tracked from frame to frame (features::FeatureTracker, the
/// default of the FeatureExtractor nodelet and of the headless rig): after the first image only a
/// window around the last corners is searched. Every iteration sees the same frame, so every
/// one after the first is a tracked one.
void BM_TrackedFeaturesEstimateControl640x480(benchmark::State& state)
{
  const ControlSetup setup;
  fvs::features::FeatureTracker tracker(fvs::features::QuadDetectorConfig(), setup.rig.extractor().intrinsics());
  fvs::control::ServoController controller = setup.controller();
  for (auto _ : state)
  {
    const fvs::features::QuadFeatures f = tracker.extract(setup.image);
    const fvs::estimation::FuzzyEstimate e = setup.rig.estimator().estimate(f);
    const fvs::control::ServoCommand c = controller.update(f, e);
    benchmark::DoNotOptimize(c.increment.translation.data());
  }
  if (controller.phase() != fvs::control::ServoPhase::DToT)
    state.SkipWithError("the benchmark view is not in D->T");
  if (tracker.counts().full_frame != 1)
    state.SkipWithError("the tracker lost the square in the benchmark view");
}
BENCHMARK(BM_TrackedFeaturesEstimateControl640x480)->Unit(benchmark::kMicrosecond);

// The floor and a peer, in the same run, so that the per-frame cost travels between machines as
// a ratio (README: features + estimate + control / frame copy, and / the naive pipeline).

/// The floor: one copy of the 640x480 frame, the least any per-frame processing does.
void BM_FrameCopy640x480(benchmark::State& state)
{
  const ControlSetup setup;
  for (auto _ : state)
  {
    cv::Mat copy = setup.image.clone();
    benchmark::DoNotOptimize(copy.data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FrameCopy640x480)->Unit(benchmark::kMicrosecond);

/// The peer: the textbook full-frame OpenCV pipeline for the same corners, Otsu threshold,
/// findContours, approxPolyDP of the largest contour, cornerSubPix of its four corners.
void BM_NaiveFullFrame640x480(benchmark::State& state)
{
  const ControlSetup setup;
  cv::Mat binary;
  std::vector<std::vector<cv::Point>> contours;
  for (auto _ : state)
  {
    cv::threshold(setup.image, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    std::size_t largest = 0;
    for (std::size_t i = 1; i < contours.size(); ++i)
      if (cv::contourArea(contours[i]) > cv::contourArea(contours[largest]))
        largest = i;
    std::vector<cv::Point> quad;
    if (!contours.empty())
      cv::approxPolyDP(contours[largest], quad, 0.02 * cv::arcLength(contours[largest], true), true);
    if (quad.size() != 4)
    {
      state.SkipWithError("the naive pipeline found no quadrangle");
      return;
    }
    std::vector<cv::Point2f> corners(quad.begin(), quad.end());
    cv::cornerSubPix(setup.image, corners, cv::Size(4, 4), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
    benchmark::DoNotOptimize(corners.data());
  }
}
BENCHMARK(BM_NaiveFullFrame640x480)->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
