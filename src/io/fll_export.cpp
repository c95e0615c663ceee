#include "fuzzy_visual_servo/io/fll_export.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include "fuzzy_visual_servo/io/yaml_io.h"

namespace fuzzy_visual_servo
{
namespace io
{
namespace
{
std::string termName(std::size_t i)
{
  return "near_" + std::to_string(i + 1);
}

// Writes no line break or '#' (an FLL comment) into a description.
std::string singleLine(std::string text)
{
  std::replace_if(text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r' || c == '#'; }, ' ');
  return text;
}

}  // namespace

std::string formatRuleTableFll(const RuleTable& table)
{
  validateRuleTable(table);
  const std::vector<double>& centres = table.table.centres();
  const std::vector<double>& values = table.table.outputs();
  const std::size_t n = centres.size();
  const auto value_range = std::minmax_element(values.begin(), values.end());

  std::ostringstream fll;
  fll << "Engine: " << table.name << "\n";
  if (!table.provenance.scenario.empty())
    fll << "description: " << singleLine(table.provenance.scenario) << "\n";
  fll << "InputVariable: " << table.input.name << "\n";
  fll << "  description: unit " << singleLine(table.input.unit) << "\n";
  fll << "  enabled: true\n";
  fll << "  range: " << formatDouble(centres.front()) << " " << formatDouble(centres.back()) << "\n";
  fll << "  lock-range: true\n";
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::string left = i == 0 ? "-inf" : formatDouble(centres[i - 1]);
    const std::string right = i + 1 == n ? "inf" : formatDouble(centres[i + 1]);
    fll << "  term: " << termName(i) << " Triangle " << left << " " << formatDouble(centres[i]) << " " << right
        << "\n";
  }
  fll << "OutputVariable: " << table.output.name << "\n";
  fll << "  description: unit " << singleLine(table.output.unit) << "\n";
  fll << "  enabled: true\n";
  fll << "  range: " << formatDouble(*value_range.first) << " " << formatDouble(*value_range.second) << "\n";
  fll << "  lock-range: false\n";
  fll << "  aggregation: none\n";
  fll << "  defuzzifier: WeightedAverage TakagiSugeno\n";
  fll << "  default: nan\n";
  fll << "  lock-previous: false\n";
  for (std::size_t i = 0; i < n; ++i)
    fll << "  term: " << termName(i) << " Constant " << formatDouble(values[i]) << "\n";
  fll << "RuleBlock: rules\n";
  fll << "  enabled: true\n";
  fll << "  conjunction: none\n";
  fll << "  disjunction: none\n";
  fll << "  implication: none\n";
  fll << "  activation: General\n";
  for (std::size_t i = 0; i < n; ++i)
    fll << "  rule: if " << table.input.name << " is " << termName(i) << " then " << table.output.name << " is "
        << termName(i) << "\n";
  return fll.str();
}

void exportRuleTableFll(const RuleTable& table, const std::string& path)
{
  writeFileAtomically(path, formatRuleTableFll(table));
}

}  // namespace io
}  // namespace fuzzy_visual_servo
