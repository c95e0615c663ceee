#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "fuzzy_visual_servo/fuzzy/takagi_sugeno_table.h"

namespace
{
using fuzzy_visual_servo::fuzzy::TakagiSugenoTable;

// 11 rules as in the paper's experiment (Fig. 8), centres denser near the set point.
TakagiSugenoTable elevenRuleTable()
{
  std::vector<double> centres;
  std::vector<double> outputs;
  for (int i = -5; i <= 5; ++i)
  {
    centres.push_back(0.02 * i * std::abs(i));
    outputs.push_back(0.1 * i);
  }
  return TakagiSugenoTable(centres, outputs);
}

std::vector<double> inputsAround(const TakagiSugenoTable& table)
{
  std::mt19937 rng(7);
  const double span = table.centres().back() - table.centres().front();
  std::uniform_real_distribution<double> around(table.centres().front() - 0.1 * span,
                                                table.centres().back() + 0.1 * span);
  std::vector<double> x(4096);
  for (double& value : x)
    value = around(rng);
  return x;
}

void evaluateElevenRules(benchmark::State& state)
{
  const TakagiSugenoTable table = elevenRuleTable();
  const std::vector<double> x = inputsAround(table);
  std::size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(table.evaluate(x[i]));
    i = (i + 1) & (x.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(evaluateElevenRules);

void membershipsElevenRules(benchmark::State& state)
{
  const TakagiSugenoTable table = elevenRuleTable();
  const std::vector<double> x = inputsAround(table);
  std::size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(table.memberships(x[i]));
    i = (i + 1) & (x.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(membershipsElevenRules);

}  // namespace

BENCHMARK_MAIN();
