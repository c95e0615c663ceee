// Feature extraction at 640x480 mono8: the perception cost per visual sample (goal <= 0.15 ms).
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>

#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "../test/core/render_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
enum class Lens
{
  None,
  Corners,  ///< the four corners undistorted (image_geometry's rectifyPoint)
  Edges,    ///< the edge points undistorted, the edges fitted straight (fvs::Lens)
};

void run(benchmark::State& state, Lens lens, bool rescale)
{
  const fvs::CameraIntrinsics k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  fvs::test::SquarePose pose;
  pose.centre = Eigen::Vector3d(0.01, 0.005, double(state.range(0)) / 1000.0);
  pose.yaw = 0.1;
  fvs::test::RenderOptions options;
  options.noise_sigma = 2.0;
  const cv::Mat image = fvs::test::renderSquare(pose, k, options);
  // Issue 23: another camera measured in the tables' camera's pixels, and a lens whose four
  // corners are undistorted (cv::undistortPoints, what image_geometry's rectifyPoint runs).
  fvs::CameraIntrinsics reference = k;
  if (rescale)
    reference.fx = reference.fy = 600.0;
  fvs::features::FeatureExtractor extractor(fvs::features::QuadDetectorConfig(), k, reference);
  if (lens == Lens::Edges)
  {
    fvs::LensDistortion d;
    d.coefficients = { -0.3, 0.1, 0.001, -0.001, 0.0 };
    extractor.setLens(fvs::Lens(k, d, k));
  }
  if (lens == Lens::Corners)
  {
    const cv::Matx33d kk(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
    const std::vector<double> d = { -0.3, 0.1, 0.001, -0.001, 0.0 };
    extractor.setLens([kk, d](const fvs::features::QuadCorners& raw) {
      std::vector<cv::Point2d> in, out;
      for (const Eigen::Vector2d& c : raw)
        in.emplace_back(c.x(), c.y());
      cv::undistortPoints(in, out, kk, d, cv::noArray(), kk);
      fvs::features::QuadCorners corners = raw;
      for (std::size_t i = 0; i < 4; ++i)
        corners[i] = Eigen::Vector2d(out[i].x, out[i].y);
      return corners;
    });
  }
  for (auto _ : state)
  {
    const fvs::features::QuadFeatures f = extractor.extract(image);
    benchmark::DoNotOptimize(f.f3);
    if (!f.valid)
      state.SkipWithError(f.reason.c_str());
  }
}
void BM_ExtractFeatures640x480(benchmark::State& state)
{
  run(state, Lens::None, false);
}
void BM_ExtractFeaturesRescaled640x480(benchmark::State& state)
{
  run(state, Lens::None, true);
}
void BM_ExtractFeaturesUndistortedCorners640x480(benchmark::State& state)
{
  run(state, Lens::Corners, true);
}
void BM_ExtractFeaturesUndistortedEdges640x480(benchmark::State& state)
{
  run(state, Lens::Edges, true);
}
// Square at the target distance (~121 px side) and from the farthest start (~80 px).
BENCHMARK(BM_ExtractFeatures640x480)->Arg(247)->Arg(370)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExtractFeaturesRescaled640x480)->Arg(247)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExtractFeaturesUndistortedCorners640x480)->Arg(247)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExtractFeaturesUndistortedEdges640x480)->Arg(247)->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
