#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace
{
using namespace fuzzy_visual_servo::learning;

constexpr double kF3AtD = 11224.0;   // [px²], the synthetic approach of the tests
constexpr double kF3AtT = 14732.0;   // [px²]
constexpr double kStepAtD = 0.0108;  // [m]

// Decelerating approach from D to T, 8 samples, as recorded from a linear move.
DesiredTrajectory approachTrajectory()
{
  DesiredTrajectory trajectory;
  trajectory.delta_f3_at_d = 823.0;
  trajectory.f3_at_d = kF3AtD;
  trajectory.f3_at_t = kF3AtT;
  trajectory.f3 = { 11224.0, 12131.0, 13017.0, 13769.0, 14310.0, 14591.0, 14695.0, 14732.0 };
  return trajectory;
}

// Four classes of 11 rules each, as after learning the paper's L_1 .. L_4.
FmfnnSet fourClassSet()
{
  std::vector<double> keys;
  std::vector<Fmfnn> networks;
  for (int i = 1; i <= 4; ++i)
  {
    keys.push_back(200.0 * i);
    networks.push_back(Fmfnn::initial(kF3AtD, kF3AtT, kStepAtD * i / 4.0, FmfnnLayout{}));
  }
  return FmfnnSet(keys, networks);
}

void fmfnnSetStep(benchmark::State& state)
{
  const FmfnnSet set = fourClassSet();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> area(0.9 * kF3AtD, 1.05 * kF3AtT);
  std::uniform_real_distribution<double> delta(100.0, 900.0);
  std::vector<double> f3(4096);
  std::vector<double> delta_f3(4096);
  for (std::size_t i = 0; i < f3.size(); ++i)
  {
    f3[i] = area(rng);
    delta_f3[i] = delta(rng);
  }
  std::size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(set.step(f3[i], delta_f3[i]));
    i = (i + 1) & (f3.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(fmfnnSetStep);

// Areas a closed loop might measure: the reference with some error.
std::vector<double> measuredAreas(const DesiredTrajectory& trajectory, std::size_t trials, std::size_t length)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> error(-200.0, 200.0);
  std::vector<double> areas;
  for (std::size_t trial = 0; trial < trials; ++trial)
    for (std::size_t t = 0; t < length; ++t)
      areas.push_back(trajectory.reference(t) + (t == 0 ? 0.0 : error(rng)));
  return areas;
}

void learningUpdate(benchmark::State& state)
{
  const DesiredTrajectory trajectory = approachTrajectory();
  LearningParameters parameters;
  parameters.rule = state.range(0) == 0 ? LearningRule::PaperSign : LearningRule::MembershipWeighted;
  parameters.credit_delay = static_cast<std::size_t>(state.range(1));
  FmfnnTrainer trainer(Fmfnn::initial(kF3AtD, kF3AtT, kStepAtD, FmfnnLayout{}), trajectory, 0, 0.16, parameters);
  const std::size_t length = 16;
  const std::vector<double> areas = measuredAreas(trajectory, 256, length);
  std::size_t i = 0;
  for (auto _ : state)
  {
    // One trial is 16 samples; the trial boundary is part of the cost of online learning.
    if (i % length == 0)
      trainer.beginTrial();
    benchmark::DoNotOptimize(trainer.step(areas[i]));
    i = (i + 1) % areas.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(learningUpdate)->Args({ 0, 1 })->Args({ 1, 2 })->ArgNames({ "membership_weighted", "credit_delay" });

void openLoopReplay(benchmark::State& state)
{
  const DesiredTrajectory trajectory = approachTrajectory();
  const Fmfnn initial = Fmfnn::initial(kF3AtD, kF3AtT, kStepAtD, FmfnnLayout{});
  const LearningParameters parameters;
  // 30 trials of 13 samples, the recording of one class as a bag would hold it.
  const std::size_t length = 13;
  const std::vector<double> areas = measuredAreas(trajectory, 30, length);
  FmfnnTrainer recorder(initial, trajectory, 0, 0.16, parameters);
  std::vector<TrajectorySample> records;
  for (std::size_t i = 0; i < areas.size(); ++i)
  {
    if (i % length == 0)
      recorder.beginTrial();
    records.push_back(recorder.step(areas[i]));
  }
  for (auto _ : state)
  {
    FmfnnTrainer replayed(initial, trajectory, 0, 0.16, parameters);
    for (const TrajectorySample& record : records)
      benchmark::DoNotOptimize(replayed.replay(record));
    benchmark::DoNotOptimize(replayed.network().weights().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(records.size()));
}
BENCHMARK(openLoopReplay);

}  // namespace

BENCHMARK_MAIN();
