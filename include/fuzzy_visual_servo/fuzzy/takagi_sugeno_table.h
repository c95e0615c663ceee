#ifndef FUZZY_VISUAL_SERVO_FUZZY_TAKAGI_SUGENO_TABLE_H
#define FUZZY_VISUAL_SERVO_FUZZY_TAKAGI_SUGENO_TABLE_H

#include <array>
#include <cstddef>
#include <vector>

#include "fuzzy_visual_servo/fuzzy/triangular_partition.h"

namespace fuzzy_visual_servo
{
namespace fuzzy
{
/// Single-input rule table "if x is NEAR c_i then y is NEAR b_i", i = 1..n: a zero-order
/// Takagi-Sugeno system with the triangular input partition of TriangularPartition and singleton
/// outputs b_i, defuzzified by weighted average.
///
/// It is both the estimator of Eq. (2) and (18) and the FMFNN of Eq. (4), whose weights lambda_i
/// are the outputs b_i: since the memberships sum to one, the weighted average equals
/// sum_i b_i Phi_i(x). Between two centres the output is the linear interpolation of their
/// outputs; outside [c_1, c_n] it is the output of the nearest end.
class TakagiSugenoTable
{
public:
  /// @param centres input term centres c_i, see TriangularPartition.
  /// @param outputs singleton outputs b_i, one per centre, finite.
  /// @throws std::invalid_argument naming the offending field.
  TakagiSugenoTable(std::vector<double> centres, std::vector<double> outputs);

  /// @throws std::invalid_argument when outputs is not one finite value per term.
  TakagiSugenoTable(TriangularPartition partition, std::vector<double> outputs);

  /// Inferred output y(x); NaN when x is NaN. Exact at the centres, monotone in x whenever the
  /// outputs are monotone (also in floating point), bounded by the neighbouring outputs.
  double evaluate(double x) const;

  /// Memberships Phi_i(x) of all n rules: the derivative of evaluate() with respect to each
  /// output b_i, which is what a gradient or sign-based learning rule needs.
  std::vector<double> memberships(double x) const { return partition_.memberships(x); }

  /// The two rules that fire for x; see TriangularPartition::activeMemberships().
  std::array<Membership, 2> activeMemberships(double x) const { return partition_.activeMemberships(x); }

  std::size_t size() const { return outputs_.size(); }
  const TriangularPartition& partition() const { return partition_; }
  const std::vector<double>& centres() const { return partition_.centres(); }
  const std::vector<double>& outputs() const { return outputs_; }
  double output(std::size_t i) const { return outputs_.at(i); }

  /// Replaces output b_i, e.g. by a learning step.
  /// @throws std::out_of_range when i >= size(), std::invalid_argument when value is not finite
  ///         (the table is then unchanged).
  void setOutput(std::size_t i, double value);

  /// Replaces all outputs at once.
  /// @throws std::invalid_argument as the constructor does (the table is then unchanged).
  void setOutputs(std::vector<double> outputs);

  /// Exact comparison of centres and outputs, for round-trip checks.
  bool operator==(const TakagiSugenoTable& other) const;
  bool operator!=(const TakagiSugenoTable& other) const { return !(*this == other); }

private:
  TriangularPartition partition_;
  std::vector<double> outputs_;
};

}  // namespace fuzzy
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_FUZZY_TAKAGI_SUGENO_TABLE_H
