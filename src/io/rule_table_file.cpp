#include "fuzzy_visual_servo/io/rule_table_file.h"

#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fuzzy_visual_servo/io/yaml_io.h"

namespace fuzzy_visual_servo
{
namespace io
{
namespace
{
struct FieldProblem
{
  std::string field;
  std::string message;
};

// Variable names end up in FLL rules "if x is T then y is U"; these words would be read as
// part of that grammar or as hedges.
bool isFllKeyword(const std::string& name)
{
  for (const char* keyword : { "if", "is", "then", "and", "or", "with", "any", "not", "extremely", "seldom",
                               "somewhat", "very" })
    if (name == keyword)
      return true;
  return false;
}

std::optional<FieldProblem> findNameProblem(const std::string& name, const VariableDescription& input,
                                            const VariableDescription& output)
{
  const std::string identifier_rule = "must be an identifier ([A-Za-z_][A-Za-z0-9_]*)";
  if (!isIdentifier(name))
    return FieldProblem{ "name", "\"" + name + "\" " + identifier_rule };
  for (const auto& variable : { std::make_pair("input.name", &input), std::make_pair("output.name", &output) })
  {
    const std::string& variable_name = variable.second->name;
    if (!isIdentifier(variable_name))
      return FieldProblem{ variable.first, "\"" + variable_name + "\" " + identifier_rule };
    if (isFllKeyword(variable_name))
      return FieldProblem{ variable.first, "\"" + variable_name + "\" is a reserved word of fuzzy rules" };
  }
  if (input.name == output.name)
    return FieldProblem{ "output.name", "\"" + output.name + "\" is also the input name" };
  return std::nullopt;
}

VariableDescription readVariable(const YamlField& field, const char* values_key, std::vector<double>* values)
{
  field.allowOnlyKeys({ "name", "unit", values_key });
  VariableDescription variable{ field.child("name").asString(), field.child("unit").asString() };
  *values = field.child(values_key).asDoubles();
  return variable;
}

RuleTable readRuleTable(const YamlField& root)
{
  // The version decides what the other fields mean, so it is checked first.
  checkSchemaVersion(root, kRuleTableSchemaVersion);
  root.allowOnlyKeys({ "schema_version", "name", "input", "output", "provenance" });

  const std::string name = root.child("name").asString();
  std::vector<double> centres;
  std::vector<double> values;
  const YamlField input_field = root.child("input");
  const YamlField output_field = root.child("output");
  const VariableDescription input = readVariable(input_field, "centres", &centres);
  const VariableDescription output = readVariable(output_field, "values", &values);
  Provenance provenance = readProvenance(root.child("provenance"));

  if (const auto problem = findNameProblem(name, input, output))
    throw FileFormatError(root.file(), problem->field, problem->message);

  const YamlField centres_field = input_field.child("centres");
  if (centres.size() < 2)
    centres_field.fail(std::to_string(centres.size()) + " centres given, a rule table needs at least 2");
  for (std::size_t i = 1; i < centres.size(); ++i)
    if (!(centres[i] > centres[i - 1]))
      centres_field.element(i).fail(formatDouble(centres[i]) + " is not greater than the centre before it, " +
                                    formatDouble(centres[i - 1]) + "; centres must be strictly increasing");
  if (values.size() != centres.size())
    output_field.child("values").fail(std::to_string(values.size()) + " values given for " +
                                      std::to_string(centres.size()) + " centres");

  // The checks above are those of the table's constructor, so it only fails for what a file
  // cannot express, e.g. centres so far apart that their distance overflows.
  try
  {
    return RuleTable{ name, input, output, fuzzy::TakagiSugenoTable(std::move(centres), std::move(values)),
                      std::move(provenance) };
  }
  catch (const std::invalid_argument& e)
  {
    centres_field.fail(e.what());
  }
}

}  // namespace

bool RuleTable::operator==(const RuleTable& other) const
{
  return name == other.name && input == other.input && output == other.output && table == other.table &&
         provenance == other.provenance;
}

void validateRuleTable(const RuleTable& table)
{
  if (const auto problem = findNameProblem(table.name, table.input, table.output))
    throw std::invalid_argument("rule table: " + problem->field + ": " + problem->message);
}

RuleTable loadRuleTable(const std::string& path)
{
  return readRuleTable(YamlField::loadFile(path));
}

RuleTable parseRuleTable(const std::string& text, const std::string& source)
{
  return readRuleTable(YamlField::parse(text, source));
}

std::string formatRuleTable(const RuleTable& table)
{
  validateRuleTable(table);
  YAML::Emitter out;
  out << YAML::Comment("Fuzzy rule table: if " + table.input.name + " is NEAR input.centres[i] then " +
                       table.output.name + " is NEAR output.values[i]");
  out << YAML::BeginMap;
  out << YAML::Key << "schema_version" << YAML::Value << kRuleTableSchemaVersion;
  out << YAML::Key << "name" << YAML::Value << table.name;
  out << YAML::Key << "provenance" << YAML::Value;
  emitProvenance(out, table.provenance);
  out << YAML::Key << "input" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << table.input.name;
  out << YAML::Key << "unit" << YAML::Value;
  emitText(out, table.input.unit);
  out << YAML::Key << "centres" << YAML::Value;
  emitDoubles(out, table.table.centres());
  out << YAML::EndMap;
  // output.values is the last line, a flow sequence: a file cut anywhere before its closing
  // bracket no longer parses or lacks a field, so truncation is always detected.
  out << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << table.output.name;
  out << YAML::Key << "unit" << YAML::Value;
  emitText(out, table.output.unit);
  out << YAML::Key << "values" << YAML::Value;
  emitDoubles(out, table.table.outputs());
  out << YAML::EndMap;
  out << YAML::EndMap;
  return emittedText(out);
}

void saveRuleTable(const RuleTable& table, const std::string& path)
{
  writeFileAtomically(path, formatRuleTable(table));
}

}  // namespace io
}  // namespace fuzzy_visual_servo
