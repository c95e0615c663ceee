#ifndef FUZZY_VISUAL_SERVO_SRC_EXPERIMENTS_BENCHMARK_SUPPORT_H
#define FUZZY_VISUAL_SERVO_SRC_EXPERIMENTS_BENCHMARK_SUPPORT_H

// What `experiment benchmark` and `experiment plants` share in their summaries and tables
// (benchmark.cpp, plant_grid.cpp). Private to the baselines library.
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/experiments/benchmark.h"
#include "../experiments/report_support.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
namespace report_support
{
/// A benchmark's statistics as summary.json fields (`experiment benchmark`, `experiment plants`).
inline void statisticsBlock(YAML::Emitter& out, const BenchmarkStatistics& s)
{
  count(out, "starts", s.starts);
  count(out, "successes", s.successes);
  number(out, "success_rate", s.success_rate);
  number(out, "wilson_low", s.wilson.low);
  number(out, "wilson_high", s.wilson.high);
  count(out, "false_arrivals", s.false_arrivals);
  number(out, "samples_median", s.samples_median);
  number(out, "samples_p90", s.samples_p90);
  number(out, "samples_max", s.samples_max);
  number(out, "final_error_median_mm", s.final_error_median * kMillimetre);
  number(out, "final_error_max_mm", s.final_error_max * kMillimetre);
  number(out, "overshoot_max_mm", s.overshoot_max * kMillimetre);
}

/// One controller's map in a summary.json, opened: `controller` and its statistics over every
/// start; the caller adds what else it has and closes it.
inline void beginControllerBlock(YAML::Emitter& out, const ControllerBenchmark& c)
{
  out << YAML::BeginMap;
  key(out, "controller");
  text(out, c.controller);
  statisticsBlock(out, c.all);
}

/// The start of a seeded run's summary.json: a JSON map with `experiment`, `settings` and `seed`.
inline void beginSeededSummary(YAML::Emitter& out, const char* experiment, const RunSettings& settings,
                               std::uint64_t seed)
{
  configureForJson(out);
  out << YAML::BeginMap;
  settingsBlock(out, experiment, settings);
  key(out, "seed") << static_cast<unsigned long long>(seed);
}

/// A fraction as a percentage with one decimal.
inline std::string percent(double fraction)
{
  return fixed(100.0 * fraction, 1);
}

}  // namespace report_support
}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_EXPERIMENTS_BENCHMARK_SUPPORT_H
