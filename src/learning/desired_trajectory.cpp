#include "fuzzy_visual_servo/learning/desired_trajectory.h"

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

std::string indexed(const std::string& field, std::size_t i)
{
  return field + "[" + std::to_string(i) + "]";
}

void requireFinite(const std::vector<double>& values, const std::string& owner, const std::string& field)
{
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      fail(owner, indexed(field, i), "not a finite number");
}

}  // namespace

double DesiredTrajectory::approachStepAtD() const
{
  if (distance_to_target.size() < 2)
    throw std::logic_error("DesiredTrajectory: distance_to_target: not recorded, so the step at D is unknown");
  return distance_to_target[0] - distance_to_target[1];
}

std::optional<FieldProblem> DesiredTrajectory::findProblem() const
{
  if (!std::isfinite(delta_f3_at_d) || !(delta_f3_at_d > 0.0))
    return FieldProblem{ "delta_f3_at_d", "must be a finite number > 0 (the area grows on an approach), not " +
                                              text(delta_f3_at_d) };
  if (!std::isfinite(f3_at_d) || !(f3_at_d > 0.0))
    return FieldProblem{ "f3_at_d", "must be a finite area > 0, not " + text(f3_at_d) };
  if (!std::isfinite(f3_at_t) || !(f3_at_t > f3_at_d))
    return FieldProblem{ "f3_at_t", "must be a finite area greater than f3_at_d = " + text(f3_at_d) + ", not " +
                                        text(f3_at_t) };
  if (f3.size() < 2)
    return FieldProblem{ "f3", std::to_string(f3.size()) + " samples given, at least 2 are needed" };
  for (std::size_t i = 0; i < f3.size(); ++i)
    if (!std::isfinite(f3[i]) || !(f3[i] > 0.0))
      return FieldProblem{ indexed("f3", i), "must be a finite area > 0, not " + text(f3[i]) };
  if (!(crossing_offset >= 0.0 && crossing_offset < 1.0))
    return FieldProblem{ "crossing_offset", "must be in [0, 1) visual samples, not " + text(crossing_offset) };
  if (!distance_to_target.empty() && distance_to_target.size() != f3.size())
    return FieldProblem{ "distance_to_target", std::to_string(distance_to_target.size()) +
                                                   " distances given for " + std::to_string(f3.size()) +
                                                   " samples; give one per sample or none" };
  for (std::size_t i = 0; i < distance_to_target.size(); ++i)
    if (!std::isfinite(distance_to_target[i]) || distance_to_target[i] < 0.0 || distance_to_target[i] > 10.0)
      return FieldProblem{ indexed("distance_to_target", i),
                           "must be a distance in [0, 10] m, not " + text(distance_to_target[i]) };
  return std::nullopt;
}

void DesiredTrajectory::validate() const
{
  if (const auto problem = findProblem())
    fail("DesiredTrajectory", problem->field, problem->message);
}

namespace
{
/// F3^R from sample k on: the samples with F3 >= f3_at_d, up to the first one below it.
DesiredTrajectory cutFrom(const std::string& owner, const std::vector<double>& f3_series,
                          const std::vector<double>& distance_to_target, std::size_t k, double f3_at_d,
                          double delta_f3_at_d)
{
  DesiredTrajectory trajectory;
  trajectory.f3_at_d = f3_at_d;
  trajectory.delta_f3_at_d = delta_f3_at_d;
  // §3: "F3's larger than F3^D are memorized for the feature trajectory".
  std::size_t end = k;
  while (end < f3_series.size() && f3_series[end] >= f3_at_d)
    ++end;
  trajectory.f3.assign(f3_series.begin() + static_cast<std::ptrdiff_t>(k),
                       f3_series.begin() + static_cast<std::ptrdiff_t>(end));
  if (!distance_to_target.empty())
    trajectory.distance_to_target.assign(distance_to_target.begin() + static_cast<std::ptrdiff_t>(k),
                                         distance_to_target.begin() + static_cast<std::ptrdiff_t>(end));
  trajectory.f3_at_t = trajectory.f3.back();
  if (trajectory.f3.size() < 2 || !(trajectory.f3_at_t > trajectory.f3_at_d))
    fail(owner, "f3_series", "the area after D does not grow beyond F3^D, so there is no approach to learn");
  trajectory.validate();
  return trajectory;
}

void checkSeries(const std::string& owner, const std::vector<double>& f3_series,
                 const std::vector<double>& distance_to_target)
{
  if (!distance_to_target.empty() && distance_to_target.size() != f3_series.size())
    fail(owner, "distance_to_target",
         std::to_string(distance_to_target.size()) + " distances given for " + std::to_string(f3_series.size()) +
             " areas");
  requireFinite(f3_series, owner, "f3_series");
  requireFinite(distance_to_target, owner, "distance_to_target");
}
}  // namespace

DesiredTrajectory DesiredTrajectory::fromLinearMove(const std::vector<double>& f3_series,
                                                    const std::vector<double>& distance_to_target,
                                                    std::size_t index_of_d)
{
  const std::string owner = "DesiredTrajectory::fromLinearMove";
  checkSeries(owner, f3_series, distance_to_target);
  if (index_of_d == 0 || index_of_d + 1 >= f3_series.size())
    fail(owner, "index_of_d",
         std::to_string(index_of_d) + " must have a sample before it and one after it among " +
             std::to_string(f3_series.size()));
  const double delta = f3_series[index_of_d] - f3_series[index_of_d - 1];
  if (!(delta > 0.0))
    fail(owner, "f3_series", "the area does not grow at D (sample " + std::to_string(index_of_d) +
                                 "), so the camera is not approaching there");
  return cutFrom(owner, f3_series, distance_to_target, index_of_d, f3_series[index_of_d], delta);
}

DesiredTrajectory DesiredTrajectory::fromLinearMovePassing(const std::vector<double>& f3_series,
                                                           const std::vector<double>& distance_to_target,
                                                           double f3_at_d)
{
  const std::string owner = "DesiredTrajectory::fromLinearMovePassing";
  checkSeries(owner, f3_series, distance_to_target);
  if (!std::isfinite(f3_at_d) || !(f3_at_d > 0.0))
    fail(owner, "f3_at_d", "must be a finite area > 0, not " + text(f3_at_d));
  const std::size_t k = findSampleReaching(f3_series, f3_at_d);
  if (k < 2)
    fail(owner, "f3_series",
         "only " + std::to_string(k) + " sample before the area reaches F3^D = " + text(f3_at_d) +
             "; the move starts too close to D for delta F3 to be measured there (start farther from T)");
  if (k + 1 >= f3_series.size())
    fail(owner, "f3_series", "the area reaches F3^D only at the last sample, so there is no approach after D");
  DesiredTrajectory trajectory =
      cutFrom(owner, f3_series, distance_to_target, k, f3_at_d, deltaF3AtCrossing(f3_series, k, f3_at_d));
  // The crossing, linear between the two images around it.
  trajectory.crossing_offset = (f3_series[k] - f3_at_d) / (f3_series[k] - f3_series[k - 1]);
  if (!(trajectory.crossing_offset < 1.0))
    trajectory.crossing_offset = std::nextafter(1.0, 0.0);
  trajectory.validate();
  return trajectory;
}

double DesiredTrajectory::referenceSinceCrossing(double tau) const
{
  const double offset = crossing_offset;
  if (!(tau > 0.0))
    return offset > 0.0 ? f3_at_d : f3.front();
  if (tau < offset)
    return f3_at_d + tau / offset * (f3.front() - f3_at_d);
  const double t = tau - offset;
  if (!(t < static_cast<double>(f3.size() - 1)))  // also before a cast that would overflow
    return f3.back();
  const std::size_t i = static_cast<std::size_t>(std::floor(t));
  const double fraction = t - static_cast<double>(i);
  return f3[i] + fraction * (f3[i + 1] - f3[i]);
}

bool DesiredTrajectory::operator==(const DesiredTrajectory& other) const
{
  return delta_f3_at_d == other.delta_f3_at_d && f3_at_d == other.f3_at_d && f3_at_t == other.f3_at_t &&
         f3 == other.f3 && distance_to_target == other.distance_to_target && crossing_offset == other.crossing_offset;
}

std::size_t findDecelerationStart(const std::vector<double>& distance_to_target, double speed_tolerance)
{
  const std::string owner = "findDecelerationStart";
  if (distance_to_target.size() < 3)
    fail(owner, "distance_to_target", std::to_string(distance_to_target.size()) + " samples, at least 3 are needed");
  requireFinite(distance_to_target, owner, "distance_to_target");
  if (!(speed_tolerance >= 0.0 && speed_tolerance < 1.0))
    fail(owner, "speed_tolerance", "must be in [0, 1), not " + text(speed_tolerance));

  double top_speed = 0.0;
  for (std::size_t k = 0; k + 1 < distance_to_target.size(); ++k)
    top_speed = std::max(top_speed, distance_to_target[k] - distance_to_target[k + 1]);
  if (!(top_speed > 0.0))
    fail(owner, "distance_to_target", "never decreases, so the camera never approaches the target");

  const double cruise_speed = (1.0 - speed_tolerance) * top_speed;
  std::size_t last_at_top = 0;
  for (std::size_t k = 0; k + 1 < distance_to_target.size(); ++k)
    if (distance_to_target[k] - distance_to_target[k + 1] >= cruise_speed)
      last_at_top = k;
  return last_at_top + 1;
}

double deltaF3AtCrossing(const std::vector<double>& f3_series, std::size_t k, double f3_threshold)
{
  const std::string owner = "deltaF3AtCrossing";
  if (k == 0 || k >= f3_series.size())
    fail(owner, "k", std::to_string(k) + " is not a sample with one before it among " + std::to_string(f3_series.size()));
  requireFinite(f3_series, owner, "f3_series");
  const double growth = f3_series[k] - f3_series[k - 1];
  if (!(growth > 0.0) || !(f3_series[k] >= f3_threshold) || !(f3_series[k - 1] < f3_threshold))
    fail(owner, "f3_series", "the area does not grow across " + text(f3_threshold) + " between samples " +
                                 std::to_string(k - 1) + " and " + std::to_string(k));
  const double phi = (f3_threshold - f3_series[k - 1]) / growth;
  if (phi >= 1.0)
    return growth;
  if (k < 2)
    fail(owner, "k", "1: the area change before sample 0 is unknown, so delta F3 cannot be interpolated at the crossing");
  const double before = f3_series[k - 1] - f3_series[k - 2];
  return before + phi * (growth - before);
}

std::size_t findSampleReaching(const std::vector<double>& f3_series, double f3_threshold)
{
  const auto reached =
      std::find_if(f3_series.begin(), f3_series.end(), [f3_threshold](double f3) { return f3 >= f3_threshold; });
  if (reached == f3_series.end())
    fail("findSampleReaching", "f3_series", "no sample reaches " + text(f3_threshold));
  if (reached == f3_series.begin())
    fail("findSampleReaching", "f3_series",
         "sample 0 already reaches " + text(f3_threshold) + ", so δF3 there is unknown");
  return static_cast<std::size_t>(reached - f3_series.begin());
}

TrajectoryLibrary::TrajectoryLibrary(double sample_period, std::vector<DesiredTrajectory> trajectories)
  : sample_period_(sample_period), trajectories_(std::move(trajectories))
{
  const std::string owner = "TrajectoryLibrary";
  if (!std::isfinite(sample_period_) || !(sample_period_ > 0.0) || sample_period_ > 10.0)
    fail(owner, "sample_period", "must be a period in (0, 10] s, not " + text(sample_period_));
  if (trajectories_.empty())
    fail(owner, "trajectories", "empty, at least one trajectory is needed");
  for (std::size_t i = 0; i < trajectories_.size(); ++i)
  {
    if (const auto problem = trajectories_[i].findProblem())
      fail(owner, indexed("trajectories", i) + "." + problem->field, problem->message);
    keys_.push_back(trajectories_[i].delta_f3_at_d);
  }
  if (const auto problem = findClassKeyProblem(keys_))
    fail(owner, "trajectories" + problem->field + ".delta_f3_at_d", problem->message);
}

std::size_t TrajectoryLibrary::fullSpeedClass() const
{
  std::size_t best = 0;
  for (std::size_t i = 1; i < trajectories_.size(); ++i)
    if (trajectories_[i].approachStepAtD() > trajectories_[best].approachStepAtD())
      best = i;
  return best;
}

bool TrajectoryLibrary::operator==(const TrajectoryLibrary& other) const
{
  return sample_period_ == other.sample_period_ && trajectories_ == other.trajectories_;
}

std::vector<CutLinearMove> cutDesiredTrajectories(const std::vector<LinearMoveSeries>& moves, double sample_period,
                                                  std::size_t images_before_d)
{
  if (!(sample_period > 0.0) || !std::isfinite(sample_period))
    throw std::invalid_argument("cutDesiredTrajectories: sample_period: must be a finite period > 0 [s]");
  for (const LinearMoveSeries& m : moves)
    if (m.time.size() != m.f3.size() || m.distance_to_target.size() != m.f3.size() || m.f3.empty())
      throw std::invalid_argument(m.name + ": " + std::to_string(m.time.size()) + " times, " +
                                  std::to_string(m.f3.size()) + " areas and " +
                                  std::to_string(m.distance_to_target.size()) +
                                  " distances: one of each per image, and at least one image");
  std::vector<CutLinearMove> cut;
  if (moves.empty())
    return cut;
  // One D, as in §5: where the move from L_1 starts to decelerate, the image nearest that instant.
  const LinearMoveSeries& first = moves.front();
  const double t_d = first.deceleration_start_time;
  std::size_t d = 0;
  for (std::size_t k = 1; k < first.time.size(); ++k)
    if (std::abs(first.time[k] - t_d) <= std::abs(first.time[d] - t_d))
      d = k;
  const auto passedByAll = [&](double f3_at_d) {
    return std::all_of(moves.begin(), moves.end(), [&](const LinearMoveSeries& m) {
      const auto reached = std::find_if(m.f3.begin(), m.f3.end(), [&](double f3) { return f3 >= f3_at_d; });
      return reached - m.f3.begin() >= static_cast<std::ptrdiff_t>(images_before_d + m.images_before_motion);
    });
  };
  while (d + 2 < first.f3.size() && !passedByAll(first.f3[d]))
    ++d;
  const double f3_at_d = first.f3[d];
  for (const LinearMoveSeries& m : moves)
  {
    CutLinearMove c;
    try
    {
      c.trajectory = DesiredTrajectory::fromLinearMovePassing(m.f3, m.distance_to_target, f3_at_d);
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument(m.name + " past the D of the " + (&m == &first ? "same move" : first.name) +
                                  " (F3^D " + std::to_string(f3_at_d) + " px^2): " + e.what());
    }
    c.index_of_d = findSampleReaching(m.f3, f3_at_d);
    c.speed_at_d = (m.distance_to_target[c.index_of_d - 1] - m.distance_to_target[c.index_of_d]) / sample_period;
    cut.push_back(std::move(c));
  }
  return cut;
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
