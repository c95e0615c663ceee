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
#include <exception>
#include <map>
#include <sstream>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/control/servo_session.h"
#include "fuzzy_visual_servo/experiments/benchmark.h"
#include "fuzzy_visual_servo/experiments/comparison.h"
#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/plant_grid.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/io/output_path.h"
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
    "                        [--credit-delay D] [--rules Q] [--hold N] [--date YYYY-MM-DD] [--tables-out DIR]\n"
    "                        [--paper-trials] [COMMON]\n"
    "       experiment learning-rules [--trials N] [--config RULE:ETA:D]... [COMMON]\n"
    "       experiment servo [--start x,y,z[,yaw]]... [--law L] [--network N] [--fault SPEC] [LEARNT] [COMMON]\n"
    "       experiment track [--from x,y,z] [--to x,y,z] [--speed V] [--object-yaw RAD] [--camera x,y,z]\n"
    "                        [--law L] [--network N] [LEARNT] [COMMON]\n"
    "       experiment ablation [--start x,y,z[,yaw]]... [--networks N,N,...] [LEARNT] [COMMON]\n"
    "       experiment compare [--start x,y,z[,yaw]]... [--controllers LIST] [--ibvs-gain L] [--pbvs-gain L]\n"
    "                          [--adaptive-gain L0,LINF,SLOPE] [--max-samples N] [LEARNT] [COMMON]\n"
    "       experiment benchmark [--starts N] [--seed S] [--controllers LIST] [--fault SPEC] [--network N]\n"
    "                            [--ibvs-gain L] [--pbvs-gain L] [--adaptive-gain L0,LINF,SLOPE] [--max-samples N]\n"
    "                            [--track] [LEARNT] [COMMON]\n"
    "       experiment plants [--periods LIST] [--delays LIST] [--lags LIST] [--starts N] [--seed S]\n"
    "                         [--controllers LIST] [--trials N] [--max-samples N] [--laws-dir DIR] [--paper-trials]\n"
    "                         [COMMON]\n"
    "COMMON: [--out DIR] [--scenario FILE] [--urdf FILE] [--rules-dir DIR] [--bag OUT.bag [--force]] [--full-frame]\n"
    "LEARNT: [--fmfnn FILE] [--trajectories FILE] [--laws-dir DIR] [--plant-model tables|scenario]\n"
    "train first identifies the plant's command delay and lag pole from identification moves (seeded commands\n"
    "  along the line of sight against the estimated distances), which trajectories.yaml's plant: and\n"
    "  summary.json's plant record, and derives Eq. (11)'s credit delay and eta from it (--credit-delay, --eta\n"
    "  override). It records the linear moves L1..L4 -> T (one D: where L1 starts to decelerate, or the first\n"
    "  image past it that every move reaches in motion), trains one FMFNN per class for N trials (default 10,\n"
    "  at most 1000; Eq. 11 on the firing rules), each followed by a run with learning frozen, and writes\n"
    "  fmfnn.yaml and trajectories.yaml into --tables-out (default the output folder). On a plant with more\n"
    "  than one sample of command delay the trials predict the rest away, so that the networks learn as on the\n"
    "  paper's delay (docs/paper_notes.md, \"Trials that predict the delay\"); --paper-trials runs the paper's\n"
    "  law there instead (its ablation: the trials ring about T and do not converge).\n"
    "  Deterministic: the same options give byte-identical tables.\n"
    "learning-rules trains with each --config (default: Eq. 11 as printed and the variants of docs/experiments.md)\n"
    "  side by side and writes one table; no tables are written.\n"
    "servo servos from each --start (default A1..A4 of the scenario) to T; positions in metres in the robot\n"
    "  frame, yaw in radians (default 0: looking along robot +X). Exits 1 unless every start arrived, and\n"
    "  when an ARRIVED is contradicted by the ground truth (more than 0.5 mm from T: a false arrival).\n"
    "  --fault SPEC: camera faults, comma-separated: drop=P (chance an image is lost), delay=K (images arrive K\n"
    "  samples late), jitter=MS (each image a further random 0..MS ms late), repeat=P (the previous frame again\n"
    "  instead of the new one), occlude=N[@S|@D+S] (the square hidden for N samples, N = forever for good, from\n"
    "  sample S or S samples after D), noise=SIGMA [grey], blur=SIGMA [px], seed=N; e.g. --fault drop=0.1 or\n"
    "  --fault occlude=3@D+2 (docs/file_formats.md, Faults).\n"
    "track moves the square from --from to --to at --speed [m/s] with the camera starting at rest at --camera,\n"
    "  looking at it (default the scenario's tracking block, Fig. 11).\n"
    "ablation servos from each start with both laws and each of --networks (default learned,initial,constant:11).\n"
    "compare servos from each start with each of --controllers (default fuzzy-predictive,fuzzy-paper,ibvs,\n"
    "  ibvs-adaptive,pbvs; also ibvs-desired, pbvs-cdmc, ibvs-true-depth, ibvs-adaptive-true-depth), ViSP's vpServo\n"
    "  for the classic ones, masked to the SCARA's axes; --ibvs-gain, --pbvs-gain L [1/s] their constant gains\n"
    "  (default 1 and 0.75), --adaptive-gain vpAdaptiveGain's lambda(0), lambda(inf) [1/s] and slope (default\n"
    "  2,0.5,30); --max-samples N per run (default 300); writes summary.json, compare.md and one CSV per run\n"
    "  (compare_<start>_<controller>.csv). Exits 1 unless every run arrived within 0.5 mm.\n"
    "benchmark runs every --controllers (default all five of compare's) from the same --starts N seeded random\n"
    "  starts (default 100, at most 100000; --seed S, default 1), each coordinate uniform in the scenario's\n"
    "  benchmark: block; a draw out of reach or without the square wholly in view is drawn again and counted.\n"
    "  Success: the controller's arrival rule (ARRIVED for the fuzzy laws) with the ground truth within 0.5 mm\n"
    "  of T (and 0.3 deg on the free camera); an arrival the ground truth contradicts is a false arrival.\n"
    "  Writes summary.json (per controller: success rate with its 95 % Wilson interval, samples median / p90 /\n"
    "  max, final error, overshoot, and the same by thirds of distance to T), benchmark.md (printed too) and\n"
    "  runs.csv (one line per run); progress on stderr. The same seed gives the same files byte for byte.\n"
    "  --track: instead, --starts N (default 50) seeded motions of the square from the scenario's tracking\n"
    "  start, each in a direction uniform on the sphere at 1-5 mm/s for 12 s, the camera starting at rest at\n"
    "  T; per controller (default fuzzy-predictive,fuzzy-paper,ibvs) the steady error's median and p90 along\n"
    "  the camera's Y axis and in 3-D, over the second half of each motion.\n"
    "plants trains and benchmarks every plant of a grid: visual period --periods (default 0.04,0.08,0.16 s) x\n"
    "  command delay --delays (default 0,1,2,3 samples) x lag pole --lags (default 3,6.5,15 1/s, translations\n"
    "  and rotations), each the --scenario with its per-sample limits scaled so that the speeds per second stay.\n"
    "  Each plant: <name>.yaml (the scenario), <name>/train (train with its defaults, --trials N) and\n"
    "  <name>/benchmark (--starts N seeded starts, default 30, of --controllers, default\n"
    "  fuzzy-predictive,fuzzy-paper,ibvs). Writes plants.md (one row per plant, printed too) and summary.json;\n"
    "  a plant whose training fails is a row saying why. Progress on stderr. A benchmark, not a test: the\n"
    "  default grid takes about fifty times one train of the paper's plant.\n"
    "--law paper|predictive: the control law, law_<L>.yaml in --laws-dir (default the package's config/;\n"
    "  default law predictive).\n"
    "--plant-model tables|scenario: the predictive law's model of the robot (visual period, command delay, lag\n"
    "  pole): the plant the trajectory library records (default; the paper's for a library that records none),\n"
    "  or the scenario's, i.e. the law told the simulated plant. A scenario whose plant is not the tables' is\n"
    "  named once on stderr with the fields that differ.\n"
    "--network learned|initial|constant:MM: the learnt tables, Eq. (3)'s rules before learning, or every weight\n"
    "  commanding MM millimetres.\n"
    "Output: --out DIR (default a new runs/<subcommand>-<n>) gets summary.json and CSV time series\n"
    "  (train also initial_fmfnn.yaml, the networks before learning; ablation and learning-rules a Markdown\n"
    "  table); --bag OUT.bag also writes the runs with the topics record.launch records (features, estimate,\n"
    "  camera_motion, servo_state, trajectory_samples, ground_truth/*, reference_trajectories); an existing\n"
    "  OUT.bag is replaced only with --force. Nothing is written over an input or anything but a regular file,\n"
    "  and a subcommand that fails writes nothing: the outputs are written once everything ran.\n"
    "--full-frame: search every image whole for the square (default: track its region from image to image,\n"
    "  the whole image only when the track is lost; features::FeatureTracker).\n"
    "Tables: --rules-dir DIR holds the estimator's yaw.yaml, pitch.yaml, range.yaml (default the package's\n"
    "  config/rules); --fmfnn and --trajectories default to config/rules/fmfnn.yaml, trajectories.yaml.\n";

const std::set<std::string> kCommon = { "--out", "--scenario", "--urdf", "--rules-dir", "--bag" };
// The servo's law files, for servo, track and ablation.
const std::set<std::string> kLaw = { "--laws-dir", "--plant-model" };
const std::set<std::string> kTrain = { "--trials", "--rule", "--eta", "--credit-delay", "--rules", "--hold",
                                       "--date", "--tables-out" };
const std::set<std::string> kLearnt = { "--fmfnn", "--trajectories" };
const std::set<std::string> kBenchmark = { "--starts", "--seed", "--controllers", "--fault", "--network", "--ibvs-gain",
                                           "--pbvs-gain", "--adaptive-gain", "--max-samples" };
const std::set<std::string> kFlags = { "--force", "--full-frame" };

std::set<std::string> with(std::set<std::string> a, const std::set<std::string>& b)
{
  a.insert(b.begin(), b.end());
  return a;
}

// train's and plants' ablation of the trials that predict a late plant's delay.
const std::set<std::string> kTrainFlags = with(kFlags, { "--paper-trials" });

/// The files a subcommand reads, by option, with the package's defaults.
const std::map<std::string, std::string> kInputDefaults = { { "--scenario", "config/scenario_paper.yaml" },
                                                            { "--urdf", "urdf/scara.urdf" },
                                                            { "--fmfnn", "config/rules/fmfnn.yaml" },
                                                            { "--trajectories", "config/rules/trajectories.yaml" } };

/// Where a subcommand writes, all of it checked before anything runs and written only once
/// everything ran: the output folder (--out, or the first runs/<name>-<n> that does not exist
/// yet), created with its first file, other files it names, and --bag. Nothing is written over
/// an input or over anything that is not a regular file, and a bag over nothing at all unless
/// --force (io::requireOutputPath()). A subcommand that fails leaves no folder and no bag.
class Outputs
{
public:
  /// @param reads the options naming files the subcommand reads (kInputDefaults), besides the
  ///        estimator's tables in --rules-dir and, with laws, the law files in --laws-dir
  Outputs(const fvs::tools::Options& o, const std::string& name, const std::vector<std::string>& reads, bool laws)
  {
    for (const std::string& key : reads)
      inputs_.push_back(o.path(key, kInputDefaults.at(key)));
    const fvs::estimation::EstimatorTablePaths tables =
        fvs::estimation::EstimatorTablePaths::inDirectory(o.path("--rules-dir", "config/rules"));
    inputs_.insert(inputs_.end(), { tables.yaw, tables.pitch, tables.range });
    if (laws)
      for (const char* law : { "paper", "predictive" })
        inputs_.push_back(o.path("--laws-dir", "config") + "/law_" + law + ".yaml");
    if (o.has("--out"))
    {
      folder_ = o.get("--out", "");
      if (folder_.empty())
        throw fvs::tools::UsageError("--out: an empty path names no folder");
    }
    else
      for (int n = 1; folder_.empty() || fs::exists(fs::symlink_status(folder_)); ++n)
        folder_ = fs::path("runs") / (name + "-" + std::to_string(n));
    const fs::file_status status = fs::symlink_status(folder_);
    if (fs::exists(status) && !fs::is_directory(status))
      throw fvs::tools::UsageError("--out " + folder_.string() + ": exists and is not a directory");
    if (o.has("--bag"))
    {
      bag_ = o.get("--bag", "");
      std::vector<std::string> taken = inputs_;
      taken.push_back(folder_.string());
      check(bag_, taken, o.has("--force") ? fvs::io::Replace::RegularFile : fvs::io::Replace::Nothing, "--bag");
      const fs::path parent = fs::path(bag_).parent_path();
      if (!parent.empty() && !fs::is_directory(parent))
        throw fvs::tools::UsageError("--bag " + bag_ + ": no directory " + parent.string());
      force_bag_ = o.has("--force");
    }
  }

  /// A file the subcommand will write outside the folder (train's --tables-out), checked now.
  std::string claim(const fs::path& path) const
  {
    check(path.string(), inputs_, fvs::io::Replace::RegularFile, "output");
    return path.string();
  }

  /// The files the subcommand will write into the folder, checked now, before anything runs.
  void claimInFolder(const std::vector<std::string>& files) const
  {
    for (const std::string& file : files)
      claim(folder_ / file);
  }

  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;

  /// A subcommand that ends by an exception (a full disk, a failed run) leaves nothing new
  /// behind: the files this object created and the folder, when it created it, are removed.
  /// Files it replaced are already replaced (atomically) and stay.
  ~Outputs()
  {
    if (std::uncaught_exceptions() <= exceptions_at_start_)
      return;
    std::error_code ignored;
    for (const fs::path& path : created_)
      fs::remove(path, ignored);
    if (created_folder_)
      fs::remove(folder_, ignored);  // only when empty
  }

  /// Writes `text` to `file` in the output folder, creating the folder.
  void write(const std::string& file, const std::string& text) const
  {
    const fs::path path = folder_ / file;
    check(path.string(), inputs_, fvs::io::Replace::RegularFile, "output");
    if (!fs::exists(fs::symlink_status(folder_)))
    {
      fs::create_directories(folder_);
      created_folder_ = true;
    }
    const bool is_new = !fs::exists(fs::symlink_status(path));
    fvs::io::writeFileAtomically(path.string(), text);
    if (is_new)
      created_.push_back(path);
  }

  const fs::path& folder() const { return folder_; }
  bool hasBag() const { return !bag_.empty(); }
  /// The --bag, opened now: write the runs into it and close it.
  std::unique_ptr<fvs::bag_io::ExperimentBag> openBag(const fvs::learning::TrajectoryLibraryFile& library,
                                                      const std::string& library_path) const
  {
    return std::make_unique<fvs::bag_io::ExperimentBag>(bag_, library, library_path, force_bag_);
  }
  const std::string& bag() const { return bag_; }

private:
  static void check(const std::string& path, const std::vector<std::string>& not_these, fvs::io::Replace replace,
                    const std::string& what)
  {
    try
    {
      fvs::io::requireOutputPath(path, not_these, replace, what);
    }
    catch (const std::invalid_argument& e)
    {
      throw fvs::tools::UsageError(e.what());
    }
  }

  std::vector<std::string> inputs_;
  fs::path folder_;
  std::string bag_;
  bool force_bag_ = false;
  const int exceptions_at_start_ = std::uncaught_exceptions();
  mutable std::vector<fs::path> created_;
  mutable bool created_folder_ = false;
};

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
  s.rig->setFeatureTracking(!o.has("--full-frame"));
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
  fvs::Plant plant;  ///< the plant the tables were learnt on (control::recordedPlant())
};

LearntTables loadLearntTables(const fvs::tools::Options& o)
{
  // Validated as the ServoController nodelet validates its tables.
  const auto tables = fvs::control::loadServoTables(
      { o.path("--fmfnn", kInputDefaults.at("--fmfnn")), o.path("--trajectories", kInputDefaults.at("--trajectories")),
        fvs::estimation::EstimatorTablePaths::inDirectory(o.path("--rules-dir", "config/rules")).range });
  return LearntTables{ tables->paths.fmfnn, tables->paths.trajectory_library, tables->fmfnn, tables->trajectories,
                       tables->trajectories.library.fullSpeedF3AtD(), fvs::control::recordedPlant(*tables) };
}

/// The plant the predictive law models where it is not the scenario's own (--plant-model
/// tables, the default): the tables'. None with --plant-model scenario. Where the scenario's
/// plant is not the tables', says so once on stderr.
std::optional<fvs::Plant> plantModel(const fvs::tools::Options& o, const ex::ExperimentRig& rig,
                                     const LearntTables& learnt)
{
  const std::string choice = o.get("--plant-model", "tables");
  if (choice != "tables" && choice != "scenario")
    throw fvs::tools::UsageError("--plant-model: '" + choice + "' is neither tables nor scenario");
  const fvs::Plant simulated = rig.scenario().plant();
  static bool told = false;
  const std::vector<std::string> differences = fvs::plantDifferences(simulated, learnt.plant);
  if (!differences.empty() && !told)
  {
    told = true;
    std::string list;
    for (const std::string& d : differences)
      list += (list.empty() ? "" : ", ") + d;
    std::fprintf(stderr, "experiment: the scenario's plant is not the one %s %s (scenario vs tables: %s); the law "
                 "models %s\n", learnt.library_path.c_str(),
                 learnt.library.plant ? "records" : "was made on (none recorded: the paper's)", list.c_str(),
                 choice == "tables" ? "the tables' (--plant-model scenario: the scenario's)" : "the scenario's");
  }
  if (choice == "scenario")
    return std::nullopt;
  return learnt.plant;
}

/// The scenario's servo parameters with a law file's: law_<name>.yaml in --laws-dir (default the
/// package's config/).
fvs::control::ServoParameters lawParameters(const fvs::tools::Options& o, const ex::ExperimentRig& rig,
                                            const LearntTables& learnt, const std::string& name)
{
  try
  {
    fvs::control::parseControlLaw(name);
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(std::string("--law: ") + e.what());
  }
  const fvs::control::ServoParameters law = fvs::control::applyLawFile(
      o.path("--laws-dir", "config") + "/law_" + name + ".yaml", rig.servoParameters(learnt.f3_at_d));
  const std::optional<fvs::Plant> model = plantModel(o, rig, learnt);
  return fvs::control::withNetworksLearntOn(model ? fvs::control::withPlantModel(law, *model) : law, learnt.plant);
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

std::vector<fvs::sim::CameraPose> parseStarts(const fvs::tools::Options& o, const ex::ExperimentRig& rig)
{
  std::vector<fvs::sim::CameraPose> starts;
  for (const std::string& text : o.all("--start"))
  {
    const std::vector<double> v = fvs::tools::parseNumbers("--start", text);
    if (v.size() != 3 && v.size() != 4 && v.size() != 6)
      throw fvs::tools::UsageError("--start: expected x,y,z[,yaw[,pitch,roll]] in metres and radians, got '" + text +
                                   "'");
    fvs::sim::CameraPose start;
    start.position = Eigen::Vector3d(v[0], v[1], v[2]);
    start.yaw = v.size() >= 4 ? v[3] : 0.0;
    start.pitch = v.size() == 6 ? v[4] : 0.0;
    start.roll = v.size() == 6 ? v[5] : 0.0;
    starts.push_back(start);
  }
  if (starts.empty())
    starts = ex::testStarts(rig.scenario());
  return starts;
}

/// --fault SPEC, when given: the camera faults from now on, and the noise and blur it sets.
void applyFaults(const fvs::tools::Options& o, ex::ExperimentRig& rig)
{
  if (!o.has("--fault"))
    return;
  fvs::sim::RenderSettings render = rig.simulator().renderer().settings();
  try
  {
    rig.setFaults(fvs::sim::parseFaultSpec(o.get("--fault", ""), &render));
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(std::string("--fault: ") + e.what());
  }
  rig.simulator().renderer().setSettings(render);
}

/// --bag, when given: the runs (each as the next trial) with the library they used.
void writeBag(const Outputs& out, const fvs::learning::TrajectoryLibraryFile& library, const std::string& library_path,
              const std::vector<const std::vector<ex::ServoSample>*>& runs)
{
  if (!out.hasBag())
    return;
  const std::unique_ptr<fvs::bag_io::ExperimentBag> bag = out.openBag(library, library_path);
  for (std::size_t i = 0; i < runs.size(); ++i)
    bag->writeRun(*runs[i], i + 1);
  bag->close();
  std::printf("wrote %s\n", out.bag().c_str());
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

/// summary.json and a Markdown table into the output folder, the table also printed unless not `print`.
void writeSummaryAndTable(const Outputs& out, const std::string& summary, const std::string& table,
                          const std::string& table_file, bool print = true)
{
  out.write("summary.json", summary);
  out.write(table_file, table);
  if (print)
    std::printf("%swrote %s and %s\n", table.c_str(), (out.folder() / "summary.json").c_str(),
              (out.folder() / table_file).c_str());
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
  s.parameters = lawParameters(o, *s.setup.rig, s.learnt, s.law);
  return s;
}

/// The most learning trials one subcommand runs (--trials): a run stays bounded work.
constexpr std::size_t kMaxTrials = 1000;

std::size_t trialCount(const fvs::tools::Options& o, std::size_t fallback)
{
  const std::size_t trials = o.count("--trials", fallback, 1);
  if (trials > kMaxTrials)
    throw fvs::tools::UsageError("--trials: at most " + std::to_string(kMaxTrials));
  return trials;
}

std::string percentList(const std::vector<double>& values)
{
  std::string s;
  for (double v : values)
    s += (s.empty() ? "" : " ") + std::to_string(v).substr(0, std::to_string(v).find('.') + 3);
  return s;
}

/// What one `train` found and wrote (`plants` reads it).
struct TrainOutcome
{
  std::string fmfnn, trajectories;                 ///< the tables written
  fvs::learning::PlantIdentification identified;
  fvs::learning::LearningParameters learning;      ///< Eq. (11) as trained
  std::size_t trials_to_converge = 0;              ///< 0: a class has not converged
  double worst_final_rms_percent = 0.0;            ///< the classes' last frozen-run RMS, the worst [% of F3^T]
};

/// `train`: with `verbose`, every trial and class on stdout.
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
  std::vector<const std::vector<ex::ServoSample>*> trials;
  for (const ex::ClassTraining& c : result.classes)
    for (const ex::TrialResult& t : c.trials)
      trials.push_back(&t.samples);
  writeBag(out, library_file, library_out, trials);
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

int servo(const fvs::tools::Options& o)
{
  const Outputs out(o, "servo", { "--scenario", "--urdf", "--fmfnn", "--trajectories" }, true);
  const ServoSetup servo_setup = makeServoSetup(o);
  ex::ExperimentRig& rig = *servo_setup.setup.rig;
  const LearntTables& learnt = servo_setup.learnt;
  const std::vector<fvs::sim::CameraPose> starts = parseStarts(o, rig);
  applyFaults(o, rig);
  // Refuse bad starts before anything runs or is written.
  for (const fvs::sim::CameraPose& start : starts)
    rig.placeCamera(start);

  std::vector<std::string> files;
  for (std::size_t i = 0; i < starts.size(); ++i)
    files.push_back("servo_" + std::to_string(i + 1) + ".csv");
  std::vector<std::string> claimed = files;
  claimed.push_back("summary.json");
  out.claimInFolder(claimed);
  ex::ServoRunner runner(rig, servo_setup.networks(), learnt.library.library, servo_setup.parameters);
  ex::ServoRunOptions run_options;
  run_options.library = &learnt.library.library;
  std::vector<ex::ServoRun> runs;
  for (std::size_t i = 0; i < starts.size(); ++i)
  {
    runs.push_back(ex::runServo(runner, starts[i], run_options));
    const ex::ServoMetrics& m = runs.back().metrics;
    std::printf("servo: start %s: %s after %zu samples (A->D %zu), final error %.3f mm, angle error %.3f deg, "
                "D->T path error mean %.3f mm max %.3f mm, overshoot %.3f mm, F3 RMS error %.2f %%, Eq. 12 classes "
                "%zu-%zu weight %.2f, A->D path ratio %.5f\n",
                ex::describePose(starts[i]).c_str(), m.arrived ? "arrived" : "NOT arrived",
                m.arrived ? m.samples_to_arrive : runs.back().samples.size(), m.samples_a_to_d, m.final_error * 1000.0,
                m.finalAngleError() * 180.0 / M_PI, m.dt_path_error_mean * 1000.0, m.dt_path_error_max * 1000.0,
                m.overshoot * 1000.0, m.f3_rms_error_pct, m.eq12.lower, m.eq12.upper, m.eq12.upper_weight,
                m.ad_path_ratio);
    // An arrival the features forbade (an over-exposed square): said, not silently "not arrived".
    std::size_t refused = 0;
    std::string because;
    for (const ex::ServoSample& s : runs.back().samples)
      if (s.status.arrival_refused)
      {
        ++refused;
        because = s.features.reason;
      }
    if (refused > 0)
      std::printf("servo: start %s: ARRIVED refused on %zu images, the estimate at T: %s\n",
                  ex::describePose(starts[i]).c_str(), refused, because.c_str());
  }
  std::printf("servo: images searched near the last square %zu, whole %zu (--full-frame: always whole)\n",
              rig.tracker().counts().tracked, rig.tracker().counts().full_frame);
  std::vector<const std::vector<ex::ServoSample>*> series;
  for (const ex::ServoRun& r : runs)
    series.push_back(&r.samples);
  writeBag(out, learnt.library, learnt.library_path, series);
  for (std::size_t i = 0; i < runs.size(); ++i)
    out.write(files[i], ex::formatSeriesCsv(runs[i].samples));
  ex::RunSettings settings = servo_setup.settings();
  if (o.has("--fault"))
    settings["fault"] = o.get("--fault", "");
  out.write("summary.json", ex::servoSummaryJson(runs, files, learnt.f3_at_d, settings));
  std::printf("servo: wrote %s\n", (out.folder() / "summary.json").c_str());
  bool all = true;
  for (std::size_t i = 0; i < runs.size(); ++i)
  {
    const ex::ServoRun& r = runs[i];
    all = all && r.metrics.arrived;
    // Headless the truth is known: an ARRIVED it contradicts is no arrival (issue 26, row 8).
    if (r.metrics.falseArrival())
    {
      std::fprintf(stderr,
                   "experiment: servo: start %s: the servo reported ARRIVED, but the camera is %.3f mm from T by "
                   "the ground truth (more than %.1f mm): a false arrival. Do the scenario's object and camera "
                   "match the tables'?\n",
                   ex::describePose(starts[i]).c_str(), r.metrics.final_error * 1000.0,
                   ex::kTrueArrivalTolerance * 1000.0);
      all = false;
    }
  }
  return all ? 0 : 1;
}

int ablation(const fvs::tools::Options& o)
{
  const Outputs out(o, "ablation", { "--scenario", "--urdf", "--fmfnn", "--trajectories" }, true);
  if (out.hasBag())
    throw fvs::tools::UsageError("--bag: ablation writes no runs");
  out.claimInFolder({ "summary.json", "ablation.md" });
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
  const std::vector<fvs::sim::CameraPose> starts = parseStarts(o, rig);
  for (const fvs::sim::CameraPose& start : starts)
    rig.placeCamera(start);
  std::vector<fvs::control::ServoParameters> laws;
  for (const char* law : { "paper", "predictive" })
    laws.push_back(lawParameters(o, rig, learnt, law));
  const std::vector<ex::AblationRun> rows =
      ex::runAblation(rig, laws, networks, starts, learnt.file, learnt.library.library);
  const ex::RunSettings settings = { { "scenario", setup.scenario_file },
                                     { "fmfnn", learnt.fmfnn_path },
                                     { "trajectories", learnt.library_path } };
  writeSummaryAndTable(out, ex::ablationSummaryJson(rows, learnt.f3_at_d, settings), ex::ablationMarkdown(rows),
                       "ablation.md");
  return 0;
}

std::vector<std::string> splitList(const std::string& text)
{
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');)
    items.push_back(item);
  return items;
}

const char* const kAllControllers = "fuzzy-predictive,fuzzy-paper,ibvs,ibvs-adaptive,pbvs";

/// --controllers (default kAllControllers), each once, the fuzzy laws with their law files.
std::vector<ex::ComparedController> parseControllers(const fvs::tools::Options& o, const ex::ExperimentRig& rig,
                                                     const LearntTables& learnt, const char* fallback = kAllControllers)
{
  const fvs::control::ServoParameters paper = lawParameters(o, rig, learnt, "paper");
  const fvs::control::ServoParameters predictive = lawParameters(o, rig, learnt, "predictive");
  std::vector<ex::ComparedController> controllers;
  std::set<std::string> seen;
  for (const std::string& name : splitList(o.get("--controllers", fallback)))
  {
    if (!seen.insert(name).second)
      throw fvs::tools::UsageError("--controllers: '" + name + "' is named twice");
    try
    {
      controllers.push_back(ex::comparedController(name, paper, predictive));
    }
    catch (const std::invalid_argument& e)
    {
      throw fvs::tools::UsageError(std::string("--controllers: ") + e.what());
    }
  }
  if (controllers.empty())
    throw fvs::tools::UsageError("--controllers: no controller given");
  return controllers;
}

/// --ibvs-gain, --pbvs-gain, --adaptive-gain and --max-samples.
ex::ComparisonOptions comparisonOptions(const fvs::tools::Options& o)
{
  ex::ComparisonOptions options;
  options.gains.ibvs = o.number("--ibvs-gain", options.gains.ibvs, 1e-3, 100.0);
  options.gains.pbvs = o.number("--pbvs-gain", options.gains.pbvs, 1e-3, 100.0);
  if (o.has("--adaptive-gain"))
  {
    const std::vector<double> g = fvs::tools::parseNumbers("--adaptive-gain", o.get("--adaptive-gain", ""));
    if (g.size() != 3 || !(g[0] >= g[1]) || !(g[1] > 0.0) || !(g[2] > 0.0) || g[0] > 100.0)
      throw fvs::tools::UsageError("--adaptive-gain: expected L0,LINF,SLOPE with 100 >= L0 >= LINF > 0 [1/s] and SLOPE > 0");
    options.gains.adaptive_at_zero = g[0];
    options.gains.adaptive_at_infinity = g[1];
    options.gains.adaptive_slope = g[2];
  }
  options.max_samples = static_cast<std::size_t>(o.number("--max-samples", 300, 1, 100000));
  return options;
}

/// The names of the controllers, comma-separated, for summary.json.
std::string controllerNames(const std::vector<ex::ComparedController>& controllers)
{
  std::string names;
  for (const ex::ComparedController& c : controllers)
    names += (names.empty() ? "" : ",") + c.name;
  return names;
}

int compare(const fvs::tools::Options& o)
{
  const Outputs out(o, "compare", { "--scenario", "--urdf", "--fmfnn", "--trajectories" }, true);
  if (out.hasBag())
    throw fvs::tools::UsageError("--bag: compare writes no bag");
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  const LearntTables learnt = loadLearntTables(o);
  const std::vector<ex::ComparedController> controllers = parseControllers(o, rig, learnt);
  const ex::ComparisonOptions options = comparisonOptions(o);
  const std::vector<fvs::sim::CameraPose> starts = parseStarts(o, rig);
  for (const fvs::sim::CameraPose& start : starts)
    rig.placeCamera(start);
  std::vector<std::string> files;
  for (std::size_t s = 0; s < starts.size(); ++s)
    for (const ex::ComparedController& c : controllers)
      files.push_back("compare_" + std::to_string(s + 1) + "_" + c.name + ".csv");
  std::vector<std::string> claimed = files;
  claimed.push_back("summary.json");
  claimed.push_back("compare.md");
  out.claimInFolder(claimed);
  const std::vector<ex::ComparisonRun> runs =
      ex::runComparison(rig, controllers, starts, ex::chooseNetworks(ex::NetworkChoice(), learnt.file,
                                                                     learnt.library.library),
                        learnt.library.library, options);
  for (std::size_t i = 0; i < runs.size(); ++i)
    out.write(files[i], ex::formatComparisonCsv(runs[i]));
  ex::RunSettings settings = { { "scenario", setup.scenario_file },
                               { "fmfnn", learnt.fmfnn_path },
                               { "trajectories", learnt.library_path } };
  settings["controllers"] = controllerNames(controllers);
  writeSummaryAndTable(out, ex::comparisonSummaryJson(runs, files, options, settings),
                       ex::comparisonMarkdown(runs, options), "compare.md");
  bool all = true;
  for (const ex::ComparisonRun& r : runs)
    all = all && r.arrived;
  return all ? 0 : 1;
}

/// --starts of a benchmark (default `fallback`, at most kMaxBenchmarkStarts), and no --bag.
std::size_t benchmarkCount(const fvs::tools::Options& o, const Outputs& out, std::size_t fallback,
                           const std::string& subcommand = "benchmark")
{
  if (out.hasBag())
    throw fvs::tools::UsageError("--bag: " + subcommand + " writes no bag");
  const std::size_t count = o.count("--starts", fallback, 1);
  if (count > ex::kMaxBenchmarkStarts)
    throw fvs::tools::UsageError("--starts: at most " + std::to_string(ex::kMaxBenchmarkStarts));
  return count;
}

/// `benchmark`: writes its files and returns what it measured; with `verbose`, progress on
/// stderr and the table on stdout.
ex::BenchmarkResult benchmarkTables(const fvs::tools::Options& o, bool verbose)
{
  const Outputs out(o, "benchmark", { "--scenario", "--urdf", "--fmfnn", "--trajectories" }, true);
  const std::size_t count = benchmarkCount(o, out, 100);
  const std::uint64_t seed = o.count("--seed", 1);
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  if (!rig.scenario().benchmark)
    throw fvs::tools::UsageError("--scenario " + setup.scenario_file +
                                 ": no benchmark: block (the envelope the starts are drawn in)");
  const LearntTables learnt = loadLearntTables(o);
  const ex::NetworkChoice network = parseNetwork(o.get("--network", "learned"));
  ex::BenchmarkOptions options;
  options.comparison = comparisonOptions(o);
  const std::vector<ex::ComparedController> controllers = parseControllers(o, rig, learnt);
  out.claimInFolder({ "summary.json", "benchmark.md", "runs.csv" });
  const fvs::learning::FmfnnSet networks = ex::chooseNetworks(network, learnt.file, learnt.library.library);
  // The baselines are taught from T before the faults: a user teaches on the plant at rest.
  ex::TaughtControllers taught(rig, controllers, networks, learnt.library.library, options.comparison);
  applyFaults(o, rig);
  const ex::BenchmarkStarts starts = ex::drawBenchmarkStarts(rig, *rig.scenario().benchmark, count, seed);
  const ex::BenchmarkResult result =
      ex::runBenchmark(rig, taught, starts, options, [&](std::size_t done, std::size_t all) {
        if (verbose)
          std::fprintf(stderr, "benchmark: start %zu of %zu done (%zu controllers)\n", done, all, controllers.size());
      });
  ex::RunSettings settings = { { "scenario", setup.scenario_file },
                               { "fmfnn", learnt.fmfnn_path },
                               { "trajectories", learnt.library_path },
                               { "network", network.name() },
                               { "controllers", controllerNames(controllers) } };
  if (o.has("--fault"))
    settings["fault"] = o.get("--fault", "");
  out.write("runs.csv", ex::formatBenchmarkCsv(result));
  writeSummaryAndTable(out, ex::benchmarkSummaryJson(result, seed, options, settings),
                       ex::benchmarkMarkdown(result, seed, options), "benchmark.md", verbose);
  return result;
}

/// `benchmark --track`: the controllers on seeded motions of the square.
int trackingBenchmark(const fvs::tools::Options& o)
{
  const Outputs out(o, "benchmark", { "--scenario", "--urdf", "--fmfnn", "--trajectories" }, true);
  if (o.has("--fault"))
    throw fvs::tools::UsageError("--fault: not with --track (the tracking benchmark is on the plant as it is)");
  const std::size_t count = benchmarkCount(o, out, 50);
  const std::uint64_t seed = o.count("--seed", 1);
  Setup setup = makeRig(o);
  ex::ExperimentRig& rig = *setup.rig;
  const LearntTables learnt = loadLearntTables(o);
  const ex::NetworkChoice network = parseNetwork(o.get("--network", "learned"));
  ex::ComparisonOptions comparison = comparisonOptions(o);
  const std::vector<ex::ComparedController> controllers =
      parseControllers(o, rig, learnt, "fuzzy-predictive,fuzzy-paper,ibvs");
  out.claimInFolder({ "summary.json", "benchmark.md", "runs.csv" });
  const fvs::learning::FmfnnSet networks = ex::chooseNetworks(network, learnt.file, learnt.library.library);
  ex::TaughtControllers taught(rig, controllers, networks, learnt.library.library, comparison);
  const ex::TrackingEnvelope envelope;
  const ex::TrackingMotions motions =
      ex::drawTrackingMotions(rig, ex::TrackingOptions::fromScenario(rig.scenario()), envelope, count, seed);
  const ex::TrackingBenchmarkResult result =
      ex::runTrackingBenchmark(taught, motions, envelope, [&](std::size_t done, std::size_t all) {
        std::fprintf(stderr, "benchmark --track: motion %zu of %zu done (%zu controllers)\n", done, all,
                     controllers.size());
      });
  const ex::RunSettings settings = { { "scenario", setup.scenario_file },
                                     { "fmfnn", learnt.fmfnn_path },
                                     { "trajectories", learnt.library_path },
                                     { "network", network.name() },
                                     { "controllers", controllerNames(controllers) } };
  out.write("runs.csv", ex::formatTrackingBenchmarkCsv(result));
  writeSummaryAndTable(out, ex::trackingBenchmarkSummaryJson(result, seed, settings),
                       ex::trackingBenchmarkMarkdown(result, seed), "benchmark.md");
  return 0;
}

int benchmark(const fvs::tools::Options& o)
{
  if (o.has("--track"))
    return trackingBenchmark(o);
  benchmarkTables(o, true);
  return 0;
}

/// Options as a subcommand of this tool would parse them from `args`.
fvs::tools::Options subcommandOptions(std::vector<std::string> args, const std::set<std::string>& valued)
{
  args.insert(args.begin(), "experiment");
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  return fvs::tools::Options(static_cast<int>(argv.size()), argv.data(), valued, kTrainFlags);
}

/// A list option of numbers, or the fallback.
std::vector<double> numberList(const fvs::tools::Options& o, const std::string& key, const std::vector<double>& fallback)
{
  return o.has(key) ? fvs::tools::parseNumbers(key, o.get(key, "")) : fallback;
}

int plants(const fvs::tools::Options& o)
{
  const std::vector<double> periods = numberList(o, "--periods", { 0.04, 0.08, 0.16 });
  std::vector<int> delays;
  for (double d : numberList(o, "--delays", { 0, 1, 2, 3 }))
  {
    if (!(d >= 0.0) || d != std::floor(d) || d > fvs::kMaxCommandDelaySamples)
      throw fvs::tools::UsageError("--delays: " + fvs::io::formatDouble(d) + " is no whole number of samples in [0, " +
                                   std::to_string(fvs::kMaxCommandDelaySamples) + "]");
    delays.push_back(static_cast<int>(d));
  }
  const std::vector<double> lags = numberList(o, "--lags", { 3.0, 6.5, 15.0 });
  const Outputs out(o, "plants", { "--scenario", "--urdf" }, true);
  const std::string base = fs::absolute(o.path("--scenario", "config/scenario_paper.yaml")).lexically_normal().string();
  std::vector<fvs::Plant> grid;
  try
  {
    grid = ex::plantGrid(fvs::sim::loadScenario(base).plant(), periods, delays, lags);
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(std::string("--periods, --delays, --lags: ") + e.what());
  }
  const std::size_t starts = benchmarkCount(o, out, 30, "plants");
  const std::string seed = std::to_string(o.count("--seed", 1));
  const std::string controllers = o.get("--controllers", "fuzzy-predictive,fuzzy-paper,ibvs");
  std::vector<std::string> claimed = { "summary.json", "plants.md" };
  for (const fvs::Plant& p : grid)
    claimed.push_back(ex::plantName(p) + ".yaml");
  out.claimInFolder(claimed);
  // What every plant's train and benchmark share with this run.
  std::vector<std::string> common = { "--urdf", o.path("--urdf", "urdf/scara.urdf"), "--rules-dir",
                                      o.path("--rules-dir", "config/rules") };
  if (o.has("--full-frame"))
    common.push_back("--full-frame");
  std::vector<std::string> train_flags;
  if (o.has("--paper-trials"))
    train_flags.push_back("--paper-trials");
  std::vector<ex::PlantGridRow> rows;
  for (std::size_t i = 0; i < grid.size(); ++i)
  {
    const std::string name = ex::plantName(grid[i]);
    std::fprintf(stderr, "plants: plant %zu of %zu, %s: training, then %zu starts\n", i + 1, grid.size(), name.c_str(),
                 starts);
    out.write(name + ".yaml", ex::plantScenarioYaml(base, grid[i]));
    const std::string scenario = (out.folder() / (name + ".yaml")).string();
    ex::PlantGridRow row;
    row.plant = grid[i];
    try
    {
      std::vector<std::string> train_args = { "--scenario", scenario, "--out", (out.folder() / name / "train").string(),
                                              "--date", "2026-01-01" };
      if (o.has("--trials"))
        train_args.insert(train_args.end(), { "--trials", o.get("--trials", "") });
      train_args.insert(train_args.end(), common.begin(), common.end());
      train_args.insert(train_args.end(), train_flags.begin(), train_flags.end());
      const TrainOutcome trained = trainTables(subcommandOptions(train_args, with(kCommon, kTrain)), false);
      row.identified = trained.identified;
      row.learning = trained.learning;
      row.trials_to_converge = trained.trials_to_converge;
      row.worst_final_rms_percent = trained.worst_final_rms_percent;
      std::vector<std::string> benchmark_args = { "--scenario", scenario, "--out", (out.folder() / name / "benchmark").string(),
                                                  "--fmfnn", trained.fmfnn, "--trajectories", trained.trajectories,
                                                  "--starts", std::to_string(starts), "--seed", seed,
                                                  "--controllers", controllers };
      if (o.has("--max-samples"))
        benchmark_args.insert(benchmark_args.end(), { "--max-samples", o.get("--max-samples", "") });
      if (o.has("--laws-dir"))
        benchmark_args.insert(benchmark_args.end(), { "--laws-dir", o.get("--laws-dir", "") });
      benchmark_args.insert(benchmark_args.end(), common.begin(), common.end());
      row.controllers = benchmarkTables(subcommandOptions(benchmark_args, with(with(with(kCommon, kLearnt), kLaw),
                                                                               kBenchmark)),
                                        false)
                            .controllers;
    }
    catch (const fvs::tools::UsageError&)
    {
      throw;
    }
    catch (const std::exception& e)
    {
      // A plant training refuses (or whose tables do not load) is a row of the table, not the end of the grid.
      row.failure = std::string(row.identified.transitions == 0 ? "training failed: " : "failed: ") + e.what();
      std::fprintf(stderr, "plants: %s: %s\n", name.c_str(), row.failure.c_str());
    }
    rows.push_back(std::move(row));
  }
  const ex::RunSettings settings = { { "scenario", base }, { "controllers", controllers } };
  writeSummaryAndTable(out, ex::plantGridSummaryJson(rows, starts, o.count("--seed", 1), settings),
                       ex::plantGridMarkdown(rows, starts, o.count("--seed", 1)), "plants.md");
  return 0;
}

int track(const fvs::tools::Options& o)
{
  const Outputs out(o, "track", { "--scenario", "--urdf", "--fmfnn", "--trajectories" }, true);
  out.claimInFolder({ "track.csv", "summary.json" });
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
  options.object_yaw = o.number("--object-yaw", options.object_yaw, -M_PI, M_PI);
  ex::TrackingResult result;
  try
  {
    result = ex::runTracking(rig, servo_setup.networks(), learnt.library.library, servo_setup.parameters, options);
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(e.what());
  }
  writeBag(out, learnt.library, learnt.library_path, { &result.samples });
  out.write("track.csv", ex::formatSeriesCsv(result.samples));
  out.write("summary.json", ex::trackingSummaryJson(result, options, "track.csv", servo_setup.settings()));
  std::printf("track: square from (%.4f, %.4f, %.4f) to (%.4f, %.4f, %.4f) m at %.1f mm/s, law %s, network %s: "
              "steady-state error %.3f mm (max %.3f mm over %zu samples), along the camera's Y axis %.3f mm; wrote %s\n",
              options.object_start.x(), options.object_start.y(), options.object_start.z(), options.object_end.x(),
              options.object_end.y(), options.object_end.z(), options.speed * 1000.0, servo_setup.law.c_str(),
              servo_setup.network.name().c_str(), result.steady_state_error * 1000.0, result.steady_state_error_max * 1000.0,
              result.steady_state_samples, result.steadyStateErrorY() * 1000.0, (out.folder() / "summary.json").c_str());
  // A run that lost the square or never reached the steady state is no tracking result.
  if (result.lost_samples > 0 || result.steady_state_samples == 0)
  {
    std::fprintf(stderr, "experiment: track: %s\n",
                 result.lost_samples > 0 ? ("the square was lost in " + std::to_string(result.lost_samples) +
                                            " samples (out of view or out of reach)").c_str()
                                         : "no sample in the steady state (the second half of the square's motion)");
    return 1;
  }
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
      throw fvs::tools::UsageError("missing subcommand (train, learning-rules, servo, track, ablation, compare, benchmark or plants)");
    const std::string command = argv[1];
    const std::set<std::string>& learnt = kLearnt;
    const auto options = [&](const std::set<std::string>& valued, const std::set<std::string>& flags = kFlags) {
      fvs::tools::Options o(argc - 1, argv + 1, valued, flags);
      if (!o.positional().empty())
        throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
      return o;
    };
    if (command == "train")
      return train(options(with(kCommon, kTrain), kTrainFlags));
    if (command == "learning-rules")
      return learningRules(options(with(kCommon, { "--trials", "--config" })));
    if (command == "servo")
      return servo(options(with(with(with(kCommon, learnt), kLaw), { "--start", "--law", "--network", "--fault" })));
    if (command == "ablation")
      return ablation(options(with(with(with(kCommon, learnt), kLaw), { "--start", "--networks" })));
    if (command == "compare")
      return compare(options(with(with(with(kCommon, learnt), kLaw),
                                   { "--start", "--controllers", "--ibvs-gain", "--pbvs-gain", "--adaptive-gain", "--max-samples" })));
    if (command == "benchmark")
      return benchmark(options(with(with(with(kCommon, learnt), kLaw), kBenchmark), with(kFlags, { "--track" })));
    if (command == "plants")
      return plants(options(with(kCommon, { "--periods", "--delays", "--lags", "--starts", "--seed", "--controllers",
                                            "--max-samples", "--trials", "--laws-dir" }),
                            kTrainFlags));
    if (command == "track")
      return track(options(with(with(with(kCommon, learnt), kLaw),
                                 { "--from", "--to", "--speed", "--object-yaw", "--camera", "--law", "--network" })));
    throw fvs::tools::UsageError("unknown subcommand '" + command +
                                 "' (train, learning-rules, servo, track, ablation, compare, benchmark or plants)");
  });
}
