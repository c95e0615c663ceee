// make_retrain_playback_bag: writes test/data/retrain_playback.bag, the small recording the
// playback rostest (test/ros/retrain_playback.test) plays into the FuzzyEstimator and
// ServoController nodelets, and snapshots the tables it was made with into
// test/data/retrain_playback/ so that the test does not depend on the shipped tables.
//
// It runs the servo from one start (default A1) to T in the headless simulator with the same core
// objects the nodelets chain (ScaraSim -> FeatureExtractor -> FuzzyEstimator -> ServoController)
// and the nodelets' default parameters, and writes what record.launch records of such a run:
// features, estimate, camera_motion, servo_state, trajectory_samples (D->T only, numbered as the
// ServoController numbers them), the latched reference_trajectories and rig_description, and the
// simulator's ground_truth/camera_pose and ground_truth/object_pose at each image. Deterministic: the same
// tables and scenario give a byte-identical bag. Regenerate it from the repository root as
// docs/record_retrain.md (section 4) says: with --rules-dir test/data/retrain_playback into a
// temporary folder, then copy the bag; --out-dir test/data --force writes a new snapshot of
// config/rules/ beside it.
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/control/servo_session.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/ros/experiment_bag.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;
namespace fs = std::filesystem;

namespace
{
const char* const kUsage =
    "usage: make_retrain_playback_bag --out-dir DIR [--scenario FILE] [--urdf FILE] [--rules-dir DIR] [--laws-dir DIR]\n"
    "                                 [--start x,y,z] [--max-samples N] [--force]\n"
    "Servos from --start (default A1 of the scenario) to T in the headless simulator with the tables of\n"
    "--rules-dir (yaw, pitch, range, fmfnn, trajectories .yaml; default the package's config/rules) and\n"
    "writes DIR/retrain_playback.bag plus a copy of the tables in DIR/retrain_playback/; --force replaces\n"
    "an existing bag.\n";

constexpr const char* kTables[] = { "yaw.yaml", "pitch.yaml", "range.yaml", "fmfnn.yaml", "trajectories.yaml" };
constexpr std::size_t kSettleSamples = 4;  // recorded after ARRIVED

}  // namespace

int main(int argc, char** argv)
{
  return fvs::tools::runTool("make_retrain_playback_bag", kUsage, [&] {
    const fvs::tools::Options o(argc, argv,
                                { "--out-dir", "--scenario", "--urdf", "--rules-dir", "--laws-dir", "--start", "--max-samples" },
                                { "--force", "--help" });
    if (o.has("--help"))
    {
      std::cout << kUsage;
      return 0;
    }
    if (!o.has("--out-dir"))
      throw fvs::tools::UsageError("--out-dir is required");
    const fs::path out_dir = o.get("--out-dir", "");
    const fs::path rules_dir = o.path("--rules-dir", "config/rules");
    const fvs::sim::Scenario scenario = fvs::sim::loadScenario(o.path("--scenario", "config/scenario_paper.yaml"));
    const std::size_t max_samples = o.count("--max-samples", 300, 1);
    const Eigen::Vector3d start =
        o.has("--start") ? fvs::tools::parsePoint("--start", o.get("--start", "")) : scenario.points.test_starts.at(0);

    // The run on the tables as read now; the copies in the snapshot are written byte for byte
    // after the bag, so that a failure anywhere leaves nothing of this run behind (issue 26).
    const fs::path snapshot = out_dir / "retrain_playback";
    std::map<std::string, std::string> texts;
    for (const char* table : kTables)
      texts[table] = fvs::io::readTextFile((rules_dir / table).string());
    const auto estimator_tables =
        fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(rules_dir.string()));
    const auto tables = fvs::control::loadServoTables({ (rules_dir / "fmfnn.yaml").string(),
                                                        (rules_dir / "trajectories.yaml").string(),
                                                        (rules_dir / "range.yaml").string() });
    fvs::experiments::ExperimentRig rig(scenario, o.path("--urdf", "urdf/scara.urdf"), estimator_tables);
    // The ServoController nodelet's defaults: F3^D of the full-speed class, the library's
    // sampling period, the scenario's limits (config/servo_controller.yaml), the default law's
    // file (servo_controller.launch loads it).
    const fvs::learning::TrajectoryLibrary& library = tables->trajectories.library;
    fvs::control::ServoParameters parameters = fvs::control::applyLawFile(
        o.path("--laws-dir", "config") + "/law_" + fvs::control::toString(fvs::control::kDefaultLaw) + ".yaml",
        rig.servoParameters(library.fullSpeedF3AtD()));
    parameters.sample_period = library.samplePeriod();
    fvs::experiments::ServoRunner runner(rig, tables, parameters);
    fvs::experiments::ServoRunOptions run_options;
    run_options.max_samples = max_samples;
    run_options.settle_samples = kSettleSamples - 1;  // runServo() keeps settle_samples + 1 ARRIVED images
    const fvs::experiments::ServoRun run = fvs::experiments::runServo(runner, start, 0.0, run_options);
    if (!run.metrics.arrived)
      throw std::runtime_error("the servo from the start has not arrived after " + std::to_string(max_samples) +
                               " visual samples");

    // What this run makes, removed again should any of it fail: the folders it creates, the
    // bag and the snapshot's files it adds (a file that was there and was replaced, with
    // --force, stays replaced).
    std::vector<fs::path> made;
    const auto makeFolder = [&made](const fs::path& folder) {
      std::vector<fs::path> missing;
      for (fs::path f = folder; !f.empty() && !fs::exists(f); f = f.parent_path())
        missing.push_back(f);
      fs::create_directories(folder);
      made.insert(made.end(), missing.rbegin(), missing.rend());
    };
    const fs::path bag_path = out_dir / "retrain_playback.bag";
    try
    {
      makeFolder(out_dir);
      const bool bag_existed = fs::exists(bag_path);
      {
        fvs::bag_io::ExperimentBag bag(bag_path.string(), tables->trajectories, "retrain_playback/trajectories.yaml",
                                       scenario, o.has("--force"));
        if (!bag_existed)
          made.push_back(bag_path);
        bag.writeRun(run.samples, 1);  // the first start call of a ServoController
        bag.close();
      }
      makeFolder(snapshot);
      for (const char* table : kTables)
      {
        const fs::path file = snapshot / table;
        if (!fs::exists(file))
          made.push_back(file);
        fvs::io::writeFileAtomically(file.string(), texts.at(table));
      }
    }
    catch (...)
    {
      for (auto it = made.rbegin(); it != made.rend(); ++it)
      {
        std::error_code ignored;
        fs::remove(*it, ignored);
      }
      throw;
    }
    std::size_t d_to_t_samples = 0, trajectory_class = 0;
    for (const fvs::experiments::ServoSample& s : run.samples)
      if (s.trajectory_sample)
      {
        ++d_to_t_samples;
        trajectory_class = s.trajectory_sample->trajectory_class;
      }
    std::cout << "make_retrain_playback_bag: wrote " << bag_path.string() << " (" << run.samples.size()
              << " visual samples, " << d_to_t_samples << " in D->T, class " << trajectory_class << ") and the tables in "
              << snapshot.string() << "\n";
    return 0;
  });
}
