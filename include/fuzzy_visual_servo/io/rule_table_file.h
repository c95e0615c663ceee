#ifndef FUZZY_VISUAL_SERVO_IO_RULE_TABLE_FILE_H
#define FUZZY_VISUAL_SERVO_IO_RULE_TABLE_FILE_H

#include <string>

#include "fuzzy_visual_servo/fuzzy/takagi_sugeno_table.h"
#include "fuzzy_visual_servo/io/provenance.h"

namespace fuzzy_visual_servo
{
namespace io
{
/// Name and unit of the input or the output variable of a rule table.
struct VariableDescription
{
  std::string name;  ///< identifier, [A-Za-z_][A-Za-z0-9_]*, e.g. "F4"
  std::string unit;  ///< SI unit or "px", e.g. "rad"; "1" for a ratio

  bool operator==(const VariableDescription& other) const { return name == other.name && unit == other.unit; }
  bool operator!=(const VariableDescription& other) const { return !(*this == other); }
};

/// A TakagiSugenoTable with the names, units and provenance its file stores. File layout:
///
///     schema_version: 1
///     name: yaw_from_f4
///     provenance: {tool: ..., parameters: {...}, scenario: ..., date: ...}
///     input: {name: F4, unit: px, centres: [c_1, ..., c_n]}
///     output: {name: beta, unit: rad, values: [b_1, ..., b_n]}
///
/// Rule i reads "if <input> is NEAR centres[i] then <output> is NEAR values[i]". Readers accept
/// the keys in any order; unknown keys are errors.
struct RuleTable
{
  std::string name;  ///< identifier of the table
  VariableDescription input;
  VariableDescription output;
  fuzzy::TakagiSugenoTable table;
  Provenance provenance;

  bool operator==(const RuleTable& other) const;
  bool operator!=(const RuleTable& other) const { return !(*this == other); }
};

/// Schema version this build reads and writes.
constexpr int kRuleTableSchemaVersion = 1;

/// Requires name, input.name and output.name to be identifiers, the two variable names to be
/// distinct and not words of the FLL rule grammar ("if", "is", "very", ...).
/// @throws std::invalid_argument naming the field.
void validateRuleTable(const RuleTable& table);

/// Loads and validates a rule table file.
/// @throws std::runtime_error when the file cannot be read, FileFormatError naming the file and
///         the field otherwise. Nothing is returned on failure, so an existing table the caller
///         assigns the result to stays as it was.
RuleTable loadRuleTable(const std::string& path);

/// As loadRuleTable(), from text; source names the text in error messages.
RuleTable parseRuleTable(const std::string& text, const std::string& source);

/// YAML text of a table; the same table always gives the same bytes, and parsing it gives back
/// exactly the same doubles.
/// @throws std::invalid_argument when validateRuleTable() fails.
std::string formatRuleTable(const RuleTable& table);

/// Writes formatRuleTable() atomically (writeFileAtomically()). An invalid table is refused
/// before anything is written.
/// @throws std::invalid_argument for an invalid table, std::runtime_error when writing fails;
///         path is then unchanged.
void saveRuleTable(const RuleTable& table, const std::string& path);

}  // namespace io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_IO_RULE_TABLE_FILE_H
