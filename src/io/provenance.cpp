#include "fuzzy_visual_servo/io/provenance.h"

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
  out << YAML::Key << "tool" << YAML::Value << provenance.tool;
  out << YAML::Key << "parameters" << YAML::Value;
  if (provenance.parameters.empty())
    out << YAML::Flow;
  out << YAML::BeginMap;
  for (const auto& parameter : provenance.parameters)
    out << YAML::Key << parameter.first << YAML::Value << parameter.second;
  out << YAML::EndMap;
  out << YAML::Key << "scenario" << YAML::Value << provenance.scenario;
  out << YAML::Key << "date" << YAML::Value << provenance.date;
  out << YAML::EndMap;
}

}  // namespace io
}  // namespace fuzzy_visual_servo
