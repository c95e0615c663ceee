#include "fuzzy_visual_servo/learning/retraining.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "value_errors.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
using value_errors::text;
[[noreturn]] void fail(const RecordedSegment& segment, const std::string& message)
{
  throw std::invalid_argument(segment.describe() + ": " + message);
}

void requireArea(const RecordedSegment& segment, const TrajectorySample& s, double value, const char* field)
{
  if (!std::isfinite(value) || !(value > 0.0))
    fail(segment, "t = " + std::to_string(s.t) + ": " + field + ": " + text(value) + " is not a finite area > 0 [px^2]");
}

// Longest run of samples with consecutive t, for the message about a segment too short.
std::size_t longestConsecutiveRun(const std::vector<TrajectorySample>& samples)
{
  std::size_t longest = 0;
  std::size_t run = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    run = (i > 0 && samples[i].t == samples[i - 1].t + 1) ? run + 1 : 1;
    longest = std::max(longest, run);
  }
  return longest;
}

double recordedNumber(const io::Provenance& provenance, const std::string& key, double fallback,
                      const std::string& source)
{
  return io::numberParameter(provenance, key, source).value_or(fallback);
}

std::string startKey(std::size_t i)
{
  return "start_" + std::to_string(i);
}

}  // namespace

std::string RecordedSegment::describe() const
{
  std::string d = source + ", trial " + std::to_string(trial);
  if (!samples.empty())
    d += ", class " + std::to_string(trajectory_class);
  return d;
}

void refuseRepeatedSegments(const std::vector<RecordedSegment>& segments)
{
  for (std::size_t i = 0; i < segments.size(); ++i)
    for (std::size_t j = i + 1; j < segments.size(); ++j)
      if (!segments[i].samples.empty() && segments[i].samples == segments[j].samples)
        throw std::invalid_argument(segments[j].describe() + ": the same " +
                                    std::to_string(segments[j].samples.size()) + " samples as " +
                                    segments[i].describe() +
                                    " (the same run recorded or given twice); each run is learnt from once");
}

std::vector<RecordedSegment> splitIntoSegments(const std::vector<TrajectorySample>& samples, const std::string& source)
{
  std::vector<RecordedSegment> segments;
  for (const TrajectorySample& s : samples)
  {
    if (segments.empty() || segments.back().trial != s.trial || segments.back().trajectory_class != s.trajectory_class)
      segments.push_back(RecordedSegment{ source, s.trial, s.trajectory_class, {} });
    segments.back().samples.push_back(s);
  }
  return segments;
}

std::size_t countUpdates(const std::vector<TrajectorySample>& samples, std::size_t credit_delay)
{
  // Mirrors FmfnnTrainer::advance(): the areas it remembers are those of consecutive samples.
  std::size_t updates = 0;
  std::size_t consecutive_before = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    if (i > 0 && samples[i].t != samples[i - 1].t + 1)
      consecutive_before = 0;
    if (consecutive_before >= credit_delay)
      ++updates;
    ++consecutive_before;
  }
  return updates;
}

void requireMatchingClasses(const FmfnnSet& networks, const TrajectoryLibrary& library, const std::string& what)
{
  if (networks.size() != library.size())
    throw std::invalid_argument(what + " do not belong together: " + std::to_string(networks.size()) +
                                " networks for " + std::to_string(library.size()) + " trajectory classes");
  for (std::size_t i = 0; i < networks.size(); ++i)
    if (networks.deltaF3Keys()[i] != library.deltaF3Keys()[i])
      throw std::invalid_argument(what + " do not belong together: network " + std::to_string(i) + " has delta_f3 " +
                                  text(networks.deltaF3Keys()[i]) + " px^2/sample, trajectory class " +
                                  std::to_string(i) + " has delta_f3_at_d " + text(library.deltaF3Keys()[i]));
}

void validateSegments(const std::vector<RecordedSegment>& segments, const TrajectoryLibrary& library,
                      const LearningParameters& learning)
{
  learning.validate();
  if (segments.empty())
    throw std::invalid_argument("no D->T segment to retrain from: no trajectory samples were recorded");
  const std::size_t d = learning.credit_delay;
  for (const RecordedSegment& segment : segments)
  {
    if (segment.samples.empty())
      fail(segment, "empty D->T segment: the servo reached D->T but no trajectory sample of the trial was recorded");
    if (segment.trajectory_class >= library.size())
      fail(segment, "trajectory_class: " + std::to_string(segment.trajectory_class) + ", but the trajectory library has " +
                        std::to_string(library.size()) + " classes (0.." + std::to_string(library.size() - 1) + ")");
    const DesiredTrajectory& trajectory = library.trajectory(segment.trajectory_class);
    for (std::size_t i = 0; i < segment.samples.size(); ++i)
    {
      const TrajectorySample& s = segment.samples[i];
      if (s.trial != segment.trial || s.trajectory_class != segment.trajectory_class)
        fail(segment, "sample " + std::to_string(i) + " (t = " + std::to_string(s.t) + ") is of trial " +
                          std::to_string(s.trial) + ", class " + std::to_string(s.trajectory_class));
      if (i > 0 && s.t <= segment.samples[i - 1].t)
        fail(segment, "t: sample t = " + std::to_string(s.t) + " follows t = " + std::to_string(segment.samples[i - 1].t) +
                          "; samples must be in the order they were taken");
      requireArea(segment, s, s.f3, "f3");
      requireArea(segment, s, s.f3_reference, "f3_reference");
      // F3^R at the recorded time since the crossing of F3^D (learning trials: sample t).
      const double reference = trajectory.referenceSinceCrossing(s.time_since_d / library.samplePeriod());
      if (!std::isfinite(s.time_since_d) || !(std::abs(s.f3_reference - reference) <= 1e-9 * reference))
        fail(segment, "t = " + std::to_string(s.t) + ": f3_reference: " + text(s.f3_reference) + " px^2 is not F3^R " +
                          text(s.time_since_d) + " s after the crossing of F3^D, " + text(reference) +
                          " px^2, of class " + std::to_string(segment.trajectory_class) +
                          " of the trajectory library; the samples were recorded against another library");
    }
    if (countUpdates(segment.samples, d) == 0)
      fail(segment, "too short: " + std::to_string(segment.samples.size()) + " samples, at most " +
                        std::to_string(longestConsecutiveRun(segment.samples)) +
                        " of them consecutive, give no update of Eq. (11), which needs credit_delay + 1 = " +
                        std::to_string(d + 1) + " consecutive samples");
  }
}

RetrainingResult retrainOpenLoop(const FmfnnSet& initial, const TrajectoryLibrary& library,
                                 const std::vector<RecordedSegment>& segments, const LearningParameters& learning,
                                 const std::function<void(const SegmentReport&)>& progress)
{
  requireMatchingClasses(initial, library, "the table and the trajectory library");
  validateSegments(segments, library, learning);

  std::vector<std::unique_ptr<FmfnnTrainer>> trainers(library.size());
  RetrainingSummary summary;
  summary.segments_per_class.assign(library.size(), 0);
  // Squared error sums and sample counts of each class's first and last segment.
  std::vector<std::pair<double, std::size_t>> first(library.size(), { 0.0, 0 });
  std::vector<std::pair<double, std::size_t>> last(library.size(), { 0.0, 0 });
  std::size_t trial = 0;
  for (const RecordedSegment& segment : segments)
  {
    const std::size_t c = segment.trajectory_class;
    if (!trainers[c])
      trainers[c] = std::make_unique<FmfnnTrainer>(initial.network(c), library.trajectory(c), c,
                                                   library.samplePeriod(), learning);
    double squared = 0.0;
    for (const TrajectorySample& s : segment.samples)
    {
      // Segments of different bags may repeat a trial number; a number of its own keeps each
      // segment a trial of its own (FmfnnTrainer::replay() starts a trial when it changes).
      TrajectorySample record = s;
      record.trial = trial;
      trainers[c]->replay(record);
      squared += (s.f3_reference - s.f3) * (s.f3_reference - s.f3);
    }
    ++trial;

    SegmentReport report;
    report.source = segment.source;
    report.trial = segment.trial;
    report.trajectory_class = c;
    report.samples = segment.samples.size();
    report.updates = countUpdates(segment.samples, learning.credit_delay);
    // t increases strictly in a valid segment (validateSegments()); the span it covers less the
    // samples there are is what is missing.
    const double span = double(segment.samples.back().t) - double(segment.samples.front().t) + 1.0;
    report.missing = std::size_t(std::max(0.0, span - double(segment.samples.size())));
    report.rms_f3_error = std::sqrt(squared / double(report.samples));
    report.final_f3_error = std::abs(segment.samples.back().f3 - library.trajectory(c).f3_at_t);
    summary.samples += report.samples;
    summary.updates += report.updates;
    if (summary.segments_per_class[c]++ == 0)
      first[c] = { squared, report.samples };
    last[c] = { squared, report.samples };
    if (progress)
      progress(report);
    summary.segments.push_back(std::move(report));
  }

  auto pooledRms = [](const std::vector<std::pair<double, std::size_t>>& sums) {
    double squared = 0.0;
    std::size_t count = 0;
    for (const auto& [sum, n] : sums)
    {
      squared += sum;
      count += n;
    }
    return std::sqrt(squared / double(count));
  };
  summary.rms_f3_error_first = pooledRms(first);
  summary.rms_f3_error_last = pooledRms(last);

  FmfnnSet networks = initial;
  for (std::size_t c = 0; c < trainers.size(); ++c)
  {
    if (!trainers[c])
      continue;
    const Fmfnn& before = initial.network(c);
    const Fmfnn& after = trainers[c]->network();
    for (std::size_t i = 0; i < before.size(); ++i)
      summary.max_step_change =
          std::max(summary.max_step_change, std::abs(after.slope() * (after.weights()[i] - before.weights()[i])));
    networks.replaceNetwork(c, after);
  }
  return RetrainingResult{ std::move(networks), std::move(summary) };
}

LearningParameters recordedLearningParameters(const io::Provenance& provenance, const LearningParameters& fallback,
                                              const std::string& source)
{
  LearningParameters p = fallback;
  if (const std::optional<std::string> rule = io::textParameter(provenance, "learning_rule"))
  {
    try
    {
      p.rule = parseLearningRule(*rule);
    }
    catch (const std::invalid_argument&)
    {
      throw std::invalid_argument(io::parameterField(source, "learning_rule") + ": '" + *rule +
                                  "' is not printed, paper_sign or membership_weighted");
    }
  }
  p.eta = recordedNumber(provenance, "eta", p.eta, source);
  p.credit_delay = recordedCount(provenance, "credit_delay", p.credit_delay, source);
  return p;
}

std::size_t recordedCount(const io::Provenance& provenance, const std::string& key, std::size_t fallback,
                          const std::string& source)
{
  return io::countParameter(provenance, key, source).value_or(fallback);
}

FmfnnLayout recordedLayout(const io::Provenance& provenance, const FmfnnLayout& fallback, const std::string& source)
{
  FmfnnLayout layout = fallback;
  layout.rule_count = recordedCount(provenance, "rule_count", layout.rule_count, source);
  layout.lower_margin = recordedNumber(provenance, "lower_margin", layout.lower_margin, source);
  layout.upper_margin = recordedNumber(provenance, "upper_margin", layout.upper_margin, source);
  layout.spacing_ratio = recordedNumber(provenance, "spacing_ratio", layout.spacing_ratio, source);
  layout.set_point_step_fraction =
      recordedNumber(provenance, "set_point_step_fraction", layout.set_point_step_fraction, source);
  return layout;
}

double recordedSlope(const io::Provenance& provenance, double fallback, const std::string& source)
{
  return recordedNumber(provenance, "slope", fallback, source);
}

void recordStarts(const std::vector<Eigen::Vector3d>& starts, io::Provenance* provenance)
{
  for (std::size_t i = 0; i < starts.size(); ++i)
    provenance->parameters[startKey(i)] = io::formatDouble(starts[i].x()) + "," + io::formatDouble(starts[i].y()) +
                                          "," + io::formatDouble(starts[i].z());
}

std::vector<std::optional<Eigen::Vector3d>> recordedStarts(const io::Provenance& provenance, std::size_t classes,
                                                           const std::string& source)
{
  std::vector<std::optional<Eigen::Vector3d>> starts(classes);
  for (std::size_t i = 0; i < classes; ++i)
  {
    const std::string key = startKey(i);
    const std::optional<std::string> value = io::textParameter(provenance, key);
    if (!value)
      continue;
    const std::string field = io::parameterField(source, key);
    std::vector<std::string> parts;
    std::stringstream stream(*value);
    for (std::string part; std::getline(stream, part, ',');)
      parts.push_back(part);
    if (parts.size() != 3 || value->back() == ',')
      throw std::invalid_argument(field + ": '" + *value + "' is not a position x,y,z [m]");
    starts[i] = Eigen::Vector3d(io::parseRecordedNumber(parts[0], field), io::parseRecordedNumber(parts[1], field),
                                io::parseRecordedNumber(parts[2], field));
  }
  return starts;
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
