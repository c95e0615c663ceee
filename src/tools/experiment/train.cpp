// experiment train and learning-rules: desired trajectories from L1..L4 and FMFNN learning (Fig. 9).
#include <cmath>
#include <cstdio>

#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "subcommands.h"

namespace experiment_tool
{
namespace
{
/// The desired trajectories of the scenario's learning starts, one D (that of L1).
struct RecordedClasses
{
  std::vector<ex::LinearMoveRecording> recordings;
  fvs::learning::TrajectoryLibrary library;
  std::vector<Eigen::Vector3d> starts;
};

RecordedClasses recordClasses(ex::ExperimentRig& rig, bool print)
{
  std::vector<ex::LinearMoveRecording> classes =
      ex::sortByDeltaF3(ex::recordLinearMoves(rig, rig.scenario().points.learning_starts));
  fvs::learning::TrajectoryLibrary library = ex::makeLibrary(classes, rig.scenario().timing.visual_period);
  // Where each class's learning trials start: a servo at the class's speed from there reaches D
  // where the class's move did.
  std::vector<Eigen::Vector3d> starts = ex::trainingStarts(rig, library, rig.scenario().points.learning_starts.front());
  for (std::size_t c = 0; c < classes.size(); ++c)
  {
    const ex::LinearMoveRecording& r = classes[c];
    if (print)
      std::printf("train: class %zu, the move from (%.4f, %.4f, %.4f) m: passes D %.1f mm before T at %.1f mm/s, "
                  "delta_F3 at D %.2f px^2, F3^D %.1f px^2, F3^T %.1f px^2, %zu reference samples; trials start "
                  "%.1f mm before T at %.2f mm per sample\n",
                  c, r.start.x(), r.start.y(), r.start.z(), r.distance_to_target[r.index_of_d] * 1000.0,
                  r.speed_at_d * 1000.0, r.trajectory.delta_f3_at_d, r.trajectory.f3_at_d, r.trajectory.f3_at_t,
                  r.trajectory.size(), (starts[c] - rig.scenario().points.target).norm() * 1000.0,
                  ex::classApproachStep(rig, library, c) * 1000.0);
  }
  return { std::move(classes), std::move(library), std::move(starts) };
}

std::string percentList(const std::vector<double>& values)
{
  std::string s;
  for (double v : values)
    s += (s.empty() ? "" : " ") + std::to_string(v).substr(0, std::to_string(v).find('.') + 3);
  return s;
}

/// --config RULE:ETA:D, e.g. paper_sign:1e-6:3.
fvs::learning::LearningParameters parseRuleConfig(const std::string& text)
{
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ':');)
    parts.push_back(part);
  if (parts.size() != 3)
    throw fvs::tools::UsageError("--config: expected RULE:ETA:D, e.g. paper_sign:1e-6:3, got '" + text + "'");
  fvs::learning::LearningParameters p;
  char* end = nullptr;
  p.eta = std::strtod(parts[1].c_str(), &end);
  const bool eta_ok = !parts[1].empty() && *end == '\0';
  const long d = std::strtol(parts[2].c_str(), &end, 10);
  if (!eta_ok || parts[2].empty() || *end != '\0' || d < 0)
    throw fvs::tools::UsageError("--config: eta or credit delay is not a number in '" + text + "'");
  p.credit_delay = static_cast<std::size_t>(d);
  try
  {
    p.rule = fvs::learning::parseLearningRule(parts[0]);
    p.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError("--config " + text + ": " + e.what());
  }
  return p;
}
}  // namespace

TrainOutcome trainTables(const fvs::tools::Options& o, bool verbose)
{
  ex::TrainingOptions options;
  options.trials = trialCount(o, options.trials);
  options.layout.rule_count = o.count("--rules", options.layout.rule_count, 3);
  options.hold_samples = o.count("--hold", options.hold_samples, 1);
  const std::string date = fvs::tools::provenanceDate(o);
  const Outputs out(o, "train", { "--scenario", "--urdf" }, false);
  const fs::path tables_out = o.has("--tables-out") ? fs::path(o.get("--tables-out", "")) : out.folder();
  out.claimInFolder({ "initial_fmfnn.yaml", "trials.csv", "linear_moves.csv", "summary.json" });
  const std::string library_out = out.claim(tables_out / "trajectories.yaml");
  const std::string fmfnn_out = out.claim(tables_out / "fmfnn.yaml");
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;

  // The plant first, on a rig of its own (the training rig's images stay those of a run without
  // it): the command delay and the lag from the identification moves' commands against the
  // estimated distances, never the simulator's truth. Eq. (11)'s credit delay and rate follow from
  // it unless --credit-delay or --eta give them. The per-sample limits and the rotations' pole are
  // not identified: the robot's specification (here the scenario's).
  const double period = rig.scenario().timing.visual_period;
  const fvs::learning::PlantIdentification identified = fvs::learning::identifyPlant(
      ex::recordIdentificationMoves(*makeRig(o).rig, static_cast<std::size_t>(std::lround(40 * 0.16 / period)), 7),
      period, "experiment train's identification moves");
  fvs::Plant plant = rig.scenario().plant();
  plant.command_delay_samples = identified.command_delay_samples;
  plant.lag_pole = fvs::learning::recordedPole(identified.lag_pole);
  // The trials' law models what was identified, as it would on the robot (it predicts only on a
  // plant with more delay than the networks', control::learningTrialParameters).
  rig.setPlantModel(plant);
  if (verbose)
    std::printf("train: plant identified from the identification moves: %s; the tables record delay %d, lag pole %g 1/s\n",
              fvs::learning::describeIdentification(identified).c_str(), plant.command_delay_samples, plant.lag_pole);
  // The trials learn as on the networks' plant (its delay at most the paper's one sample: the
  // rest is predicted away, control::learningTrialParameters), or with --paper-trials on the
  // plant as it is.
  const bool paper_trials = o.has("--paper-trials");
  rig.setPredictiveTrials(!paper_trials);
  const int trial_delay = paper_trials ? plant.command_delay_samples : fvs::networkCommandDelay(plant);
  options.learning =
      fvs::tools::learningParametersFrom(o, fvs::learning::learningParametersFor(trial_delay, plant.lag_pole, period));
  const std::string trial_law = trial_delay == plant.command_delay_samples
                                    ? "the paper's law"
                                    : "the predictive law, the delay beyond " + std::to_string(trial_delay) +
                                          " sample(s) predicted away";
  if (verbose)
    std::printf("train: the trials run %s\n", trial_law.c_str());
  if (verbose)
    std::printf("train: Eq. (11) with credit delay %zu sample(s) (%s) and eta %g m/px^2 (%s)\n",
              options.learning.credit_delay, o.has("--credit-delay") ? "--credit-delay" : "from the plant",
              options.learning.eta, o.has("--eta") ? "--eta" : "from the plant");

  const RecordedClasses classes = recordClasses(rig, verbose);
  const fvs::learning::TrajectoryLibrary& library = classes.library;
  ex::TrainingResult result =
      ex::trainNetworks(rig, library, classes.starts, options, [&](const ex::TrialResult& t) {
        if (!verbose)
          return;
        const double f3_at_t = library.trajectory(t.trajectory_class).f3_at_t;
        std::printf("train: class %zu trial %zu: rms_f3_error %.1f px^2, final_f3_error %.1f px^2 (%.3f %% of F3^T); "
                    "frozen run after it: rms %.3f %% of F3^T\n",
                    t.trajectory_class, t.trial, t.rms_f3_error, t.final_f3_error, 100.0 * t.final_f3_error / f3_at_t,
                    t.evaluation ? 100.0 * t.evaluation->rms_f3_error / f3_at_t : NAN);
        std::fflush(stdout);
      });

  fvs::io::Provenance provenance;
  provenance.tool = "fuzzy_visual_servo/experiment train";
  provenance.scenario = fvs::tools::baseName(setup.scenario_file);
  provenance.date = date;
  fvs::io::Provenance library_provenance = provenance;
  library_provenance.setParameter("linear_move_acceleration", rig.scenario().motion.linear_move_acceleration);
  library_provenance.parameters["starts"] = "trial_starts";
  // Closed-loop retraining and the nodelet's learning trials servo from them.
  fvs::learning::recordStarts(classes.starts, &library_provenance);
  result.plant = identified;
  const fvs::learning::TrajectoryLibraryFile library_file{ "approach_l1_to_l4", library_provenance, library, plant };
  fvs::learning::recordTraining(options.layout, options.slope, options.learning, options.trials, &provenance);
  provenance.parameters["hold_samples"] = std::to_string(options.hold_samples);
  fvs::learning::recordRig(rig.recordingRig(), &provenance);  // what retrain checks a recording against
  std::vector<const std::vector<ex::ServoSample>*> trials;
  for (const ex::ClassTraining& c : result.classes)
    for (const ex::TrialResult& t : c.trials)
      trials.push_back(&t.samples);
  writeBag(out, library_file, library_out, rig.scenario(), trials);
  fs::create_directories(tables_out);
  fvs::learning::saveTrajectoryLibrary(library_file, library_out);
  fvs::learning::saveFmfnnSet({ "approach_fmfnn", provenance, result.networks }, fmfnn_out);
  // The networks before learning, which open-loop retraining from this run's bag starts from.
  out.write("initial_fmfnn.yaml",
            fvs::learning::formatFmfnnSet({ "approach_fmfnn_initial", provenance,
                                            fvs::learning::initialFmfnnSet(library, options.layout, options.slope) }));

  std::string csv;
  for (const ex::ClassTraining& c : result.classes)
    for (const ex::TrialResult& t : c.trials)
    {
      const std::vector<std::pair<std::string, std::string>> labels = {
        { "class", std::to_string(t.trajectory_class) }, { "trial", std::to_string(t.trial) }
      };
      csv += csv.empty() ? ex::formatSeriesCsv(t.samples, labels) : ex::formatSeriesCsvRows(t.samples, labels);
    }
  out.write("trials.csv", csv);
  out.write("linear_moves.csv", ex::formatLinearMovesCsv(classes.recordings));
  const ex::RunSettings settings = { { "trials", std::to_string(options.trials) },
                                     { "rule", fvs::learning::toString(options.learning.rule) },
                                     { "eta", fvs::io::formatDouble(options.learning.eta) },
                                     { "credit_delay", std::to_string(options.learning.credit_delay) },
                                     { "rules", std::to_string(options.layout.rule_count) },
                                     { "hold", std::to_string(options.hold_samples) },
                                     { "trials_law", trial_law },
                                     { "scenario", setup.scenario_file },
                                     { "tables_out", tables_out.string() } };
  out.write("summary.json", ex::trainingSummaryJson(result, classes.recordings, settings));
  TrainOutcome outcome{ fmfnn_out, library_out, identified, options.learning, result.trials_to_converge, 0.0 };
  for (std::size_t c = 0; c < result.classes.size(); ++c)
  {
    const std::vector<double> percent = ex::evaluationPercent(result.classes[c], library.trajectory(c).f3_at_t);
    if (!percent.empty())
      outcome.worst_final_rms_percent = std::max(outcome.worst_final_rms_percent, percent.back());
    if (verbose)
      std::printf("train: class %zu: frozen-run RMS [%% of F3^T] before and after each trial: %s; trials_to_converge %s\n",
                  c, percentList(percent).c_str(),
                  result.classes[c].trials_to_converge ? std::to_string(result.classes[c].trials_to_converge).c_str()
                                                       : "never");
  }
  if (verbose)
    std::printf("train: trials_to_converge %s; wrote %s, %s and %s\n",
                result.trials_to_converge ? std::to_string(result.trials_to_converge).c_str() : "never",
                fmfnn_out.c_str(), library_out.c_str(), (out.folder() / "summary.json").c_str());
  return outcome;
}

int train(const fvs::tools::Options& o)
{
  trainTables(o, true);
  return 0;
}

int learningRules(const fvs::tools::Options& o)
{
  const Outputs out(o, "learning-rules", { "--scenario", "--urdf" }, false);
  if (out.hasBag())
    throw fvs::tools::UsageError("--bag: learning-rules writes no runs");
  out.claimInFolder({ "summary.json", "learning_rules.md" });
  std::vector<std::string> configs = o.all("--config");
  if (configs.empty())
    configs = { // Eq. (11) as printed: every weight, the error of the current sample.
                "printed:1e-6:0", "printed:3e-7:0", "printed:3e-8:0",
                // ... with dF3/dlambda_i taken as Phi_i(F3(t)): every weight by its membership.
                "membership_weighted:2e-6:0",
                // The rules that fired, charged 0..3 samples back (3: the shipped tables).
                "paper_sign:1e-6:0", "paper_sign:1e-6:1", "paper_sign:1e-6:2", "paper_sign:1e-6:3",
                "membership_weighted:2e-6:2", "membership_weighted:2e-6:3" };
  std::vector<fvs::learning::LearningParameters> rules;
  for (const std::string& c : configs)
    rules.push_back(parseRuleConfig(c));
  ex::TrainingOptions options;
  options.trials = trialCount(o, 30);
  options.throw_on_failed_run = false;  // a rule that drives the camera away is a result here
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  const RecordedClasses classes = recordClasses(rig, false);
  std::vector<ex::RuleComparisonRow> rows;
  for (std::size_t i = 0; i < rules.size(); ++i)
  {
    options.learning = rules[i];
    ex::RuleComparisonRow row{ rules[i], ex::trainNetworks(rig, classes.library, classes.starts, options), {} };
    for (const fvs::learning::DesiredTrajectory& t : classes.library.trajectories())
      row.f3_at_t.push_back(t.f3_at_t);
    std::printf("learning-rules: %s: trials_to_converge %s\n", configs[i].c_str(),
                row.result.trials_to_converge ? std::to_string(row.result.trials_to_converge).c_str() : "never");
    std::fflush(stdout);
    rows.push_back(std::move(row));
  }
  // How one command shows in the area, for the full-speed class with the networks of Eq. (3):
  // the reason the error must be credited back (docs/paper_notes.md, Eq. 11).
  const std::size_t full_speed = classes.library.fullSpeedClass();
  const std::vector<double> response = ex::areaResponseToCommand(
      rig, classes.library, full_speed, classes.starts[full_speed],
      fvs::learning::initialFmfnnSet(classes.library, options.layout).network(full_speed), 3, 1e-3, 6);
  const ex::RunSettings settings = { { "trials", std::to_string(options.trials) }, { "scenario", setup.scenario_file } };
  writeSummaryAndTable(out, ex::ruleComparisonJson(rows, response, settings), ex::ruleComparisonMarkdown(rows, response),
                       "learning_rules.md");
  return 0;
}

}  // namespace experiment_tool
