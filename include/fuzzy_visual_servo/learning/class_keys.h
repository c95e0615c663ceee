#ifndef FUZZY_VISUAL_SERVO_LEARNING_CLASS_KEYS_H
#define FUZZY_VISUAL_SERVO_LEARNING_CLASS_KEYS_H

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace fuzzy_visual_servo
{
namespace learning
{
/// What is wrong with a value and which field holds it, e.g. {"f3[3]", "not a finite number"};
/// the file readers prefix the field with its path in the file.
struct FieldProblem
{
  std::string field;
  std::string message;
};

/// The two trajectory classes whose δF3 keys bracket a measured δF3, and the linear weight of the
/// upper one: the interpolation of Eq. (12). A measured value outside the keys is clamped to the
/// nearest class (weight 0 or 1); with a single class both indices are 0.
struct ClassBracket
{
  std::size_t lower = 0;      ///< class i with δF3^i <= δF3
  std::size_t upper = 0;      ///< class i + 1 with δF3 <= δF3^{i+1}
  double upper_weight = 0.0;  ///< (δF3 − δF3^i) / (δF3^{i+1} − δF3^i) in [0, 1]; NaN for a NaN δF3
};

/// Bracket of value among keys, which must be strictly increasing and non-empty (the callers
/// validate that once, on construction). The weight is exactly 0 at keys[lower] and exactly 1
/// at keys[upper], so a blend with it reproduces a class network exactly at its key.
ClassBracket bracketClass(const std::vector<double>& keys, double value);

/// The first problem of a list of class keys: none, a key that is not finite, not positive (an
/// approach makes the area grow, so δF3 at D > 0) or not greater than the key before it.
/// field is "" for an empty list and "[i]" for key i.
std::optional<FieldProblem> findClassKeyProblem(const std::vector<double>& keys);

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_CLASS_KEYS_H
