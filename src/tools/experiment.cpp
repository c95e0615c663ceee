// experiment: the headless experiments of paper §5 on the same core objects as the nodelets
// (simulator -> feature extractor -> fuzzy estimator -> servo controller):
//   train — desired trajectories from L1..L4 and FMFNN learning (Fig. 9), writes the tables;
//   servo — from any start to T with the learnt tables (Fig. 10);
//   track — keeps T's relative pose to a square moving on a line (Fig. 11).
// Each writes summary.json and CSV time series into its output folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/ros/experiment_bag.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;
namespace fs = std::filesystem;

namespace
{
const char* const kUsage =
    "usage: experiment train [--trials N] [--rule printed|paper_sign|membership_weighted] [--eta X]\n"
    "                        [--credit-delay D] [--rules Q] [--hold N] [--date YYYY-MM-DD] [--tables-out DIR] [COMMON]\n"
    "       experiment learning-rules [--trials N] [--config RULE:ETA:D]... [COMMON]\n"
    "       experiment servo [--start x,y,z[,yaw]]... [--law L] [--network N] [LEARNT] [COMMON]\n"
    "       experiment track [--from x,y,z] [--to x,y,z] [--speed V] [--object-yaw RAD] [--camera x,y,z]\n"
    "                        [--law L] [--network N] [LEARNT] [COMMON]\n"
    "       experiment ablation [--start x,y,z[,yaw]]... [--networks N,N,...] [LEARNT] [COMMON]\n"
    "COMMON: [--out DIR] [--scenario FILE] [--urdf FILE] [--rules-dir DIR] [--bag OUT.bag]\n"
    "LEARNT: [--fmfnn FILE] [--trajectories FILE] [--laws-dir DIR]\n"
    "train records the linear moves L1..L4 -> T (one D, that of L1), trains one FMFNN per class for N trials\n"
    "  (default 10; Eq. 11 on the firing rules, d = 1 by default), each followed by a run with learning frozen,\n"
    "  and writes fmfnn.yaml and trajectories.yaml into --tables-out (default the output folder).\n"
    "  Deterministic: the same options give byte-identical tables.\n"
    "learning-rules trains with each --config (default: Eq. 11 as printed and the variants of docs/experiments.md)\n"
    "  side by side and writes one table; no tables are written.\n"
    "servo servos from each --start (default A1..A4 of the scenario) to T; positions in metres in the robot\n"
    "  frame, yaw in radians (default 0: looking along robot +X).\n"
    "track moves the square from --from to --to at --speed [m/s] with the camera starting at rest at --camera,\n"
    "  looking at it (default the scenario's tracking block, Fig. 11).\n"
    "ablation servos from each start with both laws and each of --networks (default learned,initial,constant:11).\n"
    "--law paper|predictive: the control law, law_<L>.yaml in --laws-dir (default the package's config/;\n"
    "  default law predictive).\n"
    "--network learned|initial|constant:MM: the learnt tables, Eq. (3)'s rules before learning, or every weight\n"
    "  commanding MM millimetres.\n"
    "Output: --out DIR (default a new runs/<subcommand>-<n>) gets summary.json and CSV time series\n"
    "  (train also initial_fmfnn.yaml, the networks before learning; ablation and learning-rules a Markdown\n"
    "  table); --bag OUT.bag also writes the runs with the topics record.launch records (features, estimate,\n"
    "  camera_motion, servo_state, trajectory_samples, ground_truth/*, reference_trajectories).\n"
    "Tables: --rules-dir DIR holds the estimator's yaw.yaml, pitch.yaml, range.yaml (default the package's\n"
    "  config/rules); --fmfnn and --trajectories default to config/rules/fmfnn.yaml, trajectories.yaml.\n";

const std::set<std::string> kCommon = { "--out", "--scenario", "--urdf", "--rules-dir", "--bag" };
// The servo's law files, for servo, track and ablation.
const std::set<std::string> kLaw = { "--laws-dir" };

std::set<std::string> with(std::set<std::string> a, const std::set<std::string>& b)
{
  a.insert(b.begin(), b.end());
  return a;
}

/// --out, or the first runs/<name>-<n> that does not exist yet.
fs::path outputFolder(const fvs::tools::Options& o, const std::string& name)
{
  fs::path out;
  if (o.has("--out"))
    out = o.get("--out", "");
  else
    for (int n = 1; out.empty() || fs::exists(out); ++n)
      out = fs::path("runs") / (name + "-" + std::to_string(n));
  fs::create_directories(out);
  return out;
}

void write(const fs::path& path, const std::string& text)
{
  fvs::io::writeFileAtomically(path.string(), text);
}

struct Setup
{
  std::string scenario_file;
  std::unique_ptr<ex::ExperimentRig> rig;
};

Setup makeRig(const fvs::tools::Options& o)
{
  Setup s;
  s.scenario_file = o.path("--scenario", "config/scenario_paper.yaml");
  const std::string dir = o.path("--rules-dir", "config/rules");
  const auto tables =
      fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(dir));
  s.rig = std::make_unique<ex::ExperimentRig>(fvs::sim::loadScenario(s.scenario_file),
                                              o.path("--urdf", "urdf/scara.urdf"), tables);
  return s;
}

/// The learnt networks with their trajectory library, and F3^D of its full-speed class, the
/// servo's switching threshold.
struct LearntTables
{
  std::string fmfnn_path, library_path;
  fvs::learning::FmfnnSetFile file;
  fvs::learning::TrajectoryLibraryFile library;
  double f3_at_d;
};

LearntTables loadLearntTables(const fvs::tools::Options& o)
{
  const std::string fmfnn = o.path("--fmfnn", "config/rules/fmfnn.yaml");
  const std::string library = o.path("--trajectories", "config/rules/trajectories.yaml");
  LearntTables t{ fmfnn, library, fvs::learning::loadFmfnnSet(fmfnn), fvs::learning::loadTrajectoryLibrary(library), 0.0 };
  fvs::learning::requireMatchingClasses(t.file.set, t.library.library, fmfnn + " and " + library);
  t.f3_at_d = t.library.library.fullSpeedF3AtD();
  return t;
}

/// The scenario's servo parameters with a law file's: law_<name>.yaml in --laws-dir (default the
/// package's config/).
fvs::control::ServoParameters lawParameters(const fvs::tools::Options& o, const ex::ExperimentRig& rig,
                                            double f3_at_d, const std::string& name)
{
  try
  {
    fvs::control::parseControlLaw(name);
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(std::string("--law: ") + e.what());
  }
  return fvs::control::applyLawFile(o.path("--laws-dir", "config") + "/law_" + name + ".yaml",
                                    rig.servoParameters(f3_at_d));
}

std::string defaultLaw()
{
  return fvs::control::toString(fvs::control::kDefaultLaw);
}

ex::NetworkChoice parseNetwork(const std::string& text)
{
  try
  {
    return ex::NetworkChoice::parse(text);
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(std::string("--network: ") + e.what());
  }
}

std::vector<std::pair<Eigen::Vector3d, double>> parseStarts(const fvs::tools::Options& o, const ex::ExperimentRig& rig)
{
  std::vector<std::pair<Eigen::Vector3d, double>> starts;
  for (const std::string& text : o.all("--start"))
  {
    const std::vector<double> v = fvs::tools::parseNumbers("--start", text);
    if (v.size() != 3 && v.size() != 4)
      throw fvs::tools::UsageError("--start: expected x,y,z[,yaw] in metres and radians, got '" + text + "'");
    starts.emplace_back(Eigen::Vector3d(v[0], v[1], v[2]), v.size() == 4 ? v[3] : 0.0);
  }
  if (starts.empty())
    for (const Eigen::Vector3d& a : rig.scenario().points.test_starts)
      starts.emplace_back(a, 0.0);
  return starts;
}

/// --bag for servo and track: the runs with the learnt tables' trajectory library.
template <class Runs>
void writeBag(const fvs::tools::Options& o, const LearntTables& learnt, Runs runs)
{
  fvs::bag_io::ExperimentBag bag(o.get("--bag", ""), learnt.library, learnt.library_path);
  runs(bag);
  bag.close();
  std::printf("wrote %s\n", o.get("--bag", "").c_str());
}

fvs::learning::LearningParameters learningOptions(const fvs::tools::Options& o)
{
  fvs::learning::LearningParameters p;
  try
  {
    p.rule = fvs::learning::parseLearningRule(o.get("--rule", "paper_sign"));
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(std::string("--rule: ") + e.what());
  }
  p.eta = o.number("--eta", p.eta);
  p.credit_delay = o.count("--credit-delay", p.credit_delay);
  try
  {
    p.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(e.what());
  }
  return p;
}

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

/// summary.json and a Markdown table into the output folder, the table also printed.
void writeSummaryAndTable(const fs::path& out, const std::string& summary, const std::string& table,
                          const std::string& table_file)
{
  write(out / "summary.json", summary);
  write(out / table_file, table);
  std::printf("%swrote %s and %s\n", table.c_str(), (out / "summary.json").c_str(), (out / table_file).c_str());
}

/// What servo and track run on: the rig, the learnt tables, the law and the networks chosen.
struct ServoSetup
{
  Setup setup;
  LearntTables learnt;
  std::string law;
  fvs::control::ServoParameters parameters;
  ex::NetworkChoice network;

  fvs::learning::FmfnnSet networks() const
  {
    return ex::chooseNetworks(network, learnt.file, learnt.library.library);
  }
  /// The run settings summary.json records.
  ex::RunSettings settings() const
  {
    return { { "scenario", setup.scenario_file }, { "fmfnn", learnt.fmfnn_path },
             { "trajectories", learnt.library_path }, { "law", law },
             { "network", network.name() } };
  }
};

ServoSetup makeServoSetup(const fvs::tools::Options& o)
{
  ServoSetup s{ makeRig(o), loadLearntTables(o), o.get("--law", defaultLaw()), {}, parseNetwork(o.get("--network", "learned")) };
  s.parameters = lawParameters(o, *s.setup.rig, s.learnt.f3_at_d, s.law);
  return s;
}

std::string percentList(const std::vector<double>& values)
{
  std::string s;
  for (double v : values)
    s += (s.empty() ? "" : " ") + std::to_string(v).substr(0, std::to_string(v).find('.') + 3);
  return s;
}

int train(const fvs::tools::Options& o)
{
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  ex::TrainingOptions options;
  options.trials = o.count("--trials", options.trials, 1);
  options.layout.rule_count = o.count("--rules", options.layout.rule_count, 1);
  options.hold_samples = o.count("--hold", options.hold_samples, 1);
  options.learning = learningOptions(o);
  const fs::path out = outputFolder(o, "train");
  const fs::path tables_out = o.has("--tables-out") ? fs::path(o.get("--tables-out", "")) : out;
  fs::create_directories(tables_out);

  const RecordedClasses classes = recordClasses(rig, true);
  const fvs::learning::TrajectoryLibrary& library = classes.library;
  const ex::TrainingResult result =
      ex::trainNetworks(rig, library, classes.starts, options, [&](const ex::TrialResult& t) {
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
  provenance.date = o.get("--date", fvs::tools::provenanceDate());
  fvs::io::Provenance library_provenance = provenance;
  library_provenance.setParameter("linear_move_acceleration", rig.scenario().motion.linear_move_acceleration);
  library_provenance.parameters["starts"] = "trial_starts";
  // Closed-loop retraining and the nodelet's learning trials servo from them.
  fvs::learning::recordStarts(classes.starts, &library_provenance);
  const fvs::learning::TrajectoryLibraryFile library_file{ "approach_l1_to_l4", library_provenance, library };
  fvs::learning::saveTrajectoryLibrary(library_file, (tables_out / "trajectories.yaml").string());
  fvs::learning::recordTraining(options.layout, options.slope, options.learning, options.trials, &provenance);
  provenance.parameters["hold_samples"] = std::to_string(options.hold_samples);
  fvs::learning::saveFmfnnSet({ "approach_fmfnn", provenance, result.networks }, (tables_out / "fmfnn.yaml").string());
  // The networks before learning, which open-loop retraining from this run's bag starts from.
  fvs::learning::saveFmfnnSet({ "approach_fmfnn_initial", provenance,
                                fvs::learning::initialFmfnnSet(library, options.layout, options.slope) },
                              (out / "initial_fmfnn.yaml").string());
  if (o.has("--bag"))
  {
    fvs::bag_io::ExperimentBag bag(o.get("--bag", ""), library_file, (tables_out / "trajectories.yaml").string());
    std::size_t trial = 0;
    for (const ex::ClassTraining& c : result.classes)
      for (const ex::TrialResult& t : c.trials)
        bag.writeRun(t.samples, ++trial);
    bag.close();
    std::printf("train: wrote %s\n", o.get("--bag", "").c_str());
  }

  std::string csv;
  for (const ex::ClassTraining& c : result.classes)
    for (const ex::TrialResult& t : c.trials)
    {
      const std::vector<std::pair<std::string, std::string>> labels = {
        { "class", std::to_string(t.trajectory_class) }, { "trial", std::to_string(t.trial) }
      };
      csv += csv.empty() ? ex::formatSeriesCsv(t.samples, labels) : ex::formatSeriesCsvRows(t.samples, labels);
    }
  write(out / "trials.csv", csv);
  write(out / "linear_moves.csv", ex::formatLinearMovesCsv(classes.recordings));
  const ex::RunSettings settings = { { "trials", std::to_string(options.trials) },
                                     { "rule", fvs::learning::toString(options.learning.rule) },
                                     { "eta", fvs::io::formatDouble(options.learning.eta) },
                                     { "credit_delay", std::to_string(options.learning.credit_delay) },
                                     { "rules", std::to_string(options.layout.rule_count) },
                                     { "hold", std::to_string(options.hold_samples) },
                                     { "scenario", setup.scenario_file },
                                     { "tables_out", tables_out.string() } };
  write(out / "summary.json", ex::trainingSummaryJson(result, classes.recordings, settings));
  for (std::size_t c = 0; c < result.classes.size(); ++c)
    std::printf("train: class %zu: frozen-run RMS [%% of F3^T] before and after each trial: %s; trials_to_converge %s\n",
                c, percentList(ex::evaluationPercent(result.classes[c], library.trajectory(c).f3_at_t)).c_str(),
                result.classes[c].trials_to_converge ? std::to_string(result.classes[c].trials_to_converge).c_str()
                                                     : "never");
  std::printf("train: trials_to_converge %s; wrote %s, %s and %s\n",
              result.trials_to_converge ? std::to_string(result.trials_to_converge).c_str() : "never",
              (tables_out / "fmfnn.yaml").c_str(), (tables_out / "trajectories.yaml").c_str(),
              (out / "summary.json").c_str());
  return 0;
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

int learningRules(const fvs::tools::Options& o)
{
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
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
  options.trials = o.count("--trials", 30, 1);
  options.throw_on_failed_run = false;  // a rule that drives the camera away is a result here
  const fs::path out = outputFolder(o, "learning-rules");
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

int servo(const fvs::tools::Options& o)
{
  const ServoSetup servo_setup = makeServoSetup(o);
  ex::ExperimentRig& rig = *servo_setup.setup.rig;
  const LearntTables& learnt = servo_setup.learnt;
  const std::vector<std::pair<Eigen::Vector3d, double>> starts = parseStarts(o, rig);
  // Refuse bad starts before anything runs or is written.
  for (const auto& [position, yaw] : starts)
    rig.placeCamera(position, yaw);

  const fs::path out = outputFolder(o, "servo");
  ex::ServoRunner runner(rig, servo_setup.networks(), learnt.library.library, servo_setup.parameters);
  ex::ServoRunOptions run_options;
  run_options.library = &learnt.library.library;
  std::vector<ex::ServoRun> runs;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < starts.size(); ++i)
  {
    runs.push_back(ex::runServo(runner, starts[i].first, starts[i].second, run_options));
    files.push_back("servo_" + std::to_string(i + 1) + ".csv");
    write(out / files.back(), ex::formatSeriesCsv(runs.back().samples));
    const ex::ServoMetrics& m = runs.back().metrics;
    std::printf("servo: start (%.4f, %.4f, %.4f) m yaw %.3f: %s after %zu samples (A->D %zu), final error %.3f mm, "
                "D->T path error mean %.3f mm max %.3f mm, overshoot %.3f mm, F3 RMS error %.2f %%, Eq. 12 classes "
                "%zu-%zu weight %.2f, A->D path ratio %.5f\n",
                starts[i].first.x(), starts[i].first.y(), starts[i].first.z(), starts[i].second,
                m.arrived ? "arrived" : "NOT arrived", m.arrived ? m.samples_to_arrive : runs.back().samples.size(),
                m.samples_a_to_d, m.final_error * 1000.0, m.dt_path_error_mean * 1000.0, m.dt_path_error_max * 1000.0,
                m.overshoot * 1000.0, m.f3_rms_error_pct, m.eq12.lower, m.eq12.upper, m.eq12.upper_weight,
                m.ad_path_ratio);
  }
  write(out / "summary.json", ex::servoSummaryJson(runs, files, learnt.f3_at_d, servo_setup.settings()));
  std::printf("servo: wrote %s\n", (out / "summary.json").c_str());
  if (o.has("--bag"))
    writeBag(o, learnt, [&](fvs::bag_io::ExperimentBag& bag) {
      for (std::size_t i = 0; i < runs.size(); ++i)
        bag.writeRun(runs[i].samples, i + 1);
    });
  bool all = true;
  for (const ex::ServoRun& r : runs)
    all = all && r.metrics.arrived;
  return all ? 0 : 1;
}

int ablation(const fvs::tools::Options& o)
{
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  const LearntTables learnt = loadLearntTables(o);
  std::vector<ex::NetworkChoice> networks;
  for (const std::string& text : o.has("--networks") ? [&] {
         std::vector<std::string> items;
         std::stringstream stream(o.get("--networks", ""));
         for (std::string item; std::getline(stream, item, ',');)
           items.push_back(item);
         return items;
       }()
                                                     : std::vector<std::string>{ "learned", "initial", "constant:11" })
    networks.push_back(parseNetwork(text));
  const std::vector<std::pair<Eigen::Vector3d, double>> starts = parseStarts(o, rig);
  for (const auto& [position, yaw] : starts)
    rig.placeCamera(position, yaw);
  std::vector<fvs::control::ServoParameters> laws;
  for (const char* law : { "paper", "predictive" })
    laws.push_back(lawParameters(o, rig, learnt.f3_at_d, law));
  const fs::path out = outputFolder(o, "ablation");
  const std::vector<ex::AblationRun> rows =
      ex::runAblation(rig, laws, networks, starts, learnt.file, learnt.library.library);
  const ex::RunSettings settings = { { "scenario", setup.scenario_file },
                                     { "fmfnn", learnt.fmfnn_path },
                                     { "trajectories", learnt.library_path } };
  writeSummaryAndTable(out, ex::ablationSummaryJson(rows, learnt.f3_at_d, settings), ex::ablationMarkdown(rows),
                       "ablation.md");
  return 0;
}

int track(const fvs::tools::Options& o)
{
  const ServoSetup servo_setup = makeServoSetup(o);
  ex::ExperimentRig& rig = *servo_setup.setup.rig;
  const LearntTables& learnt = servo_setup.learnt;
  ex::TrackingOptions options = ex::TrackingOptions::fromScenario(rig.scenario());
  if (o.has("--from"))
    options.object_start = fvs::tools::parsePoint("--from", o.get("--from", ""));
  if (o.has("--to"))
    options.object_end = fvs::tools::parsePoint("--to", o.get("--to", ""));
  if (o.has("--camera"))
    options.camera_start = fvs::tools::parsePoint("--camera", o.get("--camera", ""));
  options.speed = o.number("--speed", options.speed);
  if (!(options.speed > 0.0) || !std::isfinite(options.speed))
    throw fvs::tools::UsageError("--speed: must be positive [m/s]");
  options.object_yaw = o.number("--object-yaw", options.object_yaw);

  const ex::TrackingResult result = ex::runTracking(rig, servo_setup.networks(), learnt.library.library, servo_setup.parameters, options);
  const fs::path out = outputFolder(o, "track");
  write(out / "track.csv", ex::formatSeriesCsv(result.samples));
  write(out / "summary.json", ex::trackingSummaryJson(result, options, "track.csv", servo_setup.settings()));
  if (o.has("--bag"))
    writeBag(o, learnt, [&](fvs::bag_io::ExperimentBag& bag) { bag.writeRun(result.samples, 1); });
  std::printf("track: square from (%.4f, %.4f, %.4f) to (%.4f, %.4f, %.4f) m at %.1f mm/s, law %s, network %s: "
              "steady-state error %.3f mm (max %.3f mm over %zu samples), along the camera's Y axis %.3f mm; wrote %s\n",
              options.object_start.x(), options.object_start.y(), options.object_start.z(), options.object_end.x(),
              options.object_end.y(), options.object_end.z(), options.speed * 1000.0, servo_setup.law.c_str(),
              servo_setup.network.name().c_str(), result.steady_state_error * 1000.0, result.steady_state_error_max * 1000.0,
              result.steady_state_samples, result.steadyStateErrorY() * 1000.0, (out / "summary.json").c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  return fvs::tools::runTool("experiment", kUsage, [&] {
    if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h"))
    {
      std::cout << kUsage;
      return 0;
    }
    if (argc < 2)
      throw fvs::tools::UsageError("missing subcommand (train, learning-rules, servo, track or ablation)");
    const std::string command = argv[1];
    const std::set<std::string> learnt = { "--fmfnn", "--trajectories" };
    const auto options = [&](const std::set<std::string>& valued) {
      fvs::tools::Options o(argc - 1, argv + 1, valued);
      if (!o.positional().empty())
        throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
      return o;
    };
    if (command == "train")
      return train(options(with(kCommon, { "--trials", "--rule", "--eta", "--credit-delay", "--rules", "--hold",
                                           "--date", "--tables-out" })));
    if (command == "learning-rules")
      return learningRules(options(with(kCommon, { "--trials", "--config" })));
    if (command == "servo")
      return servo(options(with(with(with(kCommon, learnt), kLaw), { "--start", "--law", "--network" })));
    if (command == "ablation")
      return ablation(options(with(with(with(kCommon, learnt), kLaw), { "--start", "--networks" })));
    if (command == "track")
      return track(options(with(with(with(kCommon, learnt), kLaw),
                                 { "--from", "--to", "--speed", "--object-yaw", "--camera", "--law", "--network" })));
    throw fvs::tools::UsageError("unknown subcommand '" + command +
                                 "' (train, learning-rules, servo, track or ablation)");
  });
}
