#include "fuzzy_visual_servo/io/provenance.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace io
{
void Provenance::setParameter(const std::string& key, double value)
{
  parameters[key] = formatDouble(value);
}

bool Provenance::operator==(const Provenance& other) const
{
  return tool == other.tool && parameters == other.parameters && scenario == other.scenario && date == other.date;
}

std::string parameterField(const std::string& source, const std::string& key)
{
  return (source.empty() ? std::string() : source + ": ") + "provenance.parameters." + key;
}

std::optional<std::string> textParameter(const Provenance& provenance, const std::string& key)
{
  const auto found = provenance.parameters.find(key);
  if (found == provenance.parameters.end())
    return std::nullopt;
  return found->second;
}

double parseRecordedNumber(const std::string& text, const std::string& field)
{
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument(field + ": '" + text + "' is not a finite number");
  return v;
}

std::optional<double> numberParameter(const Provenance& provenance, const std::string& key, const std::string& source)
{
  const std::optional<std::string> text = textParameter(provenance, key);
  if (!text)
    return std::nullopt;
  return parseRecordedNumber(*text, parameterField(source, key));
}

std::optional<std::size_t> countParameter(const Provenance& provenance, const std::string& key,
                                          const std::string& source)
{
  const std::optional<std::string> text = textParameter(provenance, key);
  if (!text)
    return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text->c_str(), &end, 10);
  if (text->empty() || (*text)[0] == '-' || *end != '\0' || errno == ERANGE)
    throw std::invalid_argument(parameterField(source, key) + ": '" + *text + "' is not a count");
  return static_cast<std::size_t>(v);
}

Provenance readProvenance(const YamlField& field)
{
  field.allowOnlyKeys({ "tool", "parameters", "scenario", "date" });
  Provenance provenance;
  provenance.tool = field.child("tool").asString();
  provenance.parameters = field.child("parameters").asScalarMap();
  provenance.scenario = field.child("scenario").asString();
  provenance.date = field.child("date").asString();
  return provenance;
}

void emitProvenance(YAML::Emitter& out, const Provenance& provenance)
{
  out << YAML::BeginMap;
  out << YAML::Key << "tool" << YAML::Value;
  emitText(out, provenance.tool);
  out << YAML::Key << "parameters" << YAML::Value;
  if (provenance.parameters.empty())
    out << YAML::Flow;
  out << YAML::BeginMap;
  for (const auto& parameter : provenance.parameters)
  {
    out << YAML::Key;
    emitText(out, parameter.first);
    out << YAML::Value;
    emitText(out, parameter.second);
  }
  out << YAML::EndMap;
  out << YAML::Key << "scenario" << YAML::Value;
  emitText(out, provenance.scenario);
  out << YAML::Key << "date" << YAML::Value;
  emitText(out, provenance.date);
  out << YAML::EndMap;
}

}  // namespace io
}  // namespace fuzzy_visual_servo
