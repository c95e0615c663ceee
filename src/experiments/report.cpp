#include "fuzzy_visual_servo/experiments/report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "report_support.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
using namespace report_support;

std::string formatSeriesCsvRows(const std::vector<ServoSample>& samples,
                                const std::vector<std::pair<std::string, std::string>>& labels)
{
  std::ostringstream out;
  const std::string prefix = labelColumns(labels, false);
  for (const ServoSample& s : samples)
  {
    const control::ServoStatus& st = s.status;
    out << prefix << s.index << "," << cell(s.time) << "," << control::phaseName(st.phase) << ","
        << (s.features_valid ? 1 : 0) << "," << cell(s.camera.position.x()) << "," << cell(s.camera.position.y())
        << "," << cell(s.camera.position.z()) << "," << cell(s.camera.yaw) << "," << cell(s.object_centre.x()) << ","
        << cell(s.object_centre.y()) << "," << cell(s.object_centre.z()) << "," << cell(s.desired.position.x())
        << "," << cell(s.desired.position.y()) << "," << cell(s.desired.position.z()) << ","
        << cell(s.desired.yaw) << "," << cell(s.positionError()) << "," << cell(st.f3) << ","
        << cell(st.f3_equivalent) << "," << (s.f3_reference ? cell(*s.f3_reference) : std::string()) << ","
        << cell(st.delta_f3) << "," << cell(st.approach_step) << "," << cell(st.position_error) << ","
        << cell(st.yaw_error) << "," << cell(st.gaze_error) << "," << cell(s.command.translation.x()) << ","
        << cell(s.command.translation.y()) << "," << cell(s.command.translation.z()) << ","
        << cell(s.command.rotation.y()) << "," << cell(s.camera.pitch) << "," << cell(s.camera.roll) << ","
        << cell(s.desired.pitch) << "," << cell(s.desired.roll) << "," << cell(s.estimate.alpha) << ","
        << cell(s.estimate.gamma) << "," << cell(s.command.rotation.x()) << "," << cell(s.command.rotation.z())
        << "\n";
  }
  return out.str();
}

std::string formatSeriesCsv(const std::vector<ServoSample>& samples,
                            const std::vector<std::pair<std::string, std::string>>& labels)
{
  return labelColumns(labels, true) +
         "sample,time,phase,features_valid,camera_x,camera_y,camera_z,camera_yaw,object_x,object_y,object_z,"
         "desired_x,desired_y,desired_z,desired_yaw,position_error,f3,f3_equivalent,f3_reference,delta_f3,"
         "approach_step,estimated_distance_to_t,yaw_error,gaze_error,dx1,dx2,dx3,dx5,camera_pitch,camera_roll,"
         "desired_pitch,desired_roll,pitch_error,roll_error,dx4,dx6\n" +
         formatSeriesCsvRows(samples, labels);
}

std::string formatLinearMovesCsv(const std::vector<LinearMoveRecording>& recordings)
{
  std::ostringstream out;
  out << "start_x,start_y,start_z,sample,time,camera_x,camera_y,camera_z,distance_to_t,f3,is_d,in_reference\n";
  for (const LinearMoveRecording& r : recordings)
    for (std::size_t k = 0; k < r.f3.size(); ++k)
    {
      const bool in_reference = k >= r.index_of_d && k < r.index_of_d + r.trajectory.size();
      out << cell(r.start.x()) << "," << cell(r.start.y()) << "," << cell(r.start.z()) << "," << k << ","
          << cell(r.time[k]) << "," << cell(r.camera[k].x()) << "," << cell(r.camera[k].y()) << ","
          << cell(r.camera[k].z()) << "," << cell(r.distance_to_target[k]) << "," << cell(r.f3[k]) << ","
          << (k == r.index_of_d ? 1 : 0) << "," << (in_reference ? 1 : 0) << "\n";
    }
  return out.str();
}

namespace
{
/// The fields of one servo's metrics, inside an open map.
void runMetrics(YAML::Emitter& out, const ServoRun& run)
{
  const ServoMetrics& m = run.metrics;
  vector3(out, "start", run.start);
  number(out, "start_yaw", run.start_yaw);
  number(out, "start_pitch", run.start_pitch);
  number(out, "start_roll", run.start_roll);
  key(out, "arrived") << m.arrived;
  optionalCount(out, "samples_to_arrive", m.arrived ? m.samples_to_arrive : 0);
  count(out, "samples_a_to_d", m.samples_a_to_d);
  number(out, "final_error_mm", m.final_error * kMillimetre);
  number(out, "final_yaw_error_deg", m.final_yaw_error * 180.0 / M_PI);
  number(out, "final_angle_error_deg", m.finalAngleError() * 180.0 / M_PI);
  number(out, "dt_path_error_mean_mm", m.dt_path_error_mean * kMillimetre);
  number(out, "dt_path_error_max_mm", m.dt_path_error_max * kMillimetre);
  number(out, "ad_path_ratio", m.ad_path_ratio);
  vector3(out, "d", m.d);
  vector3(out, "t", m.t);
  vector3(out, "d_switch", m.d_switch);
  number(out, "dt_path_error_mean_from_switch_mm", m.dt_path_error_mean_from_switch * kMillimetre);
  number(out, "dt_path_error_max_from_switch_mm", m.dt_path_error_max_from_switch * kMillimetre);
  number(out, "overshoot_mm", m.overshoot * kMillimetre);
  number(out, "f3_rms_error_pct", m.f3_rms_error_pct);
  count(out, "f3_reference_samples", m.f3_reference_samples);
  key(out, "eq12_classes") << YAML::Flow << YAML::BeginSeq << static_cast<unsigned long long>(m.eq12.lower)
                           << static_cast<unsigned long long>(m.eq12.upper) << YAML::EndSeq;
  key(out, "eq12_weights");
  io::emitDoubles(out, { 1.0 - m.eq12.upper_weight, m.eq12.upper_weight });
  count(out, "cap_bound_samples", m.cap_bound_samples);
  number(out, "largest_translation_command_mm", m.largest_translation_command * kMillimetre);
  number(out, "largest_rotation_command_deg", m.largest_rotation_command * 180.0 / M_PI);
  count(out, "saturated_commands", run.saturated_commands);
  count(out, "lost_samples", m.lost_samples);
  key(out, "final_phase");
  text(out, control::phaseName(m.final_phase));
  key(out, "camera_faults") << YAML::BeginMap;
  count(out, "exposures", run.faults.exposures);
  count(out, "delivered", run.faults.delivered);
  count(out, "dropped", run.faults.dropped);
  count(out, "repeated", run.faults.repeated);
  count(out, "occluded", run.faults.occluded);
  count(out, "samples_without_image", m.samples_without_image);
  out << YAML::EndMap;
}
}  // namespace

std::string servoSummaryJson(const std::vector<ServoRun>& runs, const std::vector<std::string>& series_files,
                             double f3_at_d, const RunSettings& settings)
{
  YAML::Emitter out;
  configureForJson(out);
  out << YAML::BeginMap;
  settingsBlock(out, "servo", settings);
  number(out, "f3_at_d", f3_at_d);
  bool all_arrived = true;
  double worst_final = 0.0, worst_mean = 0.0, worst_max = 0.0, worst_ratio = 0.0;
  key(out, "runs") << YAML::BeginSeq;
  for (std::size_t i = 0; i < runs.size(); ++i)
  {
    const ServoMetrics& m = runs[i].metrics;
    out << YAML::BeginMap;
    runMetrics(out, runs[i]);
    if (i < series_files.size())
    {
      key(out, "series");
      text(out, series_files[i]);
    }
    out << YAML::EndMap;
    all_arrived = all_arrived && m.arrived;
    worst_final = std::max(worst_final, m.final_error);
    worst_mean = std::max(worst_mean, m.dt_path_error_mean);
    worst_max = std::max(worst_max, m.dt_path_error_max);
    worst_ratio = std::max(worst_ratio, m.ad_path_ratio);
  }
  out << YAML::EndSeq;
  key(out, "worst") << YAML::BeginMap;
  key(out, "all_arrived") << all_arrived;
  number(out, "final_error_mm", worst_final * kMillimetre);
  number(out, "dt_path_error_mean_mm", worst_mean * kMillimetre);
  number(out, "dt_path_error_max_mm", worst_max * kMillimetre);
  number(out, "ad_path_ratio", worst_ratio);
  out << YAML::EndMap << YAML::EndMap;
  return io::emittedText(out);
}

std::vector<double> evaluationPercent(const ClassTraining& training, double f3_at_t)
{
  std::vector<double> pct;
  if (training.initial_evaluation)
    pct.push_back(100.0 * training.initial_evaluation->rms_f3_error / f3_at_t);
  for (const TrialResult& t : training.trials)
    if (t.evaluation)
      pct.push_back(100.0 * t.evaluation->rms_f3_error / f3_at_t);
  return pct;
}

std::string trainingSummaryJson(const TrainingResult& result, const std::vector<LinearMoveRecording>& classes,
                                const RunSettings& settings)
{
  YAML::Emitter out;
  configureForJson(out);
  out << YAML::BeginMap;
  settingsBlock(out, "train", settings);
  optionalCount(out, "trials_to_converge", result.trials_to_converge);
  if (result.plant)
  {
    key(out, "plant") << YAML::BeginMap;
    number(out, "visual_period_s", result.plant->visual_period);
    count(out, "command_delay_samples", static_cast<std::size_t>(result.plant->command_delay_samples));
    number(out, "lag_pole_per_s", result.plant->lag_pole);
    number(out, "gain", result.plant->gain);
    number(out, "residual", result.plant->residual);
    count(out, "transitions", result.plant->transitions);
    out << YAML::EndMap;
  }
  const std::size_t trials = result.classes.empty() ? 0 : result.classes.front().trials.size();
  std::vector<double> overall;
  for (std::size_t t = 0; t < trials; ++t)
  {
    double squared = 0.0;
    for (const ClassTraining& c : result.classes)
      squared += c.trials[t].rms_f3_error * c.trials[t].rms_f3_error;
    overall.push_back(std::sqrt(squared / static_cast<double>(result.classes.size())));
  }
  key(out, "rms_f3_error");
  io::emitDoubles(out, overall);
  key(out, "classes") << YAML::BeginSeq;
  for (std::size_t c = 0; c < result.classes.size(); ++c)
  {
    const ClassTraining& training = result.classes[c];
    const LinearMoveRecording& r = classes.at(c);
    std::vector<double> rms, final_error;
    for (const TrialResult& t : training.trials)
    {
      rms.push_back(t.rms_f3_error);
      final_error.push_back(t.final_f3_error);
    }
    out << YAML::BeginMap;
    count(out, "class", c);
    vector3(out, "start", r.start);
    number(out, "delta_f3_at_d", r.trajectory.delta_f3_at_d);
    number(out, "f3_at_d", r.trajectory.f3_at_d);
    number(out, "f3_at_t", r.trajectory.f3_at_t);
    number(out, "speed_at_d_mm_s", r.speed_at_d * kMillimetre);
    vector3(out, "d", r.camera.at(r.index_of_d));
    count(out, "reference_samples", r.trajectory.size());
    optionalCount(out, "trials_to_converge", training.trials_to_converge);
    key(out, "rms_f3_error");
    io::emitDoubles(out, rms);
    key(out, "final_f3_error");
    io::emitDoubles(out, final_error);
    // Fig. 9 as the paper means it: the run after each trial with learning frozen, the first
    // element the network of Eq. (3) before any trial.
    key(out, "rms_f3_error_pct");
    io::emitDoubles(out, evaluationPercent(training, r.trajectory.f3_at_t));
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return io::emittedText(out);
}

std::string trackingSummaryJson(const TrackingResult& result, const TrackingOptions& options,
                                const std::string& series_file, const RunSettings& settings)
{
  YAML::Emitter out;
  configureForJson(out);
  out << YAML::BeginMap;
  settingsBlock(out, "track", settings);
  vector3(out, "object_start", options.object_start);
  vector3(out, "object_end", options.object_end);
  number(out, "speed", options.speed);
  number(out, "object_yaw", options.object_yaw);
  vector3(out, "camera_start", result.camera_start);
  number(out, "camera_start_yaw", result.camera_start_yaw);
  number(out, "motion_duration", result.motion_duration);
  number(out, "steady_state_error_mm", result.steady_state_error * kMillimetre);
  number(out, "steady_state_error_max_mm", result.steady_state_error_max * kMillimetre);
  number(out, "steady_state_error_y_mm", result.steadyStateErrorY() * kMillimetre);
  vector3(out, "steady_state_error_axes_mm", result.steady_state_error_axes * kMillimetre);
  count(out, "steady_state_samples", result.steady_state_samples);
  count(out, "lost_samples", result.lost_samples);
  key(out, "series");
  text(out, series_file);
  out << YAML::EndMap;
  return io::emittedText(out);
}

std::string ablationSummaryJson(const std::vector<AblationRun>& rows, double f3_at_d, const RunSettings& settings)
{
  YAML::Emitter out;
  configureForJson(out);
  out << YAML::BeginMap;
  settingsBlock(out, "ablation", settings);
  number(out, "f3_at_d", f3_at_d);
  key(out, "runs") << YAML::BeginSeq;
  for (const AblationRun& row : rows)
  {
    out << YAML::BeginMap;
    key(out, "law");
    text(out, control::toString(row.law));
    key(out, "network");
    text(out, row.network.name());
    runMetrics(out, row.run);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return io::emittedText(out);
}

namespace
{
}  // namespace

std::string ablationMarkdown(const std::vector<AblationRun>& rows)
{
  std::ostringstream out;
  out << "| law | network | start [cm] | samples to arrive | final error [mm] | D->T path error mean / max from D "
         "[mm] | ... from the switching image [mm] | overshoot [mm] | F3 RMS error [% of F3^T] | Eq. (12) classes, "
         "weights | cap bound [samples] |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const AblationRun& row : rows)
  {
    const ServoMetrics& m = row.run.metrics;
    out << "| " << control::toString(row.law) << " | " << row.network.name() << " | (" << fixed(row.run.start.x() * 100, 2)
        << ", " << fixed(row.run.start.y() * 100, 2) << ", " << fixed(row.run.start.z() * 100, 2) << ") | "
        << (m.arrived ? std::to_string(m.samples_to_arrive) : std::string("not arrived")) << " | "
        << fixed(m.final_error * kMillimetre, 3) << " | " << fixed(m.dt_path_error_mean * kMillimetre, 3) << " / "
        << fixed(m.dt_path_error_max * kMillimetre, 3) << " | "
        << fixed(m.dt_path_error_mean_from_switch * kMillimetre, 3) << " / "
        << fixed(m.dt_path_error_max_from_switch * kMillimetre, 3) << " | " << fixed(m.overshoot * kMillimetre, 3)
        << " | " << fixed(m.f3_rms_error_pct, 2) << " | " << m.eq12.lower << "–" << m.eq12.upper << ", "
        << fixed(1.0 - m.eq12.upper_weight, 2) << "/" << fixed(m.eq12.upper_weight, 2) << " | "
        << m.cap_bound_samples << " |\n";
  }
  return out.str();
}

std::string ruleComparisonJson(const std::vector<RuleComparisonRow>& rows, const std::vector<double>& response,
                               const RunSettings& settings)
{
  YAML::Emitter out;
  configureForJson(out);
  out << YAML::BeginMap;
  settingsBlock(out, "learning-rules", settings);
  std::vector<double> per_mm;
  for (double r : response)
    per_mm.push_back(r / kMillimetre);
  key(out, "area_response_px2_per_mm");
  io::emitDoubles(out, per_mm);
  key(out, "rules") << YAML::BeginSeq;
  for (const RuleComparisonRow& row : rows)
  {
    out << YAML::BeginMap;
    key(out, "rule");
    text(out, learning::toString(row.learning.rule));
    number(out, "eta", row.learning.eta);
    count(out, "credit_delay", row.learning.credit_delay);
    optionalCount(out, "trials_to_converge", row.result.trials_to_converge);
    key(out, "classes") << YAML::BeginSeq;
    for (std::size_t c = 0; c < row.result.classes.size(); ++c)
    {
      out << YAML::BeginMap;
      count(out, "class", c);
      optionalCount(out, "trials_to_converge", row.result.classes[c].trials_to_converge);
      key(out, "rms_f3_error_pct");
      io::emitDoubles(out, evaluationPercent(row.result.classes[c], row.f3_at_t[c]));
      key(out, "failure");
      if (row.result.classes[c].failure.empty())
        out << YAML::Null;
      else
        text(out, row.result.classes[c].failure);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return io::emittedText(out);
}

std::string ruleComparisonMarkdown(const std::vector<RuleComparisonRow>& rows, const std::vector<double>& response)
{
  std::ostringstream out;
  out << "| rule | eta [m/px^2] | credit delay d | trials_to_converge | RMS of the frozen run, worst class [% of F3^T]: "
         "before, trial 1, 5, 10, last |\n|---|---|---|---|---|\n";
  for (const RuleComparisonRow& row : rows)
  {
    std::vector<double> worst;
    std::size_t failed = 0;
    for (std::size_t c = 0; c < row.result.classes.size(); ++c)
    {
      failed += row.result.classes[c].failure.empty() ? 0 : 1;
      const std::vector<double> pct = evaluationPercent(row.result.classes[c], row.f3_at_t[c]);
      worst.resize(std::max(worst.size(), pct.size()), 0.0);
      for (std::size_t i = 0; i < pct.size(); ++i)
        worst[i] = std::max(worst[i], pct[i]);
    }
    const auto at = [&](std::size_t i) { return i < worst.size() ? fixed(worst[i], 2) : std::string("–"); };
    out << "| " << learning::toString(row.learning.rule) << " | " << io::formatDouble(row.learning.eta) << " | "
        << (row.learning.rule == learning::LearningRule::Printed ? std::string("(every weight)")
                                                                 : std::to_string(row.learning.credit_delay))
        << " | " << (row.result.trials_to_converge ? std::to_string(row.result.trials_to_converge) : std::string("never"))
        << " | " << at(0) << ", " << at(1) << ", " << at(5) << ", " << at(10) << ", "
        << (worst.empty() ? std::string("–") : fixed(worst.back(), 2))
        << (failed ? " (" + std::to_string(failed) + " classes: the camera no longer reached T, training ended)" : "")
        << " |\n";
  }
  out << "\nArea change at samples t, t+1, ... after 1 mm more command at sample t [px^2]:";
  for (double r : response)
    out << " " << fixed(r / kMillimetre, 1);
  out << "\n";
  return out.str();
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
