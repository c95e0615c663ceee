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

#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "experiment_bag.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;
namespace fs = std::filesystem;

namespace
{
const char* const kUsage =
    "usage: experiment train [--trials N] [--rule paper_sign|membership_weighted] [--eta X] [--credit-delay D]\n"
    "                        [--rules Q] [--hold N] [--date YYYY-MM-DD] [--tables-out DIR] [COMMON]\n"
    "       experiment servo [--start x,y,z[,yaw]]... [--fmfnn FILE] [--trajectories FILE] [COMMON]\n"
    "       experiment track [--from x,y,z] [--to x,y,z] [--speed V] [--object-yaw RAD] [--predict-target]\n"
    "                        [--fmfnn FILE] [--trajectories FILE] [COMMON]\n"
    "COMMON: [--out DIR] [--scenario FILE] [--urdf FILE] [--rules-dir DIR] [--bag OUT.bag]\n"
    "train records the linear moves L1..L4 -> T, trains one FMFNN per class for N trials (default 10;\n"
    "  Eq. 11 with d = 1 by default) and writes fmfnn.yaml and trajectories.yaml into --tables-out (default\n"
    "  the output folder). Deterministic: the same options give byte-identical tables.\n"
    "servo servos from each --start (default A1..A4 of the scenario) to T; positions in metres in the robot\n"
    "  frame, yaw in radians (default 0: looking along robot +X).\n"
    "track moves the square from --from to --to at --speed [m/s] (default the scenario's tracking block,\n"
    "  Fig. 11) with the camera starting at T relative to it; --predict-target lets the controller\n"
    "  predict the square's motion and aim where T will be.\n"
    "Output: --out DIR (default a new runs/<subcommand>-<n>) gets summary.json and CSV time series\n"
    "  (train also initial_fmfnn.yaml, the networks before learning); --bag OUT.bag also writes the runs\n"
    "  with the topics record.launch records (features, estimate, camera_motion, servo_state,\n"
    "  trajectory_samples, ground_truth/*, reference_trajectories).\n"
    "Tables: --rules-dir DIR holds the estimator's yaw.yaml, pitch.yaml, range.yaml (default the package's\n"
    "  config/rules); --fmfnn and --trajectories default to config/rules/fmfnn.yaml, trajectories.yaml.\n";

const std::set<std::string> kCommon = { "--out", "--scenario", "--urdf", "--rules-dir", "--bag" };

std::set<std::string> with(std::set<std::string> a, const std::set<std::string>& b)
{
  a.insert(b.begin(), b.end());
  return a;
}

std::vector<double> parseNumbers(const std::string& key, const std::string& text)
{
  std::vector<double> values;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
  {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw fvs::tools::UsageError(key + ": not a number: '" + item + "' in '" + text + "'");
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',')
    throw fvs::tools::UsageError(key + ": trailing comma in '" + text + "'");
  return values;
}

Eigen::Vector3d parsePoint(const std::string& key, const std::string& text)
{
  const std::vector<double> v = parseNumbers(key, text);
  if (v.size() != 3)
    throw fvs::tools::UsageError(key + ": expected x,y,z in metres, got '" + text + "'");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::size_t positiveCount(const fvs::tools::Options& o, const std::string& key, std::size_t fallback)
{
  const double v = o.number(key, static_cast<double>(fallback));
  if (!(v >= 1.0) || v != std::floor(v) || v > 1e6)
    throw fvs::tools::UsageError(key + ": expected a positive integer");
  return static_cast<std::size_t>(v);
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
      fvs::estimation::loadEstimatorTables({ dir + "/yaw.yaml", dir + "/pitch.yaml", dir + "/range.yaml" });
  s.rig = std::make_unique<ex::ExperimentRig>(fvs::sim::loadScenario(s.scenario_file),
                                              o.path("--urdf", "urdf/scara.urdf"), tables);
  return s;
}

/// The learnt networks and F3^D of the full-speed class, the servo's switching threshold.
struct LearntTables
{
  fvs::learning::FmfnnSet networks;
  double f3_at_d;
};

LearntTables loadLearntTables(const fvs::tools::Options& o)
{
  const fvs::learning::FmfnnSetFile set = fvs::learning::loadFmfnnSet(o.path("--fmfnn", "config/rules/fmfnn.yaml"));
  const fvs::learning::TrajectoryLibraryFile library =
      fvs::learning::loadTrajectoryLibrary(o.path("--trajectories", "config/rules/trajectories.yaml"));
  const std::size_t full_speed = ex::fullSpeedClass(library.library);
  return { set.set, library.library.trajectory(full_speed).f3_at_d };
}

/// --bag for servo and track: the runs with the learnt tables' trajectory library.
template <class Runs>
void writeBag(const fvs::tools::Options& o, Runs runs)
{
  const std::string library_path = o.path("--trajectories", "config/rules/trajectories.yaml");
  const fvs::learning::TrajectoryLibraryFile library = fvs::learning::loadTrajectoryLibrary(library_path);
  fvs::tools::ExperimentBag bag(o.get("--bag", ""), library, library_path);
  runs(bag);
  bag.close();
  std::printf("wrote %s\n", o.get("--bag", "").c_str());
}

int train(const fvs::tools::Options& o)
{
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  ex::TrainingOptions options;
  options.trials = positiveCount(o, "--trials", options.trials);
  options.layout.rule_count = positiveCount(o, "--rules", options.layout.rule_count);
  options.hold_samples = positiveCount(o, "--hold", options.hold_samples);
  options.learning.rule = fvs::learning::parseLearningRule(o.get("--rule", "paper_sign"));
  options.learning.eta = o.number("--eta", options.learning.eta);
  options.learning.credit_delay = positiveCount(o, "--credit-delay", options.learning.credit_delay);
  try
  {
    options.learning.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(e.what());
  }
  const fs::path out = outputFolder(o, "train");
  const fs::path tables_out = o.has("--tables-out") ? fs::path(o.get("--tables-out", "")) : out;
  fs::create_directories(tables_out);
  const double period = rig.scenario().timing.visual_period;

  const std::vector<ex::LinearMoveRecording> classes =
      ex::sortByDeltaF3(ex::recordLinearMoves(rig, rig.scenario().points.learning_starts));
  const fvs::learning::TrajectoryLibrary library = ex::makeLibrary(classes, period);
  std::vector<Eigen::Vector3d> starts;
  for (std::size_t c = 0; c < classes.size(); ++c)
  {
    const ex::LinearMoveRecording& r = classes[c];
    starts.push_back(r.start);
    std::printf("train: class %zu from (%.4f, %.4f, %.4f) m: D %.1f mm before T at %.1f mm/s, delta_F3 %.2f px^2, "
                "F3^D %.1f px^2, F3^T %.1f px^2, %zu reference samples\n",
                c, r.start.x(), r.start.y(), r.start.z(), r.distance_to_target[r.index_of_d] * 1000.0,
                r.speed_at_d * 1000.0, r.trajectory.delta_f3_at_d, r.trajectory.f3_at_d, r.trajectory.f3_at_t,
                r.trajectory.size());
  }
  const ex::TrainingResult result = ex::trainNetworks(rig, library, starts, options, [&](const ex::TrialResult& t) {
    const double f3_at_t = library.trajectory(t.trajectory_class).f3_at_t;
    std::printf("train: class %zu trial %zu: rms_f3_error %.1f px^2, final_f3_error %.1f px^2 (%.3f %% of F3^T)\n",
                t.trajectory_class, t.trial, t.rms_f3_error, t.final_f3_error, 100.0 * t.final_f3_error / f3_at_t);
    std::fflush(stdout);
  });

  fvs::io::Provenance provenance;
  provenance.tool = "fuzzy_visual_servo/experiment train";
  provenance.scenario = fvs::tools::baseName(setup.scenario_file);
  provenance.date = o.get("--date", fvs::tools::provenanceDate());
  fvs::io::Provenance library_provenance = provenance;
  library_provenance.setParameter("linear_move_acceleration", rig.scenario().motion.linear_move_acceleration);
  library_provenance.parameters["starts"] = "learning_starts";
  fvs::learning::recordStarts(starts, &library_provenance);  // closed-loop retraining servos from them
  fvs::learning::saveTrajectoryLibrary({ "approach_l1_to_l4", library_provenance, library },
                                       (tables_out / "trajectories.yaml").string());
  fvs::learning::recordTraining(options.layout, options.slope, options.learning, options.trials, &provenance);
  provenance.parameters["hold_samples"] = std::to_string(options.hold_samples);
  fvs::learning::saveFmfnnSet({ "approach_fmfnn", provenance, result.networks }, (tables_out / "fmfnn.yaml").string());
  // The networks before learning, which open-loop retraining from this run's bag starts from.
  fvs::learning::saveFmfnnSet({ "approach_fmfnn_initial", provenance,
                                fvs::learning::initialFmfnnSet(library, options.layout, options.slope) },
                              (out / "initial_fmfnn.yaml").string());
  if (o.has("--bag"))
  {
    fvs::tools::ExperimentBag bag(o.get("--bag", ""), { "approach_l1_to_l4", library_provenance, library },
                                  (tables_out / "trajectories.yaml").string());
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
  write(out / "linear_moves.csv", ex::formatLinearMovesCsv(classes));
  const ex::RunSettings settings = { { "trials", std::to_string(options.trials) },
                                     { "rule", fvs::learning::toString(options.learning.rule) },
                                     { "eta", fvs::io::formatDouble(options.learning.eta) },
                                     { "credit_delay", std::to_string(options.learning.credit_delay) },
                                     { "rules", std::to_string(options.layout.rule_count) },
                                     { "hold", std::to_string(options.hold_samples) },
                                     { "scenario", setup.scenario_file },
                                     { "tables_out", tables_out.string() } };
  write(out / "summary.json", ex::trainingSummaryJson(result, classes, settings));
  std::printf("train: trials_to_converge %s; wrote %s, %s and %s\n",
              result.trials_to_converge ? std::to_string(result.trials_to_converge).c_str() : "never",
              (tables_out / "fmfnn.yaml").c_str(), (tables_out / "trajectories.yaml").c_str(),
              (out / "summary.json").c_str());
  return 0;
}

int servo(const fvs::tools::Options& o)
{
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  const LearntTables learnt = loadLearntTables(o);
  std::vector<std::pair<Eigen::Vector3d, double>> starts;
  for (const std::string& text : o.all("--start"))
  {
    const std::vector<double> v = parseNumbers("--start", text);
    if (v.size() != 3 && v.size() != 4)
      throw fvs::tools::UsageError("--start: expected x,y,z[,yaw] in metres and radians, got '" + text + "'");
    starts.emplace_back(Eigen::Vector3d(v[0], v[1], v[2]), v.size() == 4 ? v[3] : 0.0);
  }
  if (starts.empty())
    for (const Eigen::Vector3d& a : rig.scenario().points.test_starts)
      starts.emplace_back(a, 0.0);
  // Refuse bad starts before anything runs or is written.
  for (const auto& [position, yaw] : starts)
    rig.placeCamera(position, yaw);

  const fs::path out = outputFolder(o, "servo");
  ex::ServoRunner runner(rig, learnt.networks, rig.servoParameters(learnt.f3_at_d));
  std::vector<ex::ServoRun> runs;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < starts.size(); ++i)
  {
    runs.push_back(ex::runServo(runner, starts[i].first, starts[i].second));
    files.push_back("servo_" + std::to_string(i + 1) + ".csv");
    write(out / files.back(), ex::formatSeriesCsv(runs.back().samples));
    const ex::ServoMetrics& m = runs.back().metrics;
    std::printf("servo: start (%.4f, %.4f, %.4f) m yaw %.3f: %s after %zu samples (A->D %zu), final error %.3f mm, "
                "D->T path error mean %.3f mm max %.3f mm, A->D path ratio %.5f\n",
                starts[i].first.x(), starts[i].first.y(), starts[i].first.z(), starts[i].second,
                m.arrived ? "arrived" : "NOT arrived", m.arrived ? m.samples_to_arrive : runs.back().samples.size(),
                m.samples_a_to_d, m.final_error * 1000.0, m.dt_path_error_mean * 1000.0, m.dt_path_error_max * 1000.0,
                m.ad_path_ratio);
  }
  const ex::RunSettings settings = { { "scenario", setup.scenario_file },
                                     { "fmfnn", o.path("--fmfnn", "config/rules/fmfnn.yaml") },
                                     { "trajectories", o.path("--trajectories", "config/rules/trajectories.yaml") } };
  write(out / "summary.json", ex::servoSummaryJson(runs, files, learnt.f3_at_d, settings));
  std::printf("servo: wrote %s\n", (out / "summary.json").c_str());
  if (o.has("--bag"))
    writeBag(o, [&](fvs::tools::ExperimentBag& bag) {
      for (std::size_t i = 0; i < runs.size(); ++i)
        bag.writeRun(runs[i].samples, i + 1);
    });
  bool all = true;
  for (const ex::ServoRun& r : runs)
    all = all && r.metrics.arrived;
  return all ? 0 : 1;
}

int track(const fvs::tools::Options& o)
{
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  const LearntTables learnt = loadLearntTables(o);
  ex::TrackingOptions options = ex::TrackingOptions::fromScenario(rig.scenario());
  if (o.has("--from"))
    options.object_start = parsePoint("--from", o.get("--from", ""));
  if (o.has("--to"))
    options.object_end = parsePoint("--to", o.get("--to", ""));
  options.speed = o.number("--speed", options.speed);
  if (!(options.speed > 0.0) || !std::isfinite(options.speed))
    throw fvs::tools::UsageError("--speed: must be positive [m/s]");
  options.object_yaw = o.number("--object-yaw", options.object_yaw);
  options.predict_target = o.has("--predict-target");

  const ex::TrackingResult result =
      ex::runTracking(rig, learnt.networks, rig.servoParameters(learnt.f3_at_d), options);
  const fs::path out = outputFolder(o, "track");
  write(out / "track.csv", ex::formatSeriesCsv(result.samples));
  const ex::RunSettings settings = { { "scenario", setup.scenario_file },
                                     { "fmfnn", o.path("--fmfnn", "config/rules/fmfnn.yaml") },
                                     { "trajectories", o.path("--trajectories", "config/rules/trajectories.yaml") } };
  write(out / "summary.json", ex::trackingSummaryJson(result, options, "track.csv", settings));
  if (o.has("--bag"))
    writeBag(o, [&](fvs::tools::ExperimentBag& bag) { bag.writeRun(result.samples, 1); });
  std::printf("track: square from (%.4f, %.4f, %.4f) to (%.4f, %.4f, %.4f) m at %.1f mm/s, %s: steady-state error "
              "%.3f mm (max %.3f mm over %zu samples); wrote %s\n",
              options.object_start.x(), options.object_start.y(), options.object_start.z(), options.object_end.x(),
              options.object_end.y(), options.object_end.z(), options.speed * 1000.0,
              options.predict_target ? "target motion predicted" : "no prediction", result.steady_state_error * 1000.0,
              result.steady_state_error_max * 1000.0, result.steady_state_samples, (out / "summary.json").c_str());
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
      throw fvs::tools::UsageError("missing subcommand (train, servo or track)");
    const std::string command = argv[1];
    const std::set<std::string> learnt = { "--fmfnn", "--trajectories" };
    if (command == "train")
    {
      const fvs::tools::Options o(argc - 1, argv + 1,
                                  with(kCommon, { "--trials", "--rule", "--eta", "--credit-delay", "--rules", "--hold",
                                                  "--date", "--tables-out" }));
      if (!o.positional().empty())
        throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
      return train(o);
    }
    if (command == "servo")
    {
      const fvs::tools::Options o(argc - 1, argv + 1, with(with(kCommon, learnt), { "--start" }));
      if (!o.positional().empty())
        throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
      return servo(o);
    }
    if (command == "track")
    {
      const fvs::tools::Options o(argc - 1, argv + 1,
                                  with(with(kCommon, learnt), { "--from", "--to", "--speed", "--object-yaw" }),
                                  { "--predict-target" });
      if (!o.positional().empty())
        throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
      return track(o);
    }
    throw fvs::tools::UsageError("unknown subcommand '" + command + "' (train, servo or track)");
  });
}
