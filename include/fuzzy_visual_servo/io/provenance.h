#ifndef FUZZY_VISUAL_SERVO_IO_PROVENANCE_H
#define FUZZY_VISUAL_SERVO_IO_PROVENANCE_H

#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/io/yaml_io.h"

namespace fuzzy_visual_servo
{
namespace io
{
/// Where a data file came from: the `provenance` block every file of the package carries,
///   provenance: {tool: ..., parameters: {name: scalar, ...}, scenario: ..., date: ...}
struct Provenance
{
  std::string tool;                               ///< program (and version) that wrote the file
  std::map<std::string, std::string> parameters;  ///< its parameters, as YAML scalar text
  std::string scenario;                           ///< what was measured or simulated
  std::string date;  ///< ISO 8601, set by the caller so that writing stays deterministic

  /// Stores a numeric parameter at full precision (formatDouble()).
  void setParameter(const std::string& key, double value);

  bool operator==(const Provenance& other) const;
  bool operator!=(const Provenance& other) const { return !(*this == other); }
};

/// How a message names a recorded parameter: "<source>: provenance.parameters.<key>" (without
/// the "<source>: " where source is empty).
std::string parameterField(const std::string& source, const std::string& key);

/// A recorded parameter's text, std::nullopt where the provenance has none.
std::optional<std::string> textParameter(const Provenance& provenance, const std::string& key);

/// A recorded number, std::nullopt where the provenance has none.
/// @param source the file or bag the provenance was read from, named in the message
/// @throws std::invalid_argument "<source>: provenance.parameters.<key>: '<text>' is not a finite number"
std::optional<double> numberParameter(const Provenance& provenance, const std::string& key, const std::string& source);

/// A recorded count (a non-negative integer), std::nullopt where the provenance has none.
/// @throws std::invalid_argument "<source>: provenance.parameters.<key>: '<text>' is not a count"
std::optional<std::size_t> countParameter(const Provenance& provenance, const std::string& key,
                                          const std::string& source);

/// Reads the text of a finite number, as numberParameter() does; field names it in the message.
/// @throws std::invalid_argument "<field>: '<text>' is not a finite number"
double parseRecordedNumber(const std::string& text, const std::string& field);

/// Reads a provenance block; every member is required, parameters may be an empty map.
/// @throws FileFormatError naming the field.
Provenance readProvenance(const YamlField& field);

/// Emits a provenance block as the value of the current key.
void emitProvenance(YAML::Emitter& out, const Provenance& provenance);

}  // namespace io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_IO_PROVENANCE_H
