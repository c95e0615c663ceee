#include "fuzzy_visual_servo/fuzzy/takagi_sugeno_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace fuzzy_visual_servo
{
namespace fuzzy
{
namespace
{
void checkOutputs(const std::vector<double>& outputs, std::size_t terms)
{
  if (outputs.size() != terms)
    throw std::invalid_argument("TakagiSugenoTable: outputs: " + std::to_string(outputs.size()) +
                                " given for " + std::to_string(terms) + " centres");
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (!std::isfinite(outputs[i]))
      throw std::invalid_argument("TakagiSugenoTable: outputs[" + std::to_string(i) + "]: not a finite number");
}

// Interpolation a + t (b - a) for t in [0, 1] that returns a at t = 0 and b at t = 1 exactly,
// never leaves [min(a, b), max(a, b)] and is monotone in t; together these make the table
// output continuous and monotone across centres also after rounding.
double interpolate(double a, double b, double t)
{
  // With a and b on opposite sides of zero both products grow with t and cannot cancel, so the
  // weighted sum is monotone and exact at the ends; otherwise a + t (b - a) is, once clamped.
  if ((a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0))
    return (1.0 - t) * a + t * b;
  if (t == 1.0)
    return b;
  const double y = a + t * (b - a);
  return b > a ? std::min(y, b) : std::max(y, b);
}

}  // namespace

TakagiSugenoTable::TakagiSugenoTable(std::vector<double> centres, std::vector<double> outputs)
  : TakagiSugenoTable(TriangularPartition(std::move(centres)), std::move(outputs))
{
}

TakagiSugenoTable::TakagiSugenoTable(TriangularPartition partition, std::vector<double> outputs)
  : partition_(std::move(partition)), outputs_(std::move(outputs))
{
  checkOutputs(outputs_, partition_.size());
}

double TakagiSugenoTable::evaluate(double x) const
{
  std::size_t lower = 0;
  double t = 0.0;
  partition_.locate(x, &lower, &t);
  if (std::isnan(t))
    return t;
  // Eq. (2), (4), (18): weighted average of the two firing singletons, weights 1 - t and t.
  return interpolate(outputs_[lower], outputs_[lower + 1], t);
}

void TakagiSugenoTable::setOutput(std::size_t i, double value)
{
  if (i >= outputs_.size())
    throw std::out_of_range("TakagiSugenoTable: outputs[" + std::to_string(i) + "]: index out of range, size is " +
                            std::to_string(outputs_.size()));
  if (!std::isfinite(value))
    throw std::invalid_argument("TakagiSugenoTable: outputs[" + std::to_string(i) + "]: not a finite number");
  outputs_[i] = value;
}

void TakagiSugenoTable::setOutputs(std::vector<double> outputs)
{
  checkOutputs(outputs, partition_.size());
  outputs_ = std::move(outputs);
}

bool TakagiSugenoTable::operator==(const TakagiSugenoTable& other) const
{
  return partition_.centres() == other.partition_.centres() && outputs_ == other.outputs_;
}

}  // namespace fuzzy
}  // namespace fuzzy_visual_servo
