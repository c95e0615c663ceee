#ifndef FUZZY_VISUAL_SERVO_SRC_LEARNING_LEARNING_FILE_SUPPORT_H
#define FUZZY_VISUAL_SERVO_SRC_LEARNING_LEARNING_FILE_SUPPORT_H

#include <cstddef>
#include <string>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/class_keys.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace file_support
{
/// Reads the name field. @throws io::FileFormatError when it is no identifier.
std::string readName(const io::YamlField& root);

/// @throws std::invalid_argument "<what>: name: ..." when name is no identifier.
void requireIdentifier(const std::string& name, const std::string& what);

/// Reads count_key (an integer >= 1) and the sequence list_key, and requires the sequence to
/// hold that many elements, which is how a file cut between two elements is caught.
/// @returns the sequence. @throws io::FileFormatError naming the field.
io::YamlField readCountedSequence(const io::YamlField& root, const char* count_key, const char* list_key);

/// @throws io::FileFormatError for problem, its field taken relative to parent.
[[noreturn]] void failAt(const io::YamlField& parent, const std::string& separator, const FieldProblem& problem);

}  // namespace file_support
}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_LEARNING_LEARNING_FILE_SUPPORT_H
