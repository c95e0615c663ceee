#include "fuzzy_visual_servo/control/rest_views.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace control
{
namespace
{
using Field = double estimation::FuzzyEstimate::*;
/// The angles an arrival checks, and every number of an estimate.
const Field kAngles[] = { &estimation::FuzzyEstimate::beta, &estimation::FuzzyEstimate::g_beta,
                          &estimation::FuzzyEstimate::alpha, &estimation::FuzzyEstimate::g_alpha,
                          &estimation::FuzzyEstimate::gamma };
const Field kNumbers[] = { &estimation::FuzzyEstimate::alpha,  &estimation::FuzzyEstimate::beta,
                           &estimation::FuzzyEstimate::gamma,  &estimation::FuzzyEstimate::z,
                           &estimation::FuzzyEstimate::f3_hat, &estimation::FuzzyEstimate::g_alpha,
                           &estimation::FuzzyEstimate::g_beta };

template <class Of>
double meanOf(const std::deque<RestViews::View>& views, Of of)
{
  double mean = 0.0;
  for (const RestViews::View& v : views)
    mean += of(v) / double(views.size());
  return mean;
}

/// The standard error of the mean of the values `of` picks from the views; 0 for fewer than two.
template <class Of>
double standardErrorOf(const std::deque<RestViews::View>& views, Of of)
{
  const std::size_t n = views.size();
  if (n < 2)
    return 0.0;
  const double mean = meanOf(views, of);
  double squares = 0.0;
  for (const RestViews::View& v : views)
    squares += (of(v) - mean) * (of(v) - mean);
  return std::sqrt(squares / double(n - 1) / double(n));
}

auto fieldOf(Field field)
{
  return [field](const RestViews::View& v) { return v.estimate.*field; };
}

auto targetComponent(int k)
{
  return [k](const RestViews::View& v) { return v.target[k]; };
}
}  // namespace

RestViews::RestViews(std::size_t capacity) : capacity_(capacity)
{
  if (capacity == 0)
    throw std::invalid_argument("RestViews: capacity 0");
}

void RestViews::add(const estimation::FuzzyEstimate& estimate, const Eigen::Vector3d& target)
{
  views_.push_back({ estimate, target });
  if (views_.size() > capacity_)
    views_.pop_front();
}

void RestViews::moveFrame(const Eigen::Isometry3d& to_new)
{
  for (View& v : views_)
  {
    v.estimate = estimation::estimateOfPose(to_new * estimation::objectPoseInCamera(v.estimate), v.estimate);
    v.target = to_new * v.target;
  }
}

estimation::FuzzyEstimate RestViews::meanEstimate() const
{
  if (views_.empty())
    throw std::logic_error("RestViews::meanEstimate: no view");
  estimation::FuzzyEstimate mean = views_.back().estimate;
  mean.valid = true;
  mean.reason.clear();
  for (const Field field : kNumbers)
    mean.*field = meanOf(views_, fieldOf(field));
  return mean;
}

Eigen::Vector3d RestViews::meanTarget() const
{
  if (views_.empty())
    throw std::logic_error("RestViews::meanTarget: no view");
  Eigen::Vector3d mean;
  for (int k = 0; k < 3; ++k)
    mean[k] = meanOf(views_, targetComponent(k));
  return mean;
}

double RestViews::targetError() const
{
  double squares = 0.0;
  for (int k = 0; k < 3; ++k)
    squares += std::pow(standardErrorOf(views_, targetComponent(k)), 2);
  return std::sqrt(squares);
}

RestViews::Bound RestViews::errors(double standard_errors) const
{
  Bound b;
  b.distance = standard_errors * targetError();
  for (const Field field : kAngles)
    b.angles.*field = standard_errors * standardErrorOf(views_, fieldOf(field));
  return b;
}

double RestViews::standardErrorsFor84Percent() const
{
  // t quantiles at 0.8413 for 1..15 degrees of freedom; beyond, 1 + 0.52 / dof is within 0.1 %.
  static const double kT[] = { 1.8373, 1.3213, 1.1969, 1.1417, 1.1105, 1.0906, 1.0767, 1.0665,
                               1.0587, 1.0526, 1.0476, 1.0434, 1.0400, 1.0370, 1.0345 };
  const std::size_t dof = views_.size() < 2 ? 0 : views_.size() - 1;
  if (dof == 0)
    return 1.0;
  return dof <= 15 ? kT[dof - 1] : 1.0 + 0.52 / double(dof);
}

RestViews::Bound RestViews::bound(double standard_errors) const
{
  if (views_.empty())
    throw std::logic_error("RestViews::bound: no view");
  const Bound error = errors(standard_errors);
  Bound b;
  b.distance = std::max(0.0, meanTarget().norm() + error.distance);
  for (const Field field : kAngles)
    b.angles.*field = std::max(0.0, std::abs(meanOf(views_, fieldOf(field))) + error.angles.*field);
  return b;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
