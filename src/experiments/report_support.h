#ifndef FUZZY_VISUAL_SERVO_SRC_EXPERIMENTS_REPORT_SUPPORT_H
#define FUZZY_VISUAL_SERVO_SRC_EXPERIMENTS_REPORT_SUPPORT_H

// What the experiments' summaries and tables share (report.cpp, comparison.cpp): JSON through
// yaml-cpp's emitter, full-precision CSV cells, fixed-point table cells. Private to the library.
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/io/yaml_io.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
namespace report_support
{
constexpr double kMillimetre = 1000.0;  // [mm/m]

/// An emitter whose output is JSON: flow collections, lower-case true/false/null; keys and
/// texts are double-quoted one by one (key(), text()) so that numbers stay plain scalars in
/// io::formatDouble(), which JSON accepts ("1.0e-07", "2.0").
inline void configureForJson(YAML::Emitter& out)
{
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out.SetBoolFormat(YAML::TrueFalseBool);
  out.SetBoolFormat(YAML::LowerCase);
  out.SetNullFormat(YAML::LowerNull);
}

inline YAML::Emitter& key(YAML::Emitter& out, const std::string& name)
{
  return out << YAML::Key << YAML::DoubleQuoted << name << YAML::Value;
}

inline void text(YAML::Emitter& out, const std::string& value)
{
  out << YAML::DoubleQuoted << value;
}

inline void number(YAML::Emitter& out, const char* name, double value)
{
  key(out, name);
  if (std::isfinite(value))
    io::emitDouble(out, value);
  else
    out << YAML::Null;
}

inline void count(YAML::Emitter& out, const char* name, std::size_t value)
{
  key(out, name) << static_cast<unsigned long long>(value);
}

/// A count, or null when there is none (0).
inline void optionalCount(YAML::Emitter& out, const char* name, std::size_t value)
{
  key(out, name);
  if (value > 0)
    out << static_cast<unsigned long long>(value);
  else
    out << YAML::Null;
}

inline void vector3(YAML::Emitter& out, const char* name, const Eigen::Vector3d& v)
{
  key(out, name);
  io::emitDoubles(out, { v.x(), v.y(), v.z() });
}

inline void settingsBlock(YAML::Emitter& out, const char* experiment, const RunSettings& settings)
{
  key(out, "experiment");
  text(out, experiment);
  key(out, "settings") << YAML::BeginMap;
  for (const auto& [name, value] : settings)
  {
    key(out, name);
    text(out, value);
  }
  out << YAML::EndMap;
}

/// Full precision for the time series (shortest text that reads back exactly).
inline std::string cell(double value)
{
  return std::isfinite(value) ? io::formatDouble(value) : std::string();
}

inline std::string labelColumns(const std::vector<std::pair<std::string, std::string>>& labels, bool names)
{
  std::string s;
  for (const auto& [name, value] : labels)
    s += (names ? name : value) + ",";
  return s;
}

/// A table cell: fixed-point with `digits` decimals, "–" when not finite.
inline std::string fixed(double value, int digits)
{
  if (!std::isfinite(value))
    return "–";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << value;
  return s.str();
}

}  // namespace report_support
}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_EXPERIMENTS_REPORT_SUPPORT_H
