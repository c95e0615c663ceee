#include "fuzzy_visual_servo/experiments/plant_grid.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "benchmark_support.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
using namespace report_support;

std::vector<Plant> plantGrid(const Plant& base, const std::vector<double>& visual_periods,
                             const std::vector<int>& command_delays, const std::vector<double>& lag_poles)
{
  if (visual_periods.empty() || command_delays.empty() || lag_poles.empty())
    throw std::invalid_argument("plantGrid: every list (periods, delays, lag poles) needs at least one value");
  std::vector<Plant> grid;
  for (double period : visual_periods)
    for (int delay : command_delays)
      for (double pole : lag_poles)
      {
        Plant p = base;
        p.visual_period = period;
        p.command_delay_samples = delay;
        p.lag_pole = pole;
        p.rotation_lag_pole = pole;
        const double scale = period / base.visual_period;
        p.max_translation = base.max_translation * scale;
        p.max_rotation = base.max_rotation * scale;
        const std::string problem = findPlantProblem(p);
        if (!problem.empty())
          throw std::invalid_argument("plantGrid: " + plantName(p) + ": " + problem);
        grid.push_back(p);
      }
  return grid;
}

std::string plantName(const Plant& plant)
{
  char name[96];
  std::snprintf(name, sizeof name, "T%g_d%d_a%g", plant.visual_period, plant.command_delay_samples, plant.lag_pole);
  return name;
}

std::string plantScenarioYaml(const std::string& base_scenario, const Plant& plant)
{
  YAML::Emitter out;
  out << YAML::Comment("`experiment plants`: the scenario " + base_scenario + " on the plant " + plantName(plant) +
                       " (" + describePlant(plant) + ")");
  out << YAML::BeginMap;
  out << YAML::Key << "extends" << YAML::Value << base_scenario;
  out << YAML::Key << "timing" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "visual_period" << YAML::Value;
  io::emitDouble(out, plant.visual_period);
  out << YAML::Key << "command_delay_samples" << YAML::Value << plant.command_delay_samples;
  out << YAML::EndMap;
  out << YAML::Key << "motion" << YAML::Value << YAML::BeginMap;
  const std::pair<const char*, double> fields[] = { { "lag_pole", plant.lag_pole },
                                                    { "rotation_lag_pole", plant.rotation_lag_pole },
                                                    { "max_translation_per_sample", plant.max_translation },
                                                    { "max_rotation_per_sample", plant.max_rotation } };
  for (const auto& [name, value] : fields)
  {
    out << YAML::Key << name << YAML::Value;
    io::emitDouble(out, value);
  }
  out << YAML::EndMap << YAML::EndMap;
  return io::emittedText(out);
}

namespace
{
std::string trialsCell(std::size_t trials)
{
  return trials > 0 ? std::to_string(trials) : "never";
}

/// "29/30 [83, 99] · 22/28 · 0.3": successes, the Wilson interval in %, median / p90 samples, the
/// largest overshoot [mm].
std::string controllerCell(const BenchmarkStatistics& s)
{
  return std::to_string(s.successes) + "/" + std::to_string(s.starts) + " [" + percent(s.wilson.low) + ", " +
         percent(s.wilson.high) + "] · " + fixed(s.samples_median, 0) + "/" + fixed(s.samples_p90, 0) + " · " +
         fixed(s.overshoot_max * kMillimetre, 1);
}
}  // namespace

std::string plantGridMarkdown(const std::vector<PlantGridRow>& rows, std::size_t starts, std::uint64_t seed)
{
  std::ostringstream s;
  s << "Each plant trained by `experiment train` with its defaults (the plant identified, Eq. (11)'s d and eta from "
       "it), then "
    << starts << " seeded random starts (seed " << seed
    << ") per controller. A controller's cell: successes/starts [95 % Wilson, %] · median/p90 samples to within "
       "0.5 mm for good · largest overshoot past T [mm]. Frozen RMS: the worst class's F3 error after the last "
       "trial, % of F3^T.\n\n";
  std::vector<std::string> names;
  for (const PlantGridRow& r : rows)
    for (const ControllerBenchmark& c : r.controllers)
      if (std::find(names.begin(), names.end(), c.controller) == names.end())
        names.push_back(c.controller);
  s << "| T [s] | delay | lag [1/s] | identified delay, lag | d, eta [m/px²] | trials to converge | frozen RMS [%] |";
  for (const std::string& n : names)
    s << " " << n << " |";
  s << "\n|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < names.size(); ++i)
    s << "---|";
  s << "\n";
  for (const PlantGridRow& r : rows)
  {
    s << "| " << fixed(r.plant.visual_period, 2) << " | " << r.plant.command_delay_samples << " | "
      << io::formatDouble(r.plant.lag_pole) << " | ";
    if (r.identified.transitions == 0)
    {
      s << "– | – | – | – |";
      for (std::size_t i = 0; i < names.size(); ++i)
        s << (i == 0 ? " " + r.failure : std::string(" –")) << " |";
      s << "\n";
      continue;
    }
    char eta[32];
    std::snprintf(eta, sizeof eta, "%.3g", r.learning.eta);
    s << r.identified.command_delay_samples << ", " << fixed(r.identified.lag_pole, 2) << " | " << r.learning.credit_delay
      << ", " << eta << " | " << trialsCell(r.trials_to_converge) << " | " << fixed(r.worst_final_rms_percent, 2)
      << " |";
    for (const std::string& n : names)
    {
      const auto c = std::find_if(r.controllers.begin(), r.controllers.end(),
                                  [&](const ControllerBenchmark& b) { return b.controller == n; });
      s << " " << (c != r.controllers.end() ? controllerCell(c->all) : (r.failure.empty() ? "–" : r.failure)) << " |";
    }
    s << "\n";
  }
  return s.str();
}

std::string plantGridSummaryJson(const std::vector<PlantGridRow>& rows, std::size_t starts, std::uint64_t seed,
                                 const RunSettings& settings)
{
  YAML::Emitter out;
  beginSeededSummary(out, "plants", settings, seed);
  count(out, "starts", starts);
  key(out, "plants") << YAML::BeginSeq;
  for (const PlantGridRow& r : rows)
  {
    out << YAML::BeginMap;
    key(out, "name");
    text(out, plantName(r.plant));
    number(out, "visual_period_s", r.plant.visual_period);
    count(out, "command_delay_samples", static_cast<std::size_t>(r.plant.command_delay_samples));
    number(out, "lag_pole_per_s", r.plant.lag_pole);
    key(out, "failure");
    if (r.failure.empty())
      out << YAML::Null;
    else
      text(out, r.failure);
    key(out, "identified");
    if (r.identified.transitions == 0)
      out << YAML::Null;
    else
    {
      out << YAML::BeginMap;
      count(out, "command_delay_samples", static_cast<std::size_t>(r.identified.command_delay_samples));
      number(out, "lag_pole_per_s", r.identified.lag_pole);
      number(out, "residual", r.identified.residual);
      out << YAML::EndMap;
    }
    count(out, "credit_delay", r.learning.credit_delay);
    number(out, "eta", r.learning.eta);
    optionalCount(out, "trials_to_converge", r.trials_to_converge);
    number(out, "worst_final_rms_percent", r.worst_final_rms_percent);
    key(out, "controllers") << YAML::BeginSeq;
    for (const ControllerBenchmark& c : r.controllers)
    {
      beginControllerBlock(out, c);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return io::emittedText(out);
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
