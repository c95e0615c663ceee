// Headless simulator speed: Bullet physics at 1 ms, control at 40 ms, one 640x480 frame per
// 160 ms visual sample, no ROS. Goal: >= 500 sim-seconds per wall-second (counter sim_s_per_s).
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "fuzzy_visual_servo/sim/polygon_rasterizer.h"
#include "fuzzy_visual_servo/sim/scara_simulator.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
const std::string kUrdf = std::string(FVS_SOURCE_DIR) + "/urdf/scara.urdf";
const std::string kScenario = std::string(FVS_SOURCE_DIR) + "/config/scenario_paper.yaml";

/// Camera servoing back and forth between L1 and T with linear moves, one image per sample.
void BM_RealTimeFactor(benchmark::State& state)
{
  const fvs::sim::Scenario scenario = fvs::sim::loadScenario(kScenario);
  fvs::sim::ScaraSimulator sim(scenario, kUrdf);
  const Eigen::Vector3d ends[2] = { scenario.points.target, scenario.points.learning_starts[0] };
  int leg = 0;
  sim.startLinearMove(ends[leg]);
  double simulated = 0.0;
  for (auto _ : state)
  {
    const double before = sim.time();
    const fvs::sim::VisualSample sample = sim.stepVisualSample();
    benchmark::DoNotOptimize(sample.image.data);
    simulated += sim.time() - before;
    if (sim.linearMove()->done)
      sim.startLinearMove(ends[leg ^= 1]);
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RealTimeFactor)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

/// Holding still: the floor set by the physics step and the frame.
void BM_RealTimeFactorAtRest(benchmark::State& state)
{
  fvs::sim::ScaraSimulator sim(fvs::sim::loadScenario(kScenario), kUrdf);
  double simulated = 0.0;
  for (auto _ : state)
  {
    const double before = sim.time();
    benchmark::DoNotOptimize(sim.stepVisualSample().image.data);
    simulated += sim.time() - before;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RealTimeFactorAtRest)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_PhysicsStep(benchmark::State& state)
{
  fvs::sim::ScaraSimulator sim(fvs::sim::loadScenario(kScenario), kUrdf);
  for (auto _ : state)
    sim.advance();
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

/// One frame of the square seen from T (about 121 px side), noise on.
void BM_RenderFrame(benchmark::State& state)
{
  fvs::sim::ScaraSimulator sim(fvs::sim::loadScenario(kScenario), kUrdf);
  sim.reset(sim.scenario().points.target, 0.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(sim.renderImage().data);
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMicrosecond);

/// Exact coverage of a slightly rotated 120 x 120 px square (goal: well under 0.1 ms).
void BM_PolygonCoverage120px(benchmark::State& state)
{
  cv::Mat image = cv::Mat::zeros(480, 640, CV_32FC1);
  const std::vector<Eigen::Vector2d> square{ { 260.3, 180.2 }, { 380.1, 182.7 }, { 378.4, 300.9 }, { 258.8, 299.1 } };
  for (auto _ : state)
  {
    fvs::sim::addConvexPolygonCoverage(square, 1.0f, image);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PolygonCoverage120px)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
