#ifndef FUZZY_VISUAL_SERVO_FUZZY_TRIANGULAR_PARTITION_H
#define FUZZY_VISUAL_SERVO_FUZZY_TRIANGULAR_PARTITION_H

#include <array>
#include <cstddef>
#include <vector>

namespace fuzzy_visual_servo
{
namespace fuzzy
{
/// Degree to which an input belongs to one linguistic term ("NEAR c_index").
struct Membership
{
  std::size_t index;  ///< term index, 0-based
  double weight;      ///< membership degree in [0, 1]
};

/// Fuzzy partition of one input variable by triangular terms "NEAR c_i", the input side of the
/// rules of Eq. (2) and (18) and the basis functions Phi_i of the FMFNN, Eq. (4).
///
/// Term i peaks at centre c_i and has its feet at the neighbouring centres c_{i-1} and c_{i+1}.
/// The first and last terms are shoulders: an input below c_1 belongs fully to the first term,
/// above c_n fully to the last, so inputs outside [c_1, c_n] are clamped. At most two
/// memberships are non-zero and, inside the range, they sum to one (partition of unity).
class TriangularPartition
{
public:
  /// @param centres strictly increasing, finite term centres c_1 < ... < c_n, n >= 2, in the
  ///        unit of the input variable.
  /// @throws std::invalid_argument naming `centres` or `centres[i]` when that is not so.
  explicit TriangularPartition(std::vector<double> centres);

  /// Number of terms n.
  std::size_t size() const { return centres_.size(); }

  const std::vector<double>& centres() const { return centres_; }
  double centre(std::size_t i) const { return centres_.at(i); }
  double lowerBound() const { return centres_.front(); }
  double upperBound() const { return centres_.back(); }

  /// The two adjacent terms whose triangles cover x, in increasing index order; every other
  /// membership is zero. One of the two weights is zero at a centre and outside [c_1, c_n].
  /// The weights sum to one; both are NaN when x is NaN.
  std::array<Membership, 2> activeMemberships(double x) const;

  /// All n memberships Phi_1(x) ... Phi_n(x), for learning rules that touch every weight; all
  /// NaN when x is NaN.
  std::vector<double> memberships(double x) const;

  /// Index l of the interval [c_l, c_{l+1}] that holds x after clamping to [c_1, c_n], and the
  /// position of x in it, t = (x - c_l) / (c_{l+1} - c_l) in [0, 1] (NaN when x is NaN).
  /// This is the cheapest form of activeMemberships(): Phi_l = 1 - t, Phi_{l+1} = t.
  void locate(double x, std::size_t* lower, double* t) const;

private:
  std::vector<double> centres_;
};

}  // namespace fuzzy
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_FUZZY_TRIANGULAR_PARTITION_H
