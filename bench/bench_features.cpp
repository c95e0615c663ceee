// Feature extraction at 640x480 mono8: the perception cost per visual sample (goal <= 0.15 ms).
#include <benchmark/benchmark.h>

#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "../test/core/render_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
void BM_ExtractFeatures640x480(benchmark::State& state)
{
  const fvs::CameraIntrinsics k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  fvs::test::SquarePose pose;
  pose.centre = Eigen::Vector3d(0.01, 0.005, double(state.range(0)) / 1000.0);
  pose.yaw = 0.1;
  fvs::test::RenderOptions options;
  options.noise_sigma = 2.0;
  const cv::Mat image = fvs::test::renderSquare(pose, k, options);
  const fvs::features::FeatureExtractor extractor(fvs::features::QuadDetectorConfig(), k);
  for (auto _ : state)
  {
    const fvs::features::QuadFeatures f = extractor.extract(image);
    benchmark::DoNotOptimize(f.f3);
    if (!f.valid)
      state.SkipWithError(f.reason.c_str());
  }
}
// Square at the target distance (~121 px side) and from the farthest start (~80 px).
BENCHMARK(BM_ExtractFeatures640x480)->Arg(247)->Arg(370)->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
