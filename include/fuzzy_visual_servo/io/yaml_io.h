#ifndef FUZZY_VISUAL_SERVO_IO_YAML_IO_H
#define FUZZY_VISUAL_SERVO_IO_YAML_IO_H

#include <cstddef>
#include <initializer_list>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace fuzzy_visual_servo
{
namespace io
{
/// Bad content in a data file. what() reads "<file>: <field>: <message>", e.g.
/// "rules/yaw.yaml: output.values[3]: not a finite number".
class FileFormatError : public std::runtime_error
{
public:
  FileFormatError(const std::string& file, const std::string& field, const std::string& message);

  const std::string& file() const { return file_; }
  /// Dotted path of the field, e.g. "output.values[3]", or "(document)" for the file as a whole.
  /// For a syntax error: the enclosing block-style field recovered from the indentation of the
  /// text, followed by the line and column, e.g. "output.values (line 14, column 1)".
  const std::string& field() const { return field_; }

private:
  std::string file_;
  std::string field_;
};

/// A node of a parsed YAML document that remembers its file and its path from the root, so
/// that every failed read names both. Reads are strict: a required field that is missing, a
/// scalar of the wrong type, a non-finite number or a duplicate key is an error.
class YamlField
{
public:
  /// Reads and parses a file.
  /// @throws std::runtime_error when the file cannot be read, FileFormatError on a syntax error.
  static YamlField loadFile(const std::string& path);

  /// Parses text; source names it in error messages, normally the file it came from.
  /// @throws FileFormatError on a syntax error.
  static YamlField parse(const std::string& text, const std::string& source);

  const std::string& file() const { return file_; }
  /// Dotted path from the root, e.g. "input.centres[2]"; "(document)" for the root.
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

  /// Whether this is a map holding key, for optional fields.
  bool has(const std::string& key) const;

  /// Required member of a map. @throws FileFormatError when this is no map or key is missing.
  YamlField child(const std::string& key) const;
  /// Element of a sequence. @throws FileFormatError when this is no sequence or i is too large.
  YamlField element(std::size_t i) const;
  /// Number of elements of a sequence. @throws FileFormatError when this is no sequence.
  std::size_t sequenceSize() const;

  /// Requires a map whose keys are all in allowed, each present once.
  /// @throws FileFormatError naming the first unknown or repeated key.
  void allowOnlyKeys(std::initializer_list<const char*> allowed) const;

  /// Scalar parsed as a finite double. @throws FileFormatError otherwise.
  double asDouble() const;
  /// Scalar parsed as an int. @throws FileFormatError otherwise.
  int asInt() const;
  /// Text of a scalar. @throws FileFormatError when this is no scalar.
  std::string asString() const;
  /// Sequence of finite doubles; an error names the offending element.
  std::vector<double> asDoubles() const;
  /// Map of key to scalar text, e.g. tool parameters.
  std::map<std::string, std::string> asScalarMap() const;

  /// @throws FileFormatError for this field with the given message.
  [[noreturn]] void fail(const std::string& message) const;

private:
  YamlField(std::string file, std::string path, YAML::Node node);
  std::string memberPath(const std::string& key) const;

  std::string file_;
  std::string path_;
  YAML::Node node_;
};

/// Whether name is an identifier ([A-Za-z_][A-Za-z0-9_]*), as the names in the table files must be.
bool isIdentifier(const std::string& name);

/// Reads schema_version and requires it to be supported.
/// @throws FileFormatError naming schema_version when it is missing, not an integer or unknown.
int checkSchemaVersion(const YamlField& root, int supported);

/// Shortest decimal text that parses back to exactly value (std::to_chars), always with a '.'
/// or an exponent so that YAML 1.1 readers such as PyYAML see a float, e.g. "0.1", "2.0",
/// "1.0e-07". Deterministic, locale independent.
/// @throws std::invalid_argument when value is not finite.
std::string formatDouble(double value);

/// Emits value as a plain scalar at full precision.
void emitDouble(YAML::Emitter& out, double value);

/// Emits text so that it reads back unchanged: double-quoted, its control characters escaped,
/// when it holds any (yaml-cpp writes a carriage return into a plain scalar as it is, where a
/// reader takes it for a line break), else as yaml-cpp chooses.
void emitText(YAML::Emitter& out, const std::string& text);
/// Emits values as a flow sequence [a, b, ...] at full precision.
void emitDoubles(YAML::Emitter& out, const std::vector<double>& values);

/// Emitted text of a complete document. @throws std::runtime_error when the emitter failed.
std::string emittedText(const YAML::Emitter& out);

/// The largest table, scenario or parameter file readTextFile() reads by default [bytes]. The
/// package's own are under 30 KiB.
constexpr std::size_t kMaxTextFileBytes = std::size_t(16) << 20;

/// Reads a whole file, bounded work for any path: only a regular file of at most `max_bytes`
/// (checked with fstat on the opened descriptor, opened without blocking). A FIFO, a directory,
/// a device or a larger file is refused, saying which.
/// @throws std::runtime_error naming the file when it cannot be read or is refused.
std::string readTextFile(const std::string& path, std::size_t max_bytes = kMaxTextFileBytes);

/// Replaces path by a file holding contents, atomically: writes a temporary file in the same
/// directory, flushes it to disk and renames it over path. Readers see the old or the new file,
/// never a partial one. On failure path is untouched and the temporary file removed. A new file
/// gets mode 0644, a replaced file keeps its mode. Only a regular file is replaced: a directory,
/// a symbolic link, a FIFO or a device at path is refused (requireOutputPath()).
/// @throws std::runtime_error naming path and the failing step.
void writeFileAtomically(const std::string& path, const std::string& contents);

/// Writes a set of files that belong together (e.g. the estimator's three rule tables), each
/// as writeFileAtomically() does, but all temporary files first: when one cannot be written
/// (a full disk, a refused path) none is replaced. The renames follow one by one.
/// @throws std::runtime_error naming the file and the failing step.
void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_IO_YAML_IO_H
