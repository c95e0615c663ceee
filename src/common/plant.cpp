#include "fuzzy_visual_servo/common/plant.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fuzzy_visual_servo
{
namespace
{
std::string text(double value)
{
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// Each field with its name in files and its value as text, in one order for every use.
template <class Visit>
void forEachField(const Plant& a, const Plant& b, Visit visit)
{
  visit("visual_period_s", a.visual_period, b.visual_period);
  visit("command_delay_samples", a.command_delay_samples, b.command_delay_samples);
  visit("lag_pole_per_s", a.lag_pole, b.lag_pole);
  visit("rotation_lag_pole_per_s", a.rotation_lag_pole, b.rotation_lag_pole);
  visit("max_translation_m", a.max_translation, b.max_translation);
  visit("max_rotation_rad", a.max_rotation, b.max_rotation);
}

}  // namespace

std::string findPlantProblem(const Plant& p)
{
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(p.visual_period))
    return "visual_period_s: " + text(p.visual_period) + " is not a period > 0 [s]";
  if (p.command_delay_samples < 0 || p.command_delay_samples > kMaxCommandDelaySamples)
    return "command_delay_samples: " + std::to_string(p.command_delay_samples) + " is not within 0.." +
           std::to_string(kMaxCommandDelaySamples) + " [samples]";
  if (!positive(p.lag_pole))
    return "lag_pole_per_s: " + text(p.lag_pole) + " is not a pole > 0 [1/s]";
  if (!positive(p.rotation_lag_pole))
    return "rotation_lag_pole_per_s: " + text(p.rotation_lag_pole) + " is not a pole > 0 [1/s]";
  if (!positive(p.max_translation))
    return "max_translation_m: " + text(p.max_translation) + " is not a limit > 0 [m]";
  if (!positive(p.max_rotation))
    return "max_rotation_rad: " + text(p.max_rotation) + " is not a limit > 0 [rad]";
  return "";
}

std::vector<std::string> plantDifferences(const Plant& a, const Plant& b)
{
  std::vector<std::string> out;
  forEachField(a, b, [&out](const char* name, double x, double y) {
    if (x != y)
      out.push_back(std::string(name) + " " + text(x) + " vs " + text(y));
  });
  return out;
}

std::string describePlant(const Plant& p)
{
  return "visual period " + text(p.visual_period) + " s, command delay " + std::to_string(p.command_delay_samples) +
         " sample(s), lag poles " + text(p.lag_pole) + " / " + text(p.rotation_lag_pole) + " 1/s, at most " +
         text(p.max_translation) + " m and " + text(p.max_rotation) + " rad per sample";
}

int networkCommandDelay(const Plant& plant)
{
  return std::min(plant.command_delay_samples, kNetworkCommandDelaySamples);
}

}  // namespace fuzzy_visual_servo
