#ifndef FUZZY_VISUAL_SERVO_SRC_LEARNING_VALUE_ERRORS_H
#define FUZZY_VISUAL_SERVO_SRC_LEARNING_VALUE_ERRORS_H

#include <cmath>
#include <stdexcept>
#include <string>

#include "fuzzy_visual_servo/io/yaml_io.h"

/// How the learning sources word a bad value, shared so that their messages read alike.
namespace fuzzy_visual_servo
{
namespace learning
{
namespace value_errors
{
/// A number in a message; io::formatDouble() refuses the non-finite values a message may have to
/// show.
inline std::string text(double value)
{
  return std::isfinite(value) ? io::formatDouble(value) : std::to_string(value);
}

/// @throws std::invalid_argument "<owner>: <field>: <message>".
[[noreturn]] inline void fail(const std::string& owner, const std::string& field, const std::string& message)
{
  throw std::invalid_argument(owner + ": " + field + ": " + message);
}

}  // namespace value_errors
}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_LEARNING_VALUE_ERRORS_H
