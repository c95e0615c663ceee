#include "fuzzy_visual_servo/experiments/benchmark.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "benchmark_support.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
using namespace report_support;

namespace
{
constexpr double kDegree = 180.0 / M_PI;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Refused draws in a row after which the envelope is taken to hold no usable start.
constexpr std::size_t kMaxRefusedInARow = 1000;

/// Uniform in [low, high] from the generator's 53 high bits: std::uniform_real_distribution is
/// not the same on every standard library, this is.
double uniform(std::mt19937_64& rng, const Eigen::Vector2d& range)
{
  const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return range.x() + (range.y() - range.x()) * u;
}

/// Nearest rank: the smallest value with at least fraction p of the values at or below it.
double nearestRank(std::vector<double> values, double p)
{
  if (values.empty())
    return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
  return values[std::min(values.size(), std::max<std::size_t>(rank, 1)) - 1];
}

/// Calls `draw` until `count` draws were accepted (`draw` returns whether its one was).
/// @throws std::invalid_argument "<what>: N <noun>, more than ..." for a count above
///         kMaxBenchmarkStarts (before any draw), "<refused>" after kMaxRefusedInARow refusals in a row.
void drawAccepted(std::size_t count, const std::string& what, const std::string& noun,
                  const std::function<bool()>& draw, const std::string& refused)
{
  if (count > kMaxBenchmarkStarts)
    throw std::invalid_argument(what + ": " + std::to_string(count) + " " + noun + ", more than the " +
                                std::to_string(kMaxBenchmarkStarts) + " one benchmark draws");
  for (std::size_t accepted = 0; accepted < count; ++accepted)
    for (std::size_t refusals = 0; !draw(); ++refusals)
      if (refusals + 1 == kMaxRefusedInARow)
        throw std::invalid_argument(refused);
}

double largest(const std::vector<double>& values)
{
  return values.empty() ? kNaN : *std::max_element(values.begin(), values.end());
}

std::string tableRow(const std::string& label, const BenchmarkStatistics& s)
{
  return "| " + label + " | " + std::to_string(s.successes) + " / " + std::to_string(s.starts) + " | " +
         percent(s.success_rate) + " % [" + percent(s.wilson.low) + ", " + percent(s.wilson.high) + "] | " +
         std::to_string(s.false_arrivals) + " | " + fixed(s.samples_median, 1) + " | " + fixed(s.samples_p90, 0) +
         " | " + fixed(s.samples_max, 0) + " | " + fixed(s.final_error_median * kMillimetre, 3) + " | " +
         fixed(s.final_error_max * kMillimetre, 3) + " | " + fixed(s.overshoot_max * kMillimetre, 3) + " |\n";
}
}  // namespace

WilsonInterval wilsonInterval(std::size_t successes, std::size_t trials, double z)
{
  if (successes > trials)
    throw std::invalid_argument("wilsonInterval: " + std::to_string(successes) + " successes of " +
                                std::to_string(trials) + " trials");
  if (trials == 0)
    return { 0.0, 1.0 };
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  // At 0 and n successes the bound is exactly 0 or 1; rounding must not put it a hair off.
  return { successes == 0 ? 0.0 : std::max(0.0, centre - half),
           successes == trials ? 1.0 : std::min(1.0, centre + half) };
}

BenchmarkStarts drawBenchmarkStarts(ExperimentRig& rig, const sim::BenchmarkEnvelope& envelope, std::size_t count,
                                    std::uint64_t seed)
{
  std::mt19937_64 rng(seed);
  BenchmarkStarts starts;
  drawAccepted(
      count, "benchmark", "starts",
      [&] {
        sim::CameraPose pose;
        pose.position = Eigen::Vector3d(uniform(rng, envelope.x), uniform(rng, envelope.y), uniform(rng, envelope.z));
        pose.yaw = uniform(rng, envelope.yaw);
        pose.pitch = uniform(rng, envelope.pitch);
        pose.roll = uniform(rng, envelope.roll);
        try
        {
          rig.placeCamera(pose);
          starts.poses.push_back(pose);
          return true;
        }
        catch (const StartRefused& e)
        {
          if (e.reason() == StartRefused::Reason::NotInView)
            ++starts.redrawn_not_in_view;
          else
            ++starts.redrawn_out_of_reach;
          return false;
        }
      },
      rig.scenario().source + ": benchmark: " + std::to_string(kMaxRefusedInARow) +
          " draws in a row in the envelope were refused (out of reach or the square not in view): it holds almost "
          "no start to servo from");
  return starts;
}

std::string toString(BenchmarkVerdict verdict)
{
  switch (verdict)
  {
    case BenchmarkVerdict::Success:
      return "success";
    case BenchmarkVerdict::FalseArrival:
      return "false_arrival";
    case BenchmarkVerdict::NotArrived:
      break;
  }
  return "not_arrived";
}

BenchmarkRun judgeBenchmarkRun(const ComparisonRun& run, std::size_t start_index, const sim::Scenario& scenario,
                               const BenchmarkOptions& options)
{
  BenchmarkRun b;
  b.start_index = start_index;
  b.controller = run.controller;
  b.start.position = run.start;
  b.start.yaw = run.start_yaw;
  b.start.pitch = run.start_pitch;
  b.start.roll = run.start_roll;
  b.distance_to_target = (run.target - run.start).norm();
  b.samples = run.samples_to_arrive;
  b.samples_run = run.samples.size();
  b.final_error = run.final_error;
  b.final_angle_error = std::abs(run.final_angle_error);
  // Past T toward the square: along T's line of sight to the square's centre, the direction of
  // the last part of every approach, whatever the path before it.
  const Eigen::Vector3d toward = (scenario.object.centre - run.target).normalized();
  for (const ComparedSample& s : run.samples)
    b.overshoot = std::max(b.overshoot, (s.camera.position - run.target).dot(toward));
  const bool angles_count = scenario.robot.kind == sim::RobotKind::FreeCamera;
  const bool there = b.final_error <= options.position_tolerance &&
                     (!angles_count || b.final_angle_error <= options.angle_tolerance);
  b.verdict = !run.reported_arrival ? BenchmarkVerdict::NotArrived
              : there               ? BenchmarkVerdict::Success
                                    : BenchmarkVerdict::FalseArrival;
  return b;
}

BenchmarkStatistics benchmarkStatistics(const std::vector<const BenchmarkRun*>& runs)
{
  BenchmarkStatistics s;
  s.starts = runs.size();
  std::vector<double> samples, errors, overshoots, distances;
  for (const BenchmarkRun* r : runs)
  {
    if (r->success())
    {
      ++s.successes;
      samples.push_back(static_cast<double>(r->samples));
    }
    s.false_arrivals += r->verdict == BenchmarkVerdict::FalseArrival ? 1 : 0;
    errors.push_back(r->final_error);
    overshoots.push_back(r->overshoot);
    distances.push_back(r->distance_to_target);
  }
  s.success_rate = s.starts > 0 ? static_cast<double>(s.successes) / static_cast<double>(s.starts) : kNaN;
  s.wilson = wilsonInterval(s.successes, s.starts);
  s.samples_median = nearestRank(samples, 0.5);
  s.samples_p90 = nearestRank(samples, 0.9);
  s.samples_max = largest(samples);
  s.final_error_median = nearestRank(errors, 0.5);
  s.final_error_max = largest(errors);
  s.overshoot_max = largest(overshoots);
  s.distance_min = distances.empty() ? kNaN : *std::min_element(distances.begin(), distances.end());
  s.distance_max = largest(distances);
  return s;
}

BenchmarkResult runBenchmark(ExperimentRig& rig, TaughtControllers& controllers, const BenchmarkStarts& starts,
                             const BenchmarkOptions& options, const BenchmarkProgress& progress)
{
  BenchmarkResult result;
  result.starts = starts;
  result.angles_judged = rig.scenario().robot.kind == sim::RobotKind::FreeCamera;
  for (std::size_t i = 0; i < starts.poses.size(); ++i)
  {
    for (std::size_t c = 0; c < controllers.size(); ++c)
      result.runs.push_back(judgeBenchmarkRun(controllers.run(c, starts.poses[i]), i, rig.scenario(), options));
    if (progress)
      progress(i + 1, starts.poses.size());
  }
  // The thirds by distance: the starts ranked by their distance to T (ties by drawing order).
  const std::size_t n = starts.poses.size();
  std::vector<std::size_t> by_distance(n);
  for (std::size_t i = 0; i < n; ++i)
    by_distance[i] = i;
  const auto distance = [&](std::size_t i) { return (rig.scenario().points.target - starts.poses[i].position).norm(); };
  std::stable_sort(by_distance.begin(), by_distance.end(),
                   [&](std::size_t a, std::size_t b) { return distance(a) < distance(b); });
  std::vector<std::size_t> third_of(n);
  for (std::size_t rank = 0; rank < n; ++rank)
    third_of[by_distance[rank]] = rank * 3 / n;
  for (std::size_t c = 0; c < controllers.size(); ++c)
  {
    ControllerBenchmark b;
    b.controller = controllers.controller(c).name;
    std::vector<const BenchmarkRun*> all;
    std::vector<std::vector<const BenchmarkRun*>> thirds(3);
    for (const BenchmarkRun& r : result.runs)
      if (r.controller == b.controller)
      {
        all.push_back(&r);
        thirds[third_of[r.start_index]].push_back(&r);
      }
    b.all = benchmarkStatistics(all);
    for (const auto& third : thirds)
      b.thirds.push_back(benchmarkStatistics(third));
    result.controllers.push_back(std::move(b));
  }
  return result;
}

std::string benchmarkSummaryJson(const BenchmarkResult& result, std::uint64_t seed, const BenchmarkOptions& options,
                                 const RunSettings& settings)
{
  YAML::Emitter out;
  beginSeededSummary(out, "benchmark", settings, seed);
  count(out, "starts", result.starts.poses.size());
  count(out, "redrawn_not_in_view", result.starts.redrawn_not_in_view);
  count(out, "redrawn_out_of_reach", result.starts.redrawn_out_of_reach);
  number(out, "position_tolerance_mm", options.position_tolerance * kMillimetre);
  number(out, "angle_tolerance_deg", options.angle_tolerance * kDegree);
  count(out, "max_samples", options.comparison.max_samples);
  key(out, "controllers") << YAML::BeginSeq;
  for (const ControllerBenchmark& c : result.controllers)
  {
    beginControllerBlock(out, c);
    key(out, "by_distance") << YAML::BeginSeq;
    for (const BenchmarkStatistics& third : c.thirds)
    {
      out << YAML::BeginMap;
      number(out, "distance_min_mm", third.distance_min * kMillimetre);
      number(out, "distance_max_mm", third.distance_max * kMillimetre);
      statisticsBlock(out, third);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq;
  key(out, "runs");
  text(out, "runs.csv");
  out << YAML::EndMap;
  return io::emittedText(out);
}

std::string benchmarkMarkdown(const BenchmarkResult& result, std::uint64_t seed, const BenchmarkOptions& options)
{
  std::ostringstream s;
  s << result.starts.poses.size() << " seeded random starts (seed " << seed << "; "
    << result.starts.redrawn_not_in_view << " draws redrawn with the square not wholly in view, "
    << result.starts.redrawn_out_of_reach << " out of reach). Success: the controller's arrival rule and the ground "
    << "truth within " << fixed(options.position_tolerance * kMillimetre, 1) << " mm of T"
    << (result.angles_judged ? " and the angles within " + fixed(options.angle_tolerance * kDegree, 1) + " deg" : "")
    << "; a false arrival is an arrival the ground truth contradicts. Samples: to within the tolerance for good, "
       "over the successes.\n\n";
  const std::string header =
      " | successes | rate [95 % Wilson] | false arrivals | samples median | p90 | max | final error median [mm] "
      "| max [mm] | overshoot max [mm] |\n|---|---|---|---|---|---|---|---|---|---|\n";
  s << "| controller" << header;
  for (const ControllerBenchmark& c : result.controllers)
    s << tableRow(c.controller, c.all);
  s << "\nBy distance to T (thirds of the starts, nearest first):\n\n| controller, distance [mm]" << header;
  for (const ControllerBenchmark& c : result.controllers)
    for (const BenchmarkStatistics& third : c.thirds)
      s << tableRow(c.controller + ", " + fixed(third.distance_min * kMillimetre, 0) + "–" +
                        fixed(third.distance_max * kMillimetre, 0),
                    third);
  return s.str();
}

std::string formatBenchmarkCsv(const BenchmarkResult& result)
{
  std::string csv = "start,controller,x,y,z,yaw,pitch,roll,distance_mm,verdict,samples,samples_run,final_error_mm,"
                    "final_angle_error_deg,overshoot_mm\n";
  for (const BenchmarkRun& r : result.runs)
    csv += std::to_string(r.start_index + 1) + "," + r.controller + "," + cell(r.start.position.x()) + "," +
           cell(r.start.position.y()) + "," + cell(r.start.position.z()) + "," + cell(r.start.yaw) + "," +
           cell(r.start.pitch) + "," + cell(r.start.roll) + "," + cell(r.distance_to_target * kMillimetre) + "," +
           toString(r.verdict) + "," + (r.samples > 0 ? std::to_string(r.samples) : std::string()) + "," +
           std::to_string(r.samples_run) + "," + cell(r.final_error * kMillimetre) + "," +
           cell(r.final_angle_error * kDegree) + "," + cell(r.overshoot * kMillimetre) + "\n";
  return csv;
}

TrackingMotions drawTrackingMotions(ExperimentRig& rig, const TrackingOptions& base, const TrackingEnvelope& envelope,
                                    std::size_t count, std::uint64_t seed)
{
  if (!(envelope.speed_min > 0.0) || !(envelope.speed_min <= envelope.speed_max) || !std::isfinite(envelope.speed_max))
    throw std::invalid_argument("benchmark --track: speeds: need 0 < speed_min <= speed_max, finite");
  if (!(envelope.duration > 0.0) || !std::isfinite(envelope.duration))
    throw std::invalid_argument("benchmark --track: duration: must be finite > 0 [s]");
  std::mt19937_64 rng(seed);
  TrackingMotions drawn;
  drawAccepted(
      count, "benchmark --track", "motions",
      [&] {
        // Uniform on the sphere: z uniform in [-1, 1], the azimuth uniform.
        const double z = uniform(rng, Eigen::Vector2d(-1.0, 1.0));
        const double azimuth = uniform(rng, Eigen::Vector2d(-M_PI, M_PI));
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const Eigen::Vector3d direction(r * std::cos(azimuth), r * std::sin(azimuth), z);
        TrackingOptions motion = base;
        motion.camera_start.reset();
        motion.speed = uniform(rng, Eigen::Vector2d(envelope.speed_min, envelope.speed_max));
        motion.object_end = motion.object_start + motion.speed * envelope.duration * direction;
        try
        {
          // T relative to the square, where it starts and where it stops.
          for (const Eigen::Vector3d& square : { motion.object_start, motion.object_end })
          {
            TrackingOptions at = motion;
            at.object_start = square;
            TrackingResult pose;
            trackingStart(rig, at, &pose);
            rig.placeCamera(pose.camera_start, pose.camera_start_yaw, [&](sim::ScaraSimulator& sim) {
              sim.setObjectOrientation(motion.object_yaw, 0.0);
              sim.setObjectCentre(square);
            });
          }
          drawn.motions.push_back(motion);
          return true;
        }
        catch (const StartRefused&)
        {
          ++drawn.redrawn;
          return false;
        }
      },
      rig.scenario().source + ": benchmark --track: " + std::to_string(kMaxRefusedInARow) +
          " motions in a row were refused (T out of reach or the square not in view at their start or end)");
  return drawn;
}

TrackingBenchmarkResult runTrackingBenchmark(TaughtControllers& controllers, const TrackingMotions& motions,
                                             const TrackingEnvelope& envelope, const BenchmarkProgress& progress)
{
  TrackingBenchmarkResult result;
  result.motions = motions;
  result.envelope = envelope;
  for (std::size_t i = 0; i < motions.motions.size(); ++i)
  {
    const TrackingOptions& m = motions.motions[i];
    for (std::size_t c = 0; c < controllers.size(); ++c)
    {
      const TrackingResult tracked = controllers.track(c, m);
      TrackingRun run;
      run.motion_index = i;
      run.controller = controllers.controller(c).name;
      run.direction = (m.object_end - m.object_start).normalized();
      run.speed = m.speed;
      run.lost_samples = tracked.lost_samples;
      run.tracked = tracked.lost_samples == 0 && tracked.steady_state_samples > 0;
      run.steady_error = tracked.steady_state_error;
      run.steady_error_y = tracked.steadyStateErrorY();
      run.steady_error_max = tracked.steady_state_error_max;
      result.runs.push_back(run);
    }
    if (progress)
      progress(i + 1, motions.motions.size());
  }
  for (std::size_t c = 0; c < controllers.size(); ++c)
  {
    TrackingStatistics s;
    s.controller = controllers.controller(c).name;
    std::vector<double> y, e, worst;
    for (const TrackingRun& r : result.runs)
      if (r.controller == s.controller)
      {
        ++s.motions;
        if (!r.tracked)
          continue;
        ++s.tracked;
        y.push_back(r.steady_error_y);
        e.push_back(r.steady_error);
        worst.push_back(r.steady_error_max);
      }
    s.y_median = nearestRank(y, 0.5);
    s.y_p90 = nearestRank(y, 0.9);
    s.error_median = nearestRank(e, 0.5);
    s.error_p90 = nearestRank(e, 0.9);
    s.error_max = largest(worst);
    result.controllers.push_back(s);
  }
  return result;
}

std::string trackingBenchmarkSummaryJson(const TrackingBenchmarkResult& result, std::uint64_t seed,
                                         const RunSettings& settings)
{
  YAML::Emitter out;
  beginSeededSummary(out, "benchmark --track", settings, seed);
  count(out, "motions", result.motions.motions.size());
  count(out, "redrawn", result.motions.redrawn);
  number(out, "speed_min_mm_s", result.envelope.speed_min * kMillimetre);
  number(out, "speed_max_mm_s", result.envelope.speed_max * kMillimetre);
  number(out, "duration_s", result.envelope.duration);
  key(out, "controllers") << YAML::BeginSeq;
  for (const TrackingStatistics& s : result.controllers)
  {
    out << YAML::BeginMap;
    key(out, "controller");
    text(out, s.controller);
    count(out, "motions", s.motions);
    count(out, "tracked", s.tracked);
    number(out, "steady_error_y_median_mm", s.y_median * kMillimetre);
    number(out, "steady_error_y_p90_mm", s.y_p90 * kMillimetre);
    number(out, "steady_error_median_mm", s.error_median * kMillimetre);
    number(out, "steady_error_p90_mm", s.error_p90 * kMillimetre);
    number(out, "steady_error_max_mm", s.error_max * kMillimetre);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  key(out, "runs");
  text(out, "runs.csv");
  out << YAML::EndMap;
  return io::emittedText(out);
}

std::string trackingBenchmarkMarkdown(const TrackingBenchmarkResult& result, std::uint64_t seed)
{
  std::ostringstream s;
  s << result.motions.motions.size() << " seeded motions of the square (seed " << seed << "; "
    << result.motions.redrawn << " redrawn with T out of reach or the square out of view), each in a direction "
    << "uniform on the sphere at " << fixed(result.envelope.speed_min * kMillimetre, 1) << "–"
    << fixed(result.envelope.speed_max * kMillimetre, 1) << " mm/s for " << fixed(result.envelope.duration, 1)
    << " s, the camera starting at rest at T. Steady state: the second half of the motion; errors over the "
       "motions tracked (the square seen in every image).\n\n";
  s << "| controller | tracked | along camera Y, median [mm] | p90 [mm] | 3-D, median [mm] | p90 [mm] | largest [mm] |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const TrackingStatistics& c : result.controllers)
    s << "| " << c.controller << " | " << c.tracked << " / " << c.motions << " | " << fixed(c.y_median * kMillimetre, 3)
      << " | " << fixed(c.y_p90 * kMillimetre, 3) << " | " << fixed(c.error_median * kMillimetre, 3) << " | "
      << fixed(c.error_p90 * kMillimetre, 3) << " | " << fixed(c.error_max * kMillimetre, 3) << " |\n";
  return s.str();
}

std::string formatTrackingBenchmarkCsv(const TrackingBenchmarkResult& result)
{
  std::string csv = "motion,controller,direction_x,direction_y,direction_z,speed_mm_s,tracked,steady_error_mm,"
                    "steady_error_y_mm,steady_error_max_mm,lost_samples\n";
  for (const TrackingRun& r : result.runs)
    csv += std::to_string(r.motion_index + 1) + "," + r.controller + "," + cell(r.direction.x()) + "," +
           cell(r.direction.y()) + "," + cell(r.direction.z()) + "," + cell(r.speed * kMillimetre) + "," +
           (r.tracked ? "true" : "false") + "," + cell(r.steady_error * kMillimetre) + "," +
           cell(r.steady_error_y * kMillimetre) + "," + cell(r.steady_error_max * kMillimetre) + "," +
           std::to_string(r.lost_samples) + "\n";
  return csv;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
