#include "fuzzy_visual_servo/learning/fmfnn.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "value_errors.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
using value_errors::fail;
using value_errors::text;

void checkApproachAreas(const std::string& owner, double f3_at_d, double f3_at_t)
{
  if (!std::isfinite(f3_at_d) || !(f3_at_d > 0.0))
    fail(owner, "f3_at_d", "must be a finite area > 0, not " + text(f3_at_d));
  if (!std::isfinite(f3_at_t) || !(f3_at_t > f3_at_d))
    fail(owner, "f3_at_t", "must be a finite area greater than f3_at_d, not " + text(f3_at_t));
}

}  // namespace

std::vector<double> denseCentres(double f3_at_d, double f3_at_t, const FmfnnLayout& layout)
{
  const std::string owner = "denseCentres";
  checkApproachAreas(owner, f3_at_d, f3_at_t);
  if (layout.rule_count < 3)
    fail(owner, "rule_count",
         std::to_string(layout.rule_count) + " rules; at least 3 are needed (below, at and above the set point)");
  if (!(layout.lower_margin >= 0.0 && layout.lower_margin < 1.0))
    fail(owner, "lower_margin", "must be in [0, 1), not " + text(layout.lower_margin));
  if (!std::isfinite(layout.upper_margin) || !(layout.upper_margin > 0.0))
    fail(owner, "upper_margin", "must be a finite number > 0, not " + text(layout.upper_margin));
  if (!(layout.spacing_ratio > 0.0 && layout.spacing_ratio <= 1.0))
    fail(owner, "spacing_ratio", "must be in (0, 1], not " + text(layout.spacing_ratio));

  // Centres c_0 .. c_n with c_n = F3^T and gaps g_0 r^j summing to F3^T − c_0, then c_{n+1}.
  const std::size_t gaps = layout.rule_count - 2;
  const double r = layout.spacing_ratio;
  const double lowest = f3_at_d * (1.0 - layout.lower_margin);
  const double span = f3_at_t - lowest;
  const double first_gap =
      r == 1.0 ? span / static_cast<double>(gaps) : span * (1.0 - r) / (1.0 - std::pow(r, static_cast<double>(gaps)));
  std::vector<double> centres{ lowest };
  double gap = first_gap;
  for (std::size_t j = 1; j < gaps; ++j)
  {
    centres.push_back(centres.back() + gap);
    gap *= r;
  }
  // Set exactly rather than accumulated, so that the set point is a centre whatever the rounding.
  centres.push_back(f3_at_t);
  centres.push_back(f3_at_t * (1.0 + layout.upper_margin));
  for (std::size_t j = 1; j < centres.size(); ++j)
    if (!(centres[j] > centres[j - 1]))
      fail(owner, "spacing_ratio", text(r) + " with " + std::to_string(layout.rule_count) +
                                       " rules makes centres coincide in floating point; raise it or use fewer rules");
  return centres;
}

Fmfnn::Fmfnn(fuzzy::TakagiSugenoTable weights, double slope) : weights_(std::move(weights)), slope_(slope)
{
  if (!std::isfinite(slope_) || !(slope_ > 0.0))
    fail("Fmfnn", "slope", "k must be a finite number > 0, not " + text(slope_));
}

Fmfnn Fmfnn::initial(double f3_at_d, double f3_at_t, double step_at_d, const FmfnnLayout& layout, double slope)
{
  std::vector<double> centres = denseCentres(f3_at_d, f3_at_t, layout);
  if (!std::isfinite(step_at_d) || !(step_at_d > 0.0))
    fail("Fmfnn::initial", "step_at_d", "must be a finite step > 0 [m], not " + text(step_at_d));
  if (!std::isfinite(slope) || !(slope > 0.0))
    fail("Fmfnn::initial", "slope", "k must be a finite number > 0, not " + text(slope));
  const double f = layout.set_point_step_fraction;
  if (!(f >= 0.0 && f < 1.0))
    fail("Fmfnn::initial", "set_point_step_fraction", "must be in [0, 1), not " + text(f));
  std::vector<double> weights;
  weights.reserve(centres.size());
  for (double c : centres)
  {
    // Eq. (3): Small F3 -> Large step (the step at D), Medium -> Medium, Large (F3^T) -> Small.
    const double to_go = std::min(1.0, (f3_at_t - c) / (f3_at_t - f3_at_d));
    const double command = c <= f3_at_t ? step_at_d * (f + (1.0 - f) * to_go) : (0.0 - f) * step_at_d;
    weights.push_back(command / slope);
  }
  return Fmfnn(fuzzy::TakagiSugenoTable(std::move(centres), std::move(weights)), slope);
}

FmfnnSet::FmfnnSet(std::vector<double> delta_f3, std::vector<Fmfnn> networks)
  : delta_f3_(std::move(delta_f3)), networks_(std::move(networks))
{
  if (const auto problem = findClassKeyProblem(delta_f3_))
    fail("FmfnnSet", "delta_f3" + problem->field, problem->message);
  if (networks_.size() != delta_f3_.size())
    fail("FmfnnSet", "networks",
         std::to_string(networks_.size()) + " networks given for " + std::to_string(delta_f3_.size()) + " δF3 keys");
}

double FmfnnSet::step(double f3, double delta_f3) const
{
  const ClassBracket b = bracket(delta_f3);
  // Eq. (12), printed with the denominator |δF3^i + δF3^{i+1}|, whose weights do not sum to one;
  // normalised by |δF3^{i+1} − δF3^i| it is the linear interpolation between the two classes.
  // The end weights skip the other network, so a class key gives its network exactly.
  if (b.upper_weight == 0.0)
    return networks_[b.lower].step(f3);
  if (b.upper_weight == 1.0)
    return networks_[b.upper].step(f3);
  return (1.0 - b.upper_weight) * networks_[b.lower].step(f3) + b.upper_weight * networks_[b.upper].step(f3);
}

void FmfnnSet::replaceNetwork(std::size_t i, Fmfnn network)
{
  if (i >= networks_.size())
    throw std::out_of_range("FmfnnSet: networks[" + std::to_string(i) + "]: index out of range, size is " +
                            std::to_string(networks_.size()));
  networks_[i] = std::move(network);
}

FmfnnSet initialFmfnnSet(const TrajectoryLibrary& library, const FmfnnLayout& layout, double slope)
{
  std::vector<Fmfnn> networks;
  for (const DesiredTrajectory& trajectory : library.trajectories())
    networks.push_back(
        Fmfnn::initial(trajectory.f3_at_d, trajectory.f3_at_t, trajectory.approachStepAtD(), layout, slope));
  return FmfnnSet(library.deltaF3Keys(), std::move(networks));
}

FmfnnSet constantFmfnnSet(const FmfnnSet& like, double step)
{
  if (!std::isfinite(step))
    fail("constantFmfnnSet", "step", "must be a finite step [m], not " + text(step));
  std::vector<Fmfnn> networks;
  for (const Fmfnn& n : like.networks())
    networks.emplace_back(fuzzy::TakagiSugenoTable(n.centres(), std::vector<double>(n.size(), step / n.slope())),
                          n.slope());
  return FmfnnSet(like.deltaF3Keys(), std::move(networks));
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
