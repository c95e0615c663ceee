#include "fuzzy_visual_servo/learning/class_keys.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fuzzy_visual_servo/io/yaml_io.h"

namespace fuzzy_visual_servo
{
namespace learning
{
ClassBracket bracketClass(const std::vector<double>& keys, double value)
{
  const std::size_t last = keys.size() - 1;
  const std::size_t second = std::min<std::size_t>(1, last);
  if (std::isnan(value))
    return { 0, second, std::numeric_limits<double>::quiet_NaN() };
  if (last == 0 || value <= keys.front())
    return { 0, second, 0.0 };
  if (value >= keys.back())
    return { last - 1, last, 1.0 };
  // First interior key greater than value; keys.front() < value < keys.back() makes it exist.
  const auto upper = std::upper_bound(keys.begin() + 1, keys.begin() + static_cast<std::ptrdiff_t>(last), value);
  const std::size_t lower = static_cast<std::size_t>(upper - keys.begin()) - 1;
  // Rounded subtraction is monotone, so keys[lower] <= value < keys[lower + 1] keeps the weight
  // in [0, 1] also in floating point, and exactly 0 at keys[lower].
  return { lower, lower + 1, (value - keys[lower]) / (keys[lower + 1] - keys[lower]) };
}

std::optional<FieldProblem> findClassKeyProblem(const std::vector<double>& keys)
{
  if (keys.empty())
    return FieldProblem{ "", "empty, at least one class is needed" };
  for (std::size_t i = 0; i < keys.size(); ++i)
  {
    const std::string field = "[" + std::to_string(i) + "]";
    if (!std::isfinite(keys[i]))
      return FieldProblem{ field, "not a finite number" };
    if (!(keys[i] > 0.0))
      return FieldProblem{ field, io::formatDouble(keys[i]) +
                                      " is not positive; the area grows on an approach, so δF3 at D > 0" };
    if (i > 0 && !(keys[i] > keys[i - 1]))
      return FieldProblem{ field, io::formatDouble(keys[i]) + " is not greater than the key before it, " +
                                      io::formatDouble(keys[i - 1]) + "; keys must be strictly increasing" };
  }
  return std::nullopt;
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
