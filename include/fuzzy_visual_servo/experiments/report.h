#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_REPORT_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_REPORT_H

#include <map>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "fuzzy_visual_servo/experiments/training.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// How an experiment was run, written into its summary as a JSON object of strings
/// (option name -> value as given or defaulted).
using RunSettings = std::map<std::string, std::string>;

/// CSV time series of one run, one row per visual sample: sample, time [s], phase, features
/// valid, ground-truth camera x, y, z [m] and yaw [rad], square centre [m], desired camera pose,
/// position error [m], F3, F3 equivalent, F3^R (empty when not training), delta_F3 [px^2],
/// Psi [m], estimated distance to T [m], estimated yaw and gaze errors [rad], commanded
/// increment dX1, dX2, dX3 [m], dX5 [rad]. Columns `labels` (name -> value) come first in every
/// row, e.g. the class and trial of a training run.
std::string formatSeriesCsv(const std::vector<ServoSample>& samples,
                            const std::vector<std::pair<std::string, std::string>>& labels = {});
/// The rows of formatSeriesCsv() without the header line.
std::string formatSeriesCsvRows(const std::vector<ServoSample>& samples,
                                const std::vector<std::pair<std::string, std::string>>& labels = {});

/// The desired trajectories as measured: start, sample, time [s], camera x, y, z [m], distance
/// to T [m], F3 [px^2], whether the sample is D and whether it is part of F3^R.
std::string formatLinearMovesCsv(const std::vector<LinearMoveRecording>& recordings);

/// summary.json of `experiment servo` (Fig. 10): per start `final_error_mm`,
/// `dt_path_error_mean_mm`, `dt_path_error_max_mm` (also `*_from_switch_mm`), `ad_path_ratio`,
/// `samples_to_arrive` (null when not arrived), `arrived`, `overshoot_mm`, `f3_rms_error_pct`,
/// `eq12_classes`, `eq12_weights`, `cap_bound_samples` and the name of its series file; the
/// worst of the first four over all starts. JSON (yaml-cpp's emitter in flow style,
/// double-quoted strings).
std::string servoSummaryJson(const std::vector<ServoRun>& runs, const std::vector<std::string>& series_files,
                             double f3_at_d, const RunSettings& settings);

/// summary.json of `experiment train` (Fig. 9): `trials_to_converge` (null when a class has
/// not converged), per trial the `rms_f3_error` over all classes, and per class its start, key,
/// F3^D, F3^T, speed at D, `trials_to_converge`, `rms_f3_error` and `final_f3_error` per trial.
std::string trainingSummaryJson(const TrainingResult& result, const std::vector<LinearMoveRecording>& classes,
                                const RunSettings& settings);

/// summary.json of `experiment track` (Fig. 11): `steady_state_error_mm` and its maximum over
/// the second half of the square's motion, `steady_state_error_y_mm` along the paper's camera Y
/// axis and `steady_state_error_axes_mm` along the optical axes, the camera start, the duration.
std::string trackingSummaryJson(const TrackingResult& result, const TrackingOptions& options,
                                const std::string& series_file, const RunSettings& settings);

/// The frozen evaluation runs of a class's training (the initial network first, then one per
/// trial) as RMS of F3^R(t) - F3(t) in % of F3^T.
std::vector<double> evaluationPercent(const ClassTraining& training, double f3_at_t);

/// summary.json of `experiment ablation`: a list `runs`, one per law x network x start, with
/// `law`, `network` and the fields of servoSummaryJson()'s runs.
std::string ablationSummaryJson(const std::vector<AblationRun>& rows, double f3_at_d, const RunSettings& settings);
/// The same as a Markdown table, one row per run.
std::string ablationMarkdown(const std::vector<AblationRun>& rows);

/// One learning rule trained on all classes, for `experiment learning-rules`.
struct RuleComparisonRow
{
  learning::LearningParameters learning;
  TrainingResult result;
  std::vector<double> f3_at_t;  ///< F3^T per class [px^2]
};
/// summary.json of `experiment learning-rules`: per rule its parameters, `trials_to_converge` and
/// per class the frozen runs' `rms_f3_error_pct`; `area_response_px2_per_mm`, the area change at
/// samples t, t + 1, ... after a change of the command of sample t (areaResponseToCommand()).
std::string ruleComparisonJson(const std::vector<RuleComparisonRow>& rows, const std::vector<double>& response,
                               const RunSettings& settings);
/// The same as a Markdown table, one row per rule (the worst class at each trial), and the
/// response below it.
std::string ruleComparisonMarkdown(const std::vector<RuleComparisonRow>& rows, const std::vector<double>& response);

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_REPORT_H
