#include "fuzzy_visual_servo/fuzzy/triangular_partition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace fuzzy_visual_servo
{
namespace fuzzy
{
namespace
{
std::string formatValue(double value)
{
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << value;
  return out.str();
}

}  // namespace

TriangularPartition::TriangularPartition(std::vector<double> centres) : centres_(std::move(centres))
{
  if (centres_.size() < 2)
    throw std::invalid_argument("TriangularPartition: centres: " + std::to_string(centres_.size()) +
                                " given, at least 2 are needed");
  for (std::size_t i = 0; i < centres_.size(); ++i)
  {
    const std::string field = "TriangularPartition: centres[" + std::to_string(i) + "]";
    if (!std::isfinite(centres_[i]))
      throw std::invalid_argument(field + ": not a finite number");
    if (i == 0)
      continue;
    if (!(centres_[i] > centres_[i - 1]))
      throw std::invalid_argument(field + " = " + formatValue(centres_[i]) + " is not greater than centres[" +
                                  std::to_string(i - 1) + "] = " + formatValue(centres_[i - 1]));
    // An infinite width would turn the interpolation into inf/inf.
    if (!std::isfinite(centres_[i] - centres_[i - 1]))
      throw std::invalid_argument(field + ": distance to centres[" + std::to_string(i - 1) + "] overflows");
  }
}

void TriangularPartition::locate(double x, std::size_t* lower, double* t) const
{
  const std::size_t last = centres_.size() - 1;
  if (std::isnan(x))
  {
    *lower = 0;
    *t = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  // Shoulders: outside [c_1, c_n] the outermost term holds the input fully.
  if (x <= centres_.front())
  {
    *lower = 0;
    *t = 0.0;
    return;
  }
  if (x >= centres_.back())
  {
    *lower = last - 1;
    *t = 1.0;
    return;
  }
  // First interior centre greater than x; c_1 < x < c_n guarantees it exists.
  const auto upper = std::upper_bound(centres_.begin() + 1, centres_.begin() + last, x);
  const std::size_t l = static_cast<std::size_t>(upper - centres_.begin()) - 1;
  *lower = l;
  *t = (x - centres_[l]) / (centres_[l + 1] - centres_[l]);
}

std::array<Membership, 2> TriangularPartition::activeMemberships(double x) const
{
  std::size_t lower = 0;
  double t = 0.0;
  locate(x, &lower, &t);
  // Eq. (4): triangular basis functions Phi_l = 1 - t and Phi_{l+1} = t, all others zero.
  return { Membership{ lower, 1.0 - t }, Membership{ lower + 1, t } };
}

std::vector<double> TriangularPartition::memberships(double x) const
{
  if (std::isnan(x))
    return std::vector<double>(centres_.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> phi(centres_.size(), 0.0);
  for (const Membership& m : activeMemberships(x))
    phi[m.index] = m.weight;
  return phi;
}

}  // namespace fuzzy
}  // namespace fuzzy_visual_servo
