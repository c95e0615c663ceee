// retrain: retrains the FMFNN tables (§3, Eq. 11) from recorded bags, open loop along the
// recorded D->T samples or closed loop in the headless simulator along the recorded reference
// trajectories, and writes the new table atomically, after everything was read and validated.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <system_error>
#include <vector>

#include <ros/init.h>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/io/camera_record.h"
#include "fuzzy_visual_servo/io/output_path.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/plant_identification.h"
#include "fuzzy_visual_servo/learning/recording_rig.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/ros/calibration_bag.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;
namespace fs = std::filesystem;

namespace
{
const char* const kUsage =
    "usage: retrain --bag IN.bag [--bag MORE.bag ...] --table CURRENT.yaml --out NEW.yaml\n"
    "               [--mode open-loop|closed-loop] [--trajectories FILE] [--date YYYY-MM-DD]\n"
    "               [--rule printed|paper_sign|membership_weighted] [--eta RATE] [--credit-delay N]\n"
    "  closed loop: [--trials N] [--seed S] [--hold N] [--start x,y,z ...] [--scenario FILE] [--urdf FILE]\n"
    "               [--rules-dir DIR]\n"
    "Retrains the FMFNN set CURRENT.yaml (Eq. 11) from the bags and writes NEW.yaml. The same bag file\n"
    "given twice (under one name or two) is refused: each recording is learnt from once. So is a bag\n"
    "recorded on another robot kind or square (its rig_description) or in another camera's pixels (its\n"
    "features' fx, fy, cx, cy) than CURRENT.yaml records (robot, object_side, camera_*; the paper's\n"
    "rig when it records none): retraining adapts the tables to another plant, not to other data.\n"
    "  open-loop   (default when the bags hold trajectory_samples): replays the recorded D->T samples,\n"
    "              each trial once, starting from CURRENT.yaml's weights; for recordings of a real robot.\n"
    "  closed-loop (default when the bags hold reference_trajectories but no trajectory_samples): trains\n"
    "              in the headless simulator along the bags'\n"
    "              reference_trajectories, as `experiment train` does, for N trials per class (default:\n"
    "              the trials recorded in CURRENT.yaml, else 10); --seed sets the image noise seed.\n"
    "The trajectory library comes from the bags' reference_trajectories, or from --trajectories when\n"
    "they have none. Learning parameters default to those recorded in CURRENT.yaml. Deterministic:\n"
    "the same bags, table, mode, options and date give byte-identical output; --date defaults to\n"
    "$SOURCE_DATE_EPOCH or today. NEW.yaml is written atomically and never over an input.\n"
    "\n"
    "usage: retrain --identify --bag IN.bag [--bag MORE.bag ...] --trajectories CURRENT.yaml --out NEW.yaml\n"
    "               [--object-side M] [--date YYYY-MM-DD]\n"
    "Identifies the robot's command delay and translation lag pole from the identification moves the bags\n"
    "hold (launch/record_sweep.launch: images with the commands answered to them, IdentificationCommand on\n"
    "identification_command), from the images alone (the square's distance from its corners, M its side\n"
    "[m], default 0.04), and writes the trajectory library CURRENT.yaml with that plant as NEW.yaml (its\n"
    "visual period from the images' stamps; the rotations' pole and the per-sample limits kept), for the\n"
    "servo_controller's fmfnn tables. A recording that cannot identify them is refused.\n"
    "\n"
    "usage: retrain --linear-moves --bag IN.bag [--bag MORE.bag ...] --trajectories CURRENT.yaml --out NEW.yaml\n"
    "               [--table CURRENT_FMFNN.yaml --table-out NEW_FMFNN.yaml] [--date YYYY-MM-DD]\n"
    "Makes the desired trajectories F3^R (Sec. 5) from the linear moves the bags hold (launch/record_sweep.launch\n"
    "linear_move_starts:=[[x,y,z],...]: LinearMoveImage on linear_move_image), F3 from the images and the\n"
    "distance to T from TF, with one D: where the first start's move decelerates, its plan's t_D plus\n"
    "CURRENT.yaml's command delay (retrain --identify writes the robot's). Writes CURRENT.yaml with that\n"
    "library as NEW.yaml (its plant kept; the images must come at its visual period). With --table, also the\n"
    "initial networks of Eq. (3) for the new library in CURRENT_FMFNN.yaml's layout, with Eq. (11)'s rate and\n"
    "credit delay for the library's plant, as NEW_FMFNN.yaml, which the servo's learning trials and retraining\n"
    "start from. A move recorded without its last image (not at rest at T) is left out and said so; a start\n"
    "without a whole move is refused.\n";

std::string joined(const std::vector<std::string>& items, const char* separator)
{
  std::string text;
  for (const std::string& item : items)
    text += (text.empty() ? "" : separator) + item;
  return text;
}

/// Refuses an output that is one of the inputs (also through another spelling or a link), or
/// that exists and is not a regular file.
void requireOutput(const std::string& out, const std::vector<std::string>& inputs)
{
  try
  {
    fvs::io::requireOutputPath(out, inputs, fvs::io::Replace::RegularFile, "--out");
  }
  catch (const std::invalid_argument& e)
  {
    throw fvs::tools::UsageError(e.what());
  }
}

std::string fixed(double value, int digits)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

/// Everything retraining reads, all of it validated before anything is learnt or written.
struct Inputs
{
  std::vector<std::string> bags;
  std::string table_path;
  fvs::learning::FmfnnSetFile table;
  fvs::learning::RecordingRig rig;  ///< the table's (learning::recordedRig())
  fvs::bag_io::RetrainingInput recording;
  fvs::ReferenceLibrary reference;
  std::string library_source;  ///< where the library was read, for messages

  const fvs::learning::TrajectoryLibrary& library() const { return reference.library; }
};

/// The library of the bags, or of --trajectories when they hold none; both must agree.
fvs::ReferenceLibrary chooseLibrary(const fvs::tools::Options& o, const fvs::bag_io::RetrainingInput& recording)
{
  if (!o.has("--trajectories"))
  {
    if (!recording.library)
      throw std::runtime_error("the bags hold no reference_trajectories message (fuzzy_visual_servo/"
                               "ReferenceTrajectories), so the desired trajectories F3^R are unknown; record "
                               "reference_trajectories with the run (launch/record.launch) or give --trajectories FILE");
    return *recording.library;
  }
  const std::string path = o.get("--trajectories", "");
  fvs::learning::TrajectoryLibraryFile file = fvs::learning::loadTrajectoryLibrary(path);
  fvs::ReferenceLibrary library{ file.name, path, file.library,
                                         fvs::learning::recordedStarts(file.provenance, file.library.size(), path) };
  if (recording.library && recording.library->library != library.library)
    throw std::runtime_error(path + " is another trajectory library than the reference_trajectories of " +
                             recording.library_bag + "; give the library the bags were recorded with, or none");
  return library;
}

fvs::learning::LearningParameters learningParameters(const fvs::tools::Options& o, const fvs::io::Provenance& recorded,
                                                     const std::string& source)
{
  return fvs::tools::learningParametersFrom(o, fvs::learning::recordedLearningParameters(recorded, {}, source));
}

fvs::learning::FmfnnSetFile retrainOpenLoop(const Inputs& in, const fvs::learning::LearningParameters& learning)
{
  std::size_t done = 0, missing = 0;
  const std::size_t total = in.recording.segments.size();
  const fvs::learning::RetrainingResult result = fvs::learning::retrainOpenLoop(
      in.table.set, in.library(), in.recording.segments, learning, [&](const fvs::learning::SegmentReport& r) {
        std::cout << "segment " << ++done << "/" << total << ": " << r.source << ", trial " << r.trial << ", class "
                  << r.trajectory_class << ": " << r.samples << " samples, " << r.updates
                  << " updates, recorded RMS F3 error " << fixed(r.rms_f3_error, 1) << " px^2, final "
                  << fixed(r.final_f3_error, 1) << " px^2"
                  << (r.missing ? ", " + std::to_string(r.missing) + " sample(s) of t missing (lost in the recording?)" : "")
                  << "\n";
        missing += r.missing;
      });
  if (missing > 0)
    std::cerr << "retrain: warning: " << missing << " D->T sample(s) missing in the recording: each gap costs the "
              << "credit delay's updates after it, so these tables are not what the robot learnt online\n";
  const fvs::learning::RetrainingSummary& s = result.summary;
  std::vector<std::string> per_class;
  for (std::size_t c = 0; c < s.segments_per_class.size(); ++c)
    per_class.push_back("class " + std::to_string(c) + ": " + std::to_string(s.segments_per_class[c]));
  std::cout << "retrained open loop: " << s.samples << " samples used (" << s.updates << " updates of Eq. 11) in "
            << s.segments.size() << " D->T trajectories (" << joined(per_class, ", ") << ") from " << in.bags.size()
            << (in.bags.size() == 1 ? " bag\n" : " bags\n")
            << "recorded RMS F3 error, first -> last trajectory of each class: " << fixed(s.rms_f3_error_first, 1)
            << " -> " << fixed(s.rms_f3_error_last, 1) << " px^2\n"
            << "largest change of a rule's step k lambda_i: " << fixed(s.max_step_change * 1e3, 4) << " mm\n";

  fvs::learning::FmfnnSetFile out{ in.table.name, in.table.provenance, result.networks };
  fvs::learning::recordLearning(learning, &out.provenance);
  fvs::learning::recordRig(in.rig, &out.provenance);  // the bags' rig, checked to be the table's
  out.provenance.parameters["retrain_samples"] = std::to_string(s.samples);
  out.provenance.parameters["retrain_segments"] = std::to_string(s.segments.size());
  return out;
}

fvs::learning::FmfnnSetFile retrainClosedLoop(const fvs::tools::Options& o, const Inputs& in,
                                              const fvs::learning::LearningParameters& learning)
{
  const std::string scenario_file = o.path("--scenario", "config/scenario_paper.yaml");
  const std::string urdf_file = o.path("--urdf", "urdf/scara.urdf");
  const std::string rules_dir = o.path("--rules-dir", "config/rules");
  fvs::sim::Scenario scenario = fvs::sim::loadScenario(scenario_file);
  if (o.has("--seed"))
    scenario.seed = std::uint64_t(o.count("--seed", 0));
  if (std::abs(scenario.timing.visual_period - in.library().samplePeriod()) > 1e-12)
    throw std::runtime_error(scenario_file + ": timing.visual_period " + std::to_string(scenario.timing.visual_period) +
                             " s, but the reference trajectories (" + in.library_source + ") were recorded every " +
                             std::to_string(in.library().samplePeriod()) + " s");

  const std::vector<std::string> given = o.all("--start");
  std::vector<Eigen::Vector3d> starts;
  if (!given.empty())
  {
    if (given.size() != in.library().size())
      throw fvs::tools::UsageError(std::to_string(given.size()) + " --start given for " +
                                   std::to_string(in.library().size()) + " trajectory classes (one per class, in class order)");
    for (const std::string& s : given)
      starts.push_back(fvs::tools::parsePoint("--start", s));
  }
  else
    for (std::size_t c = 0; c < in.reference.starts.size(); ++c)
    {
      if (!in.reference.starts[c])
        throw std::runtime_error(in.library_source + ": trajectories[" + std::to_string(c) +
                                 "].start: unknown, so closed-loop retraining does not know where class " +
                                 std::to_string(c) + " starts; give --start x,y,z once per class");
      starts.push_back(*in.reference.starts[c]);
    }

  fvs::experiments::TrainingOptions options;
  options.learning = learning;
  options.layout = fvs::learning::recordedLayout(in.table.provenance, options.layout, in.table_path);
  options.slope = fvs::learning::recordedSlope(in.table.provenance, options.slope, in.table_path);
  options.hold_samples = o.count("--hold", fvs::learning::recordedCount(in.table.provenance, "hold_samples",
                                                                      options.hold_samples, in.table_path));
  const std::size_t trials = fvs::learning::recordedCount(in.table.provenance, "trials", options.trials, in.table_path);
  options.trials = o.count("--trials", trials > 0 ? trials : options.trials, 1);

  const auto tables =
      fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(rules_dir));
  fvs::experiments::ExperimentRig rig(scenario, urdf_file, tables);
  // The simulator must be the rig the table and the recorded reference trajectories are of.
  const fvs::learning::RecordingRig simulated = rig.recordingRig();
  fvs::learning::requireSameRig(fvs::learning::RecordedRig{ scenario_file, simulated.robot, simulated.object_side,
                                                            "robot.kind, object.side", simulated.camera,
                                                            "camera (the features' camera, with --rules-dir's range table)" },
                                in.rig, in.table_path);
  const fvs::experiments::TrainingResult result =
      fvs::experiments::trainNetworks(rig, in.library(), starts, options, [&](const fvs::experiments::TrialResult& t) {
        std::cout << "class " << t.trajectory_class << " trial " << t.trial << "/" << options.trials
                  << ": RMS F3 error " << fixed(t.rms_f3_error, 1) << " px^2, final F3 error "
                  << fixed(t.final_f3_error, 1) << " px^2\n";
      });
  double first = 0.0;
  double last = 0.0;
  for (const fvs::experiments::ClassTraining& c : result.classes)
  {
    first += c.trials.front().rms_f3_error / double(result.classes.size());
    last += c.trials.back().rms_f3_error / double(result.classes.size());
  }
  std::cout << "retrained closed loop: " << in.library().size() << " trajectory classes x " << options.trials
            << " trials in the simulator (seed " << scenario.seed << ")\n"
            << "RMS F3 error, trial 1 -> trial " << options.trials << " (mean over classes): " << fixed(first, 1)
            << " -> " << fixed(last, 1) << " px^2; "
            << (result.trials_to_converge > 0 ? "converged from trial " + std::to_string(result.trials_to_converge)
                                              : std::string("not converged"))
            << "\n";

  fvs::io::Provenance provenance;
  fvs::learning::recordTraining(options.layout, options.slope, options.learning, options.trials, &provenance);
  provenance.parameters["hold_samples"] = std::to_string(options.hold_samples);
  provenance.parameters["seed"] = std::to_string(scenario.seed);
  provenance.scenario = fvs::tools::baseName(scenario_file);
  fvs::learning::recordRig(simulated, &provenance);
  return fvs::learning::FmfnnSetFile{ in.table.name, provenance, result.networks };
}

}  // namespace

namespace
{
/// Issue 26, row 10: the same bag given twice (under one name or two) trained twice. Refused,
/// naming both; a bag that cannot be read is left for the reader to name.
void refuseRepeatedRecordings(const std::vector<std::string>& bags)
{
  for (std::size_t i = 0; i < bags.size(); ++i)
    for (std::size_t j = i + 1; j < bags.size(); ++j)
    {
      std::error_code error;
      if (std::filesystem::equivalent(bags[i], bags[j], error) && !error)
        throw fvs::tools::UsageError("--bag " + bags[j] + ": the same file as --bag " + bags[i] +
                                     "; each recording is learnt from once");
    }
}
/// [m] How far a camera at rest at a linear move's start must have come toward T before an image
/// counts as taken in motion: ten times the sweep driver's rest criterion per image, a tenth of
/// the first sample's travel on a robot as slow as a 1 1/s lag.
constexpr double kStartedMoving = 5e-5;

/// [m] Two moves whose plans start this close start at the same L_i: a move begun again after a
/// lost image starts where the driver placed the camera again, within its position tolerance.
constexpr double kSameStart = 1e-3;

/// retrain --linear-moves: the library of the bags' linear moves, into a copy of the library file
/// (and, with --table, the initial networks for it).
int linearMoves(const fvs::tools::Options& o, const std::vector<std::string>& bags)
{
  for (const char* key : { "--mode", "--trials", "--seed", "--rule", "--eta", "--credit-delay", "--start", "--hold",
                           "--scenario", "--urdf", "--rules-dir", "--object-side" })
    if (o.has(key))
      throw fvs::tools::UsageError(std::string(key) + " does not apply to --linear-moves, which learns no network");
  if (!o.has("--trajectories") || !o.has("--out"))
    throw fvs::tools::UsageError("--linear-moves needs --trajectories and --out");
  if (o.has("--table") != o.has("--table-out"))
    throw fvs::tools::UsageError("--table and --table-out go together with --linear-moves");
  const std::string library_path = o.get("--trajectories", "");
  const std::string out_path = o.get("--out", "");
  const std::string table_out = o.get("--table-out", "");
  std::vector<std::string> inputs = bags;
  inputs.push_back(library_path);
  if (o.has("--table"))
    inputs.push_back(o.get("--table", ""));
  requireOutput(out_path, inputs);
  if (!table_out.empty())
  {
    inputs.push_back(out_path);
    requireOutput(table_out, inputs);
  }
  const std::string date = fvs::tools::provenanceDate(o);

  // Everything is read and validated before anything is written.
  fvs::learning::TrajectoryLibraryFile library = fvs::learning::loadTrajectoryLibrary(library_path);
  const fvs::Plant plant = library.plant.value_or(fvs::Plant());
  std::optional<fvs::learning::FmfnnSetFile> table;
  if (o.has("--table"))
    table = fvs::learning::loadFmfnnSet(o.get("--table", ""));
  // Each start (moves within kSameStart of one another share it), in the order first recorded,
  // with its last whole move.
  struct Start
  {
    Eigen::Vector3d position;
    std::string first_move;  ///< names the first move recorded from it
    std::optional<fvs::learning::LinearMoveSeries> last_whole;
  };
  std::vector<Start> starts;
  std::optional<fvs::CameraIntrinsics> camera;
  std::string camera_bag;
  std::vector<std::string> names;
  for (const std::string& bag : bags)
  {
    const fvs::LinearMoveBagRecording r = fvs::readLinearMoveBag(bag, fvs::features::QuadDetectorConfig());
    if (!(std::abs(r.visual_period - plant.visual_period) <= 0.01 * plant.visual_period))
      throw std::runtime_error(bag + ": images every " + fixed(r.visual_period, 4) + " s, but " + library_path +
                               " records a plant with one every " + fixed(plant.visual_period, 4) +
                               " s: give the robot's plant (retrain --identify)");
    if (!camera)
    {
      camera = r.camera;
      camera_bag = bag;
    }
    else if (!(r.camera == *camera))
      throw std::runtime_error(bag + ": another camera than " + camera_bag + "'s: one camera per library");
    std::cout << "retrain: " << bag << ": " << r.moves.size() << " linear moves, " << r.images << " images, one every "
              << fixed(r.visual_period, 4) << " s\n";
    for (const fvs::RecordedLinearMove& m : r.moves)
    {
      const std::string name = bag + ": linear move " + std::to_string(m.run) + " from " +
                               "(" + fixed(m.start.x(), 4) + ", " + fixed(m.start.y(), 4) + ", " +
                               fixed(m.start.z(), 4) + ") m";
      auto start = std::find_if(starts.begin(), starts.end(),
                                [&](const Start& p) { return (p.position - m.start).norm() <= kSameStart; });
      if (start == starts.end())
        start = starts.insert(starts.end(), Start{ m.start, name, std::nullopt });
      if (!m.complete)
      {
        std::cout << "retrain: " << name << " ends before the camera came to rest at T: not used\n";
        continue;
      }
      // The robot starts on the plan's deceleration `command_delay_samples` images after it is
      // commanded: D is where the camera itself starts to slow down, as in the simulator's
      // linear move, which the robot's own controller executes without that delay.
      fvs::learning::LinearMoveSeries s{ name, m.time, m.f3, m.distance_to_target,
                                         m.deceleration_start_time + plant.command_delay_samples * plant.visual_period };
      // Its images at rest before the robot started on the plan (its command delay): the first
      // image in motion is the first farther than kStartedMoving from where it stood.
      const auto moving = std::find_if(m.distance_to_target.begin(), m.distance_to_target.end(),
                                       [&](double d) { return d < m.distance_to_target.front() - kStartedMoving; });
      if (moving == m.distance_to_target.end())
        throw std::runtime_error(name + ": the camera never moved more than " + fixed(kStartedMoving * 1e3, 2) +
                                 " mm toward T (TF world -> camera)");
      s.images_before_motion = std::size_t(moving - m.distance_to_target.begin());
      start->last_whole = std::move(s);
    }
    names.push_back(fvs::tools::baseName(bag));
  }
  std::vector<fvs::learning::LinearMoveSeries> series;
  for (Start& start : starts)
  {
    if (!start.last_whole)
      throw std::runtime_error(start.first_move + ": no move from this start ends at rest at T (LinearMoveImage.last): "
                               "record it again; the library would lack its class");
    series.push_back(std::move(*start.last_whole));
  }
  if (series.size() < 2)
    throw std::runtime_error(joined(bags, ", ") + ": whole linear moves from " + std::to_string(series.size()) +
                             " start(s): at least two starts are needed to tell approaches apart by delta F3 at D");
  const std::vector<fvs::learning::CutLinearMove> cut = fvs::learning::cutDesiredTrajectories(series, plant.visual_period);
  std::vector<std::size_t> order(cut.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cut[a].trajectory.delta_f3_at_d < cut[b].trajectory.delta_f3_at_d;
  });
  std::vector<fvs::learning::DesiredTrajectory> trajectories;
  std::vector<Eigen::Vector3d> class_starts;
  for (const std::size_t i : order)
  {
    class_starts.push_back(starts[i].position);
    const fvs::learning::CutLinearMove& c = cut[i];
    std::cout << "retrain: " << series[i].name << ": D " << fixed(series[i].distance_to_target[c.index_of_d] * 1000.0, 1)
              << " mm before T at " << fixed(c.speed_at_d * 1000.0, 1) << " mm/s, delta_F3 at D "
              << fixed(c.trajectory.delta_f3_at_d, 2) << " px^2, F3^D " << fixed(c.trajectory.f3_at_d, 1)
              << " px^2, F3^T " << fixed(c.trajectory.f3_at_t, 1) << " px^2, " << c.trajectory.size()
              << " reference samples\n";
    trajectories.push_back(c.trajectory);
  }
  library.library = fvs::learning::TrajectoryLibrary(plant.visual_period, std::move(trajectories));
  // The learning trials start where the classes' moves started, as in §5 (the simulator's
  // experiment train moves them to where the servo passes D as the move did; the robot has no
  // simulator to find those): the servo's learning trials and closed-loop retraining read them.
  for (auto p = library.provenance.parameters.begin(); p != library.provenance.parameters.end();)
    p = p->first.rfind("start_", 0) == 0 ? library.provenance.parameters.erase(p) : std::next(p);
  library.provenance.parameters["starts"] = "linear_move_starts";
  fvs::learning::recordStarts(class_starts, &library.provenance);
  library.provenance.tool = "fuzzy_visual_servo/retrain --linear-moves";
  library.provenance.parameters["linear_move_bags"] = joined(names, ",");
  library.provenance.parameters["linear_move_library"] = fvs::tools::baseName(library_path);
  library.provenance.setParameter("linear_move_d_delay_samples", double(plant.command_delay_samples));
  fvs::io::recordCamera(*camera, &library.provenance);
  library.provenance.date = date;
  std::optional<fvs::learning::FmfnnSetFile> initial;
  if (table)
  {
    const std::string table_path = o.get("--table", "");
    const fvs::learning::FmfnnLayout layout =
        fvs::learning::recordedLayout(table->provenance, fvs::learning::FmfnnLayout(), table_path);
    const double slope = fvs::learning::recordedSlope(table->provenance, 1.0, table_path);
    initial = fvs::learning::FmfnnSetFile{ table->name + "_initial", table->provenance,
                                           fvs::learning::initialFmfnnSet(library.library, layout, slope) };
    initial->provenance.tool = library.provenance.tool;
    initial->provenance.parameters["trials"] = "0";
    // Eq. (11)'s rate and credit delay for the library's plant, as experiment train derives them,
    // so that retraining from these networks learns on that plant by default.
    fvs::learning::recordLearning(fvs::learning::learningParametersFor(fvs::networkCommandDelay(plant), plant.lag_pole,
                                                                       plant.visual_period),
                                  &initial->provenance);
    initial->provenance.parameters["linear_move_bags"] = joined(names, ",");
    fvs::io::recordCamera(*camera, &initial->provenance);
    initial->provenance.date = date;
  }
  fvs::learning::saveTrajectoryLibrary(library, out_path);
  std::cout << "retrain: wrote " << out_path << " (" << library.library.size() << " desired trajectories)\n";
  if (initial)
  {
    fvs::learning::saveFmfnnSet(*initial, table_out);
    std::cout << "retrain: wrote " << table_out << " (the initial networks of Eq. (3) for it)\n";
  }
  return 0;
}

/// retrain --identify: the plant of the bags' identification moves, into a copy of the library.
int identifyPlant(const fvs::tools::Options& o, const std::vector<std::string>& bags)
{
  for (const char* key : { "--table", "--mode", "--trials", "--seed", "--rule", "--eta", "--credit-delay", "--start",
                           "--hold", "--scenario", "--urdf", "--rules-dir" })
    if (o.has(key))
      throw fvs::tools::UsageError(std::string(key) + " does not apply to --identify, which learns nothing");
  if (o.has("--table-out"))
    throw fvs::tools::UsageError("--table-out applies to --linear-moves");
  if (!o.has("--trajectories") || !o.has("--out"))
    throw fvs::tools::UsageError("--identify needs --trajectories and --out");
  const std::string library_path = o.get("--trajectories", "");
  const std::string out_path = o.get("--out", "");
  std::vector<std::string> inputs = bags;
  inputs.push_back(library_path);
  requireOutput(out_path, inputs);
  fvs::IdentificationBagTopics topics;
  topics.object_side = o.number("--object-side", topics.object_side);
  if (!(topics.object_side > 0.0))
    throw fvs::tools::UsageError("--object-side must be > 0 [m]");
  const std::string date = fvs::tools::provenanceDate(o);

  // Everything is read and validated before anything is written.
  fvs::learning::TrajectoryLibraryFile library = fvs::learning::loadTrajectoryLibrary(library_path);
  std::vector<fvs::learning::IdentificationRun> runs;
  double period = 0.0;
  std::string period_bag;
  std::vector<std::string> names;
  for (const std::string& bag : bags)
  {
    const fvs::IdentificationRecording r = fvs::readIdentificationBag(bag, fvs::features::QuadDetectorConfig(), topics);
    if (period_bag.empty())
    {
      period = r.visual_period;
      period_bag = bag;
    }
    else if (!(std::abs(r.visual_period - period) <= 0.01 * period))
      throw std::runtime_error(bag + ": images every " + fixed(r.visual_period, 4) + " s, but " + period_bag +
                               "'s every " + fixed(period, 4) + " s: one robot, one visual period");
    std::cout << "retrain: " << bag << ": " << r.runs.size() << " identification moves, " << r.images << " images ("
              << r.lost << " without the square), one every " << fixed(r.visual_period, 4) << " s\n";
    runs.insert(runs.end(), r.runs.begin(), r.runs.end());
    names.push_back(fvs::tools::baseName(bag));
  }
  const std::string source = joined(bags, ", ") + " (identification moves)";
  const fvs::learning::PlantIdentification identified = fvs::learning::identifyPlant(runs, period, source);
  std::cout << "retrain: plant identified: " << fvs::learning::describeIdentification(identified) << "\n";
  if (!(std::abs(library.library.samplePeriod() - period) <= 0.01 * period))
    throw std::runtime_error(library_path + ": its reference trajectories F3^R were recorded every " +
                             fixed(library.library.samplePeriod(), 4) + " s, but the robot's images come every " +
                             fixed(period, 4) + " s (" + period_bag +
                             "): record the linear moves at the robot's visual period (experiment train)");
  fvs::Plant plant = library.plant.value_or(fvs::Plant());
  const fvs::Plant before = plant;
  plant.visual_period = library.library.samplePeriod();
  plant.command_delay_samples = identified.command_delay_samples;
  plant.lag_pole = fvs::learning::recordedPole(identified.lag_pole);
  std::cout << "retrain: " << library_path << " recorded " << (library.plant ? fvs::describePlant(before) : "no plant")
            << "; " << out_path << " records " << fvs::describePlant(plant) << "\n";
  library.plant = plant;
  library.provenance.tool = "fuzzy_visual_servo/retrain --identify";
  library.provenance.parameters["identification_bags"] = joined(names, ",");
  library.provenance.parameters["identification_library"] = fvs::tools::baseName(library_path);
  library.provenance.setParameter("identification_residual", identified.residual);
  library.provenance.setParameter("identification_gain", identified.gain);
  library.provenance.date = date;
  fvs::learning::saveTrajectoryLibrary(library, out_path);
  std::cout << "retrain: wrote " << out_path << "\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  // roslaunch (launch/retrain.launch) appends __name:= and __log:= arguments.
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  std::vector<char*> stripped;
  for (std::string& a : args)
    stripped.push_back(a.data());
  return fvs::tools::runTool("retrain", kUsage, [&] {
    const fvs::tools::Options o(int(stripped.size()), stripped.data(),
                                { "--bag", "--table", "--out", "--mode", "--trials", "--seed", "--rule", "--eta",
                                  "--credit-delay", "--trajectories", "--date", "--start", "--hold", "--scenario",
                                  "--urdf", "--rules-dir", "--object-side", "--table-out" },
                                { "--help", "--identify", "--linear-moves" });
    if (o.has("--help"))
    {
      std::cout << kUsage;
      return 0;
    }
    if (!o.positional().empty())
      throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
    const std::vector<std::string> bags = o.all("--bag");
    if (bags.empty())
      throw fvs::tools::UsageError("--bag is required");
    refuseRepeatedRecordings(bags);
    if (o.has("--identify") && o.has("--linear-moves"))
      throw fvs::tools::UsageError("--identify and --linear-moves are two runs: first --identify, then --linear-moves "
                                   "with the library it wrote");
    if (o.has("--identify"))
      return identifyPlant(o, bags);
    if (o.has("--linear-moves"))
      return linearMoves(o, bags);
    if (o.has("--table-out"))
      throw fvs::tools::UsageError("--table-out applies to --linear-moves");
    if (o.has("--object-side"))
      throw fvs::tools::UsageError("--object-side applies to --identify");
    if (!o.has("--table") || !o.has("--out"))
      throw fvs::tools::UsageError("--table and --out are required");
    const std::string table_path = o.get("--table", "");
    const std::string out_path = o.get("--out", "");
    std::vector<std::string> inputs = bags;
    inputs.push_back(table_path);
    for (const char* key : { "--trajectories", "--scenario", "--urdf" })
      if (o.has(key))
        inputs.push_back(o.get(key, ""));
    requireOutput(out_path, inputs);
    const std::string date = fvs::tools::provenanceDate(o);

    std::string mode = o.get("--mode", "");
    if (!mode.empty() && mode != "open-loop" && mode != "closed-loop")
      throw fvs::tools::UsageError("--mode: '" + mode + "' is neither open-loop nor closed-loop");

    // Everything is read and validated before anything is learnt or written.
    fvs::learning::FmfnnSetFile table = fvs::learning::loadFmfnnSet(table_path);
    if (mode.empty())
    {
      // Closed loop only for bags of reference trajectories alone; a bag with neither is refused
      // as open-loop input, with the topics it does hold.
      std::size_t samples = 0, references = 0;
      for (const fvs::bag_io::BagInventory& b : fvs::bag_io::inspectBags(bags))
      {
        samples += b.trajectory_samples;
        references += b.reference_trajectories;
      }
      mode = samples == 0 && references > 0 ? "closed-loop" : "open-loop";
    }
    const bool open_loop = mode == "open-loop";
    if (open_loop)
      for (const char* key : { "--trials", "--seed", "--start", "--hold", "--scenario", "--urdf", "--rules-dir" })
        if (o.has(key))
          throw fvs::tools::UsageError(std::string(key) +
                                       " applies to closed-loop retraining; open loop replays each recorded trial once");
    fvs::bag_io::BagRequirements requirements;
    requirements.trajectory_samples = open_loop;
    requirements.reference_trajectories = !open_loop && !o.has("--trajectories");
    fvs::bag_io::RetrainingInput recording = fvs::bag_io::readRetrainingBags(bags, requirements);
    // Issue 26, rows 8 and 10: a recording of another robot kind, square or camera is other data.
    const fvs::learning::RecordingRig table_rig = fvs::learning::recordedRig(table.provenance, table_path);
    for (const fvs::learning::RecordedRig& r : recording.rigs)
      fvs::learning::requireSameRig(r, table_rig, table_path);
    fvs::learning::refuseRepeatedSegments(recording.segments);
    fvs::ReferenceLibrary reference = chooseLibrary(o, recording);
    const std::string library_source =
        o.has("--trajectories") ? reference.source : recording.library_bag + ", topic reference_trajectories";
    const Inputs in{ bags,          table_path,           std::move(table), table_rig, std::move(recording),
                     std::move(reference), library_source };
    fvs::learning::requireMatchingClasses(in.table.set, in.library(),
                                          in.table_path + " and the trajectory library of " + in.library_source);
    const fvs::learning::LearningParameters learning = learningParameters(o, in.table.provenance, in.table_path);
    std::cout << "retrain: " << mode << " from " << joined(in.bags, ", ") << "; table " << in.table_path << " ("
              << in.table.set.size() << " networks); " << fvs::learning::toString(learning.rule)
              << ", eta " << learning.eta << ", credit delay " << learning.credit_delay << "\n";
    for (const fvs::learning::RecordedRig& r : in.recording.rigs)
      std::cout << fvs::learning::describeRigCheck(r) << "\n";

    fvs::learning::FmfnnSetFile out = open_loop ? retrainOpenLoop(in, learning) : retrainClosedLoop(o, in, learning);
    std::vector<std::string> bag_names;
    for (const std::string& b : in.bags)
      bag_names.push_back(fvs::tools::baseName(b));
    out.provenance.tool = "fuzzy_visual_servo/retrain";
    out.provenance.parameters["retrain_mode"] = mode;
    out.provenance.parameters["retrain_bags"] = joined(bag_names, ",");
    out.provenance.parameters["retrain_table"] = fvs::tools::baseName(in.table_path);
    out.provenance.date = date;
    fvs::learning::saveFmfnnSet(out, out_path);
    std::cout << "retrain: wrote " << out_path << "\n";
    return 0;
  });
}
