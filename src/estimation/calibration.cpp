#include "fuzzy_visual_servo/estimation/calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace fuzzy_visual_servo
{
namespace estimation
{
namespace
{
/// Mean of `frames` probes of one setting, through `measure` (a feature of the view).
double averaged(const FeatureProbe& probe, double setting, int frames, const char* what,
                const std::function<double(const features::QuadFeatures&)>& measure)
{
  double sum = 0.0;
  for (int k = 0; k < std::max(1, frames); ++k)
  {
    const features::QuadFeatures f = probe(setting);
    if (!f.valid)
      throw std::runtime_error(std::string("calibration: no valid view at ") + what + " = " +
                               std::to_string(setting) + ": " + f.reason);
    sum += measure(f);
  }
  return sum / std::max(1, frames);
}

io::RuleTable angleTable(const FeatureProbe& probe, const AngleSweep& sweep, const char* name, const char* input,
                         const char* output, const std::function<double(const features::QuadFeatures&)>& measure,
                         const io::Provenance& provenance)
{
  if (!(sweep.step > 0.0) || !(sweep.max_angle > 0.0))
    throw std::invalid_argument("calibration: the angle sweep needs positive max_angle and step");
  std::vector<std::pair<double, double>> rules;
  for (const double angle : angleSettings(sweep))
    rules.emplace_back(averaged(probe, angle, sweep.frames, output, measure), angle);
  std::sort(rules.begin(), rules.end());
  std::vector<double> centres, outputs;
  for (const auto& [c, a] : rules)
  {
    if (!centres.empty() && !(c > centres.back()))
      throw std::runtime_error(std::string("calibration: ") + input + " is not strictly monotone in " + output +
                               " near " + std::to_string(a) + " rad");
    centres.push_back(c);
    outputs.push_back(a);
  }
  return io::RuleTable{ name, { input, "1" }, { output, "rad" }, fuzzy::TakagiSugenoTable(centres, outputs), provenance };
}
}  // namespace

std::vector<double> angleSettings(const AngleSweep& sweep)
{
  const int n = int(std::lround(2.0 * sweep.max_angle / sweep.step)) + 1;  // Eq. (2): n = 2 beta_max / beta_step + 1
  std::vector<double> settings;
  for (int i = 0; i < n; ++i)
    settings.push_back(-sweep.max_angle + i * sweep.step);
  return settings;
}

std::vector<double> rangeSettings(const RangeSweep& sweep)
{
  const int samples = int(std::floor((sweep.far_distance - sweep.near_distance) / sweep.sample_step + 1e-9)) + 1;
  std::vector<double> settings;
  for (int i = 0; i < samples; ++i)
    settings.push_back(i + 1 == samples ? sweep.near_distance : sweep.far_distance - i * sweep.sample_step);
  return settings;
}

io::RuleTable calibrateYawTable(const FeatureProbe& probe, const AngleSweep& sweep,
                                const io::Provenance& provenance)
{
  return angleTable(probe, sweep, "yaw_from_f4", "tan_yaw_feature", "beta",
                    [](const features::QuadFeatures& f) { return yawRuleInput(f); }, provenance);
}

io::RuleTable calibratePitchTable(const FeatureProbe& probe, const AngleSweep& sweep,
                                  const io::Provenance& provenance)
{
  return angleTable(probe, sweep, "pitch_from_f5", "tan_pitch_feature", "alpha",
                    [](const features::QuadFeatures& f) { return pitchRuleInput(f); }, provenance);
}

io::RuleTable calibrateRangeTable(const FeatureProbe& probe, const RangeSweep& sweep, const io::Provenance& provenance)
{
  if (!(sweep.near_distance > 0.0) || !(sweep.far_distance > sweep.near_distance) || !(sweep.sample_step > 0.0) ||
      sweep.rules < 2)
    throw std::invalid_argument("calibration: the range sweep needs 0 < near < far, a positive step, >= 2 rules");
  // Recorded from far to near, so F3 increases along the samples.
  std::vector<double> f3, distance;
  for (const double d : rangeSettings(sweep))
  {
    const double area = averaged(probe, d, sweep.frames, "distance", [](const features::QuadFeatures& f) { return f.f3; });
    if (!f3.empty() && !(area > f3.back()))
      throw std::runtime_error("calibration: F3 does not grow as the camera approaches, at distance " +
                               std::to_string(d) + " m");
    f3.push_back(area);
    distance.push_back(d);
  }
  // Eq. (16): centres evenly spaced in F3 between F3 at the far end and F3 at the near end.
  const fuzzy::TakagiSugenoTable recorded(f3, distance);
  std::vector<double> centres, outputs;
  for (int i = 0; i < sweep.rules; ++i)
  {
    const double c = f3.front() + i * (f3.back() - f3.front()) / (sweep.rules - 1);
    centres.push_back(c);
    outputs.push_back(recorded.evaluate(c));
  }
  return io::RuleTable{ "range_from_f3", { "F3_hat", "px^2" }, { "Z", "m" }, fuzzy::TakagiSugenoTable(centres, outputs),
                        provenance };
}

}  // namespace estimation
}  // namespace fuzzy_visual_servo
