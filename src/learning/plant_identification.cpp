#include "fuzzy_visual_servo/learning/plant_identification.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
struct Fit
{
  double gain = 0.0;
  double residual = std::numeric_limits<double>::infinity();
  std::size_t transitions = 0;
};

/// The distance bins of the gain: the estimator's scale error changes with the distance (its
/// range table is a fuzzy fit), so over an approach from far a single gain would bend the fit.
constexpr int kGainBins = 8;

/// Least-squares gains (one per distance bin) and relative residual of the observed motions
/// against the model's for delay d and per-sample keep q.
Fit fit(const std::vector<IdentificationRun>& runs, int d, double q, double near, double far)
{
  double op[kGainBins] = {}, pp[kGainBins] = {}, oo = 0.0;
  std::size_t n = 0;
  for (const IdentificationRun& run : runs)
  {
    // remaining: the commanded motion started but not yet executed at the start of transition k.
    double remaining = 0.0;
    for (std::size_t k = 0; k + 1 < run.size(); ++k)
    {
      const long started = static_cast<long>(k) - d;  // the command that starts at image k
      if (started >= 0)
        remaining += run[static_cast<std::size_t>(started)].command;
      const double modelled = remaining * (1.0 - q);
      remaining *= q;
      const double observed = run[k].distance - run[k + 1].distance;
      if (!std::isfinite(observed))
        continue;
      const double span = std::max(far - near, 1e-9);
      const int bin = std::clamp(static_cast<int>((run[k].distance - near) / span * kGainBins), 0, kGainBins - 1);
      op[bin] += observed * modelled;
      pp[bin] += modelled * modelled;
      oo += observed * observed;
      ++n;
    }
  }
  Fit f;
  f.transitions = n;
  double explained = 0.0, all_op = 0.0, all_pp = 0.0;
  for (int b = 0; b < kGainBins; ++b)
  {
    if (pp[b] > 0.0)
      explained += op[b] * op[b] / pp[b];
    all_op += op[b];
    all_pp += pp[b];
  }
  if (!(all_pp > 0.0) || !(oo > 0.0))
    return f;
  f.gain = all_op / all_pp;
  f.residual = std::sqrt(std::max(0.0, oo - explained) / oo);
  return f;
}

}  // namespace

PlantIdentification identifyPlant(const std::vector<IdentificationRun>& runs, double period,
                                  const std::string& source, int max_delay)
{
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument(source + ": the visual period is not > 0 s, the plant cannot be identified");
  double largest_command = 0.0, near = std::numeric_limits<double>::infinity(), far = -near;
  std::size_t transitions = 0;
  for (const IdentificationRun& run : runs)
  {
    for (std::size_t k = 0; k < run.size(); ++k)
    {
      if (std::isfinite(run[k].distance))
      {
        near = std::min(near, run[k].distance);
        far = std::max(far, run[k].distance);
      }
      if (std::isfinite(run[k].command))
        largest_command = std::max(largest_command, std::abs(run[k].command));
      if (k + 1 < run.size() && std::isfinite(run[k].distance - run[k + 1].distance))
        ++transitions;
    }
  }
  if (transitions < kMinIdentificationTransitions)
    throw std::invalid_argument(source + ": " + std::to_string(transitions) +
                                " image-to-image motions with valid estimates; identifying the plant needs at least " +
                                std::to_string(kMinIdentificationTransitions) + " (record longer runs)");
  if (!(largest_command > 1e-5))
    throw std::invalid_argument(source + ": no motion along the line of sight was commanded (every |deltaX3| <= 10 um); "
                                         "the plant cannot be identified from a camera at rest");
  // q = exp(-a T): a log grid of a, then golden-section around the best point of each delay.
  const double a_min = 0.2, a_max = 200.0;
  const int grid = 240;
  PlantIdentification best;
  best.residual = std::numeric_limits<double>::infinity();
  for (int d = 0; d <= max_delay; ++d)
  {
    const auto residual_at = [&](double log_a) {
      return fit(runs, d, std::exp(-std::exp(log_a) * period), near, far).residual;
    };
    double best_log = std::log(a_min), best_r = std::numeric_limits<double>::infinity();
    const double step = (std::log(a_max) - std::log(a_min)) / grid;
    for (int i = 0; i <= grid; ++i)
    {
      const double log_a = std::log(a_min) + i * step;
      const double r = residual_at(log_a);
      if (r < best_r)
      {
        best_r = r;
        best_log = log_a;
      }
    }
    double lo = best_log - step, hi = best_log + step;
    const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
    double r1 = residual_at(x1), r2 = residual_at(x2);
    for (int i = 0; i < 40; ++i)
    {
      if (r1 < r2)
      {
        hi = x2;
        x2 = x1;
        r2 = r1;
        x1 = hi - golden * (hi - lo);
        r1 = residual_at(x1);
      }
      else
      {
        lo = x1;
        x1 = x2;
        r1 = r2;
        x2 = lo + golden * (hi - lo);
        r2 = residual_at(x2);
      }
    }
    const double log_a = r1 < r2 ? x1 : x2;
    const Fit f = fit(runs, d, std::exp(-std::exp(log_a) * period), near, far);
    if (f.residual < best.residual)
    {
      best.command_delay_samples = d;
      best.lag_pole = std::exp(log_a);
      best.gain = f.gain;
      best.residual = f.residual;
      best.transitions = f.transitions;
      best.visual_period = period;
    }
  }
  if (!(best.gain >= 0.5 && best.gain <= 2.0) || !(best.residual <= 0.5))
    throw std::invalid_argument(source + ": the observed approach does not follow the commanded one (best fit " +
                                describeIdentification(best) +
                                "); the plant cannot be identified from this recording");
  return best;
}

double recordedPole(double pole)
{
  if (!(pole > 0.0) || !std::isfinite(pole))
    return pole;
  const double unit = std::pow(10.0, std::floor(std::log10(pole)) - 1.0);
  return std::round(pole / unit) * unit;
}

LearningParameters learningParametersFor(int command_delay_samples, double lag_pole, double visual_period,
                                         LearningParameters base)
{
  if (command_delay_samples < 0)
    throw std::invalid_argument("learningParametersFor: command_delay_samples: " +
                                std::to_string(command_delay_samples) + " is negative");
  if (!std::isfinite(lag_pole) || !(lag_pole > 0.0))
    throw std::invalid_argument("learningParametersFor: lag_pole: must be finite > 0 [1/s]");
  if (!std::isfinite(visual_period) || !(visual_period > 0.0))
    throw std::invalid_argument("learningParametersFor: visual_period: must be finite > 0 [s]");
  const double centre = command_delay_samples + 1.0 + 1.0 / (lag_pole * visual_period);
  base.credit_delay = static_cast<std::size_t>(
      std::min(std::round(centre), static_cast<double>(LearningParameters::kMaxCreditDelay)));
  const double d = static_cast<double>(std::max<std::size_t>(base.credit_delay, 1));
  base.eta = std::min(CreditAnchor::eta * ((visual_period / CreditAnchor::visual_period) * (CreditAnchor::credit_delay / d)),
                      LearningParameters::kMaxEta);
  return base;
}

std::string describeIdentification(const PlantIdentification& p)
{
  char text[200];
  std::snprintf(text, sizeof text, "command delay %d sample(s), lag pole %.3g 1/s (gain %.3f, residual %.3f over %zu transitions)",
                p.command_delay_samples, p.lag_pole, p.gain, p.residual, p.transitions);
  return text;
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
