// calibrate: the paper's calibration sweeps (§2, §4) in the headless simulator; writes the
// estimator's rule tables (yaw, pitch, range) as YAML, and optionally as fuzzylite FLL.
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fuzzy_visual_servo/estimation/sim_calibration.h"
#include "fuzzy_visual_servo/estimation/sweep_views.h"
#include "fuzzy_visual_servo/io/fll_export.h"
#include "fuzzy_visual_servo/io/output_path.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/ros/calibration_bag.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
const char* const kUsage =
    "usage: calibrate [--out-dir DIR] [--scenario FILE] [--urdf FILE] [--date YYYY-MM-DD] [--fll]\n"
    "                 [--beta-max RAD] [--beta-step RAD] [--angle-frames N]\n"
    "                 [--range-near M] [--range-far M] [--range-step M] [--range-rules N] [--range-frames N]\n"
    "                 [--bag SWEEP.bag [--keep-pitch PITCH.yaml] [--object-frame FRAME]]\n"
    "Runs the yaw, pitch and range sweeps in the simulator and writes DIR/yaw.yaml, DIR/pitch.yaml and\n"
    "DIR/range.yaml (DIR defaults to the current directory); --fll also writes the .fll exports.\n"
    "--bag: from a recording of the sweeps on a robot instead (launch/record_sweep.launch, with the same\n"
    "sweep options): each view's image and camera_info, its pose checked against the bag's TF (the square's\n"
    "frame, default object; the angle views at T's distance of --scenario); --keep-pitch takes the pitch table from PITCH.yaml when the bag has no pitch\n"
    "sweep (a camera held level cannot pitch, and the square was not turned).\n"
    "Deterministic: the same options and scenario give byte-identical files. --date defaults to\n"
    "$SOURCE_DATE_EPOCH or today.\n";
}

int main(int argc, char** argv)
{
  return fvs::tools::runTool("calibrate", kUsage, [&] {
  const fvs::tools::Options o(argc, argv,
                              { "--out-dir", "--scenario", "--urdf", "--date", "--beta-max", "--beta-step",
                                "--angle-frames", "--range-near", "--range-far", "--range-step", "--range-rules",
                                "--range-frames", "--bag", "--keep-pitch", "--object-frame" },
                              { "--fll", "--help" });
  if (o.has("--help"))
  {
    std::cout << kUsage;
    return 0;
  }
  if (!o.positional().empty())
    throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
  const std::string scenario_file = o.path("--scenario", "config/scenario_paper.yaml");
  const std::string urdf_file = o.path("--urdf", "urdf/scara.urdf");
  const std::string out_dir = o.get("--out-dir", ".");

  fvs::estimation::CalibrationSettings s;
  s.yaw.max_angle = s.pitch.max_angle = o.number("--beta-max", s.yaw.max_angle, 0.01, 1.4);
  s.yaw.step = s.pitch.step = o.number("--beta-step", s.yaw.step, 1e-4, s.yaw.max_angle);
  s.yaw.frames = s.pitch.frames = int(o.count("--angle-frames", s.yaw.frames, 1));
  s.range.near_distance = o.number("--range-near", s.range.near_distance, 0.01, 10.0);
  s.range.far_distance = o.number("--range-far", s.range.far_distance, 0.01, 10.0);
  if (!(s.range.near_distance < s.range.far_distance))
    throw fvs::tools::UsageError("--range-near " + std::to_string(s.range.near_distance) + " m must be less than --range-far " +
                                 std::to_string(s.range.far_distance) + " m");
  s.range.sample_step = o.number("--range-step", s.range.sample_step, 1e-4, 0.1);
  s.range.rules = int(o.count("--range-rules", s.range.rules, 2));
  s.range.frames = int(o.count("--range-frames", s.range.frames, 1));
  // Nothing is written over an input or over anything but a regular file.
  std::vector<std::string> outputs;
  for (const char* file : { "yaw", "pitch", "range" })
    for (const char* extension : { ".yaml", ".fll" })
      if (std::string(extension) == ".yaml" || o.has("--fll"))
      {
        outputs.push_back(out_dir + "/" + file + extension);
        try
        {
          fvs::io::requireOutputPath(outputs.back(), { scenario_file, urdf_file, o.get("--bag", ""),
                                                       o.get("--keep-pitch", "") });
        }
        catch (const std::invalid_argument& e)
        {
          throw fvs::tools::UsageError(e.what());
        }
      }

  fvs::io::Provenance provenance;
  provenance.tool = "fuzzy_visual_servo/calibrate";
  provenance.scenario = fvs::tools::baseName(scenario_file);
  provenance.date = fvs::tools::provenanceDate(o);
  provenance.setParameter("beta_max", s.yaw.max_angle);
  provenance.setParameter("beta_step", s.yaw.step);
  provenance.setParameter("angle_frames", s.yaw.frames);
  provenance.setParameter("range_near", s.range.near_distance);
  provenance.setParameter("range_far", s.range.far_distance);
  provenance.setParameter("range_sample_step", s.range.sample_step);
  provenance.setParameter("range_rules", s.range.rules);
  provenance.setParameter("range_frames", s.range.frames);

  const auto calibrated = [&]() -> fvs::estimation::EstimatorTables {
    if (o.has("--bag"))
    {
      // A recording of the sweeps on a robot: the camera is the one it recorded.
      const std::string bag = o.get("--bag", "");
      fvs::CalibrationBagTopics topics;
      topics.object_frame = o.get("--object-frame", topics.object_frame);
      // The angle sweeps' distance: T's, as in the simulator's calibration.
      const fvs::sim::Scenario scenario = fvs::sim::loadScenario(scenario_file);
      topics.target_distance = (scenario.points.target - scenario.object.centre).norm();
      const fvs::CalibrationRecording recording = fvs::readCalibrationBag(bag, s.detector, topics);
      provenance.scenario = fvs::tools::baseName(bag);
      fvs::io::recordCamera(recording.camera, &provenance);
      std::optional<fvs::io::RuleTable> keep_pitch;
      if (o.has("--keep-pitch"))
        keep_pitch = fvs::io::loadRuleTable(o.get("--keep-pitch", ""));
      std::cout << "calibrate: " << recording.views.size() << " views from " << bag << ", each within "
                << recording.worst_angle_error * 180.0 / M_PI << " deg and " << recording.worst_distance_error * 1000.0
                << " mm of its setting by the bag's TF"
                << (recording.views.has(fvs::estimation::SweepKind::Pitch) ? "" : "; no pitch sweep: the pitch table is "
                                                                                  + o.get("--keep-pitch", "(none given)") + "'s")
                << "\n";
      if (!recording.views.has(fvs::estimation::SweepKind::Pitch) && !keep_pitch)
        throw std::runtime_error(bag + ": no pitch sweep in the recording; give --keep-pitch PITCH.yaml");
      return fvs::estimation::calibrateFromViews(recording.views, s.yaw, s.pitch, s.range, provenance, keep_pitch);
    }
    fvs::sim::ScaraSimulator simulator(fvs::sim::loadScenario(scenario_file), urdf_file);
    // The camera the tables hold for: the pipeline measures other cameras' features in its pixels.
    fvs::io::recordCamera(simulator.intrinsics(), &provenance);
    return fvs::estimation::calibrateInSimulator(simulator, s, provenance);
  };
  const fvs::estimation::EstimatorTables tables = calibrated();
  // The three tables belong together (one camera, one calibration): all are written, or none is
  // replaced (a full disk leaves the old set whole).
  std::vector<std::pair<std::string, std::string>> files;
  const std::vector<std::pair<const char*, const fvs::io::RuleTable*>> named = {
    { "yaw", &tables.yaw }, { "pitch", &tables.pitch }, { "range", &tables.range }
  };
  for (const auto& [file, table] : named)
  {
    files.emplace_back(out_dir + "/" + file + ".yaml", fvs::io::formatRuleTable(*table));
    if (o.has("--fll"))
      files.emplace_back(out_dir + "/" + file + ".fll", fvs::io::formatRuleTableFll(*table));
  }
  fvs::io::writeFilesAtomically(files);
  for (const auto& [file, table] : named)
    std::cout << "calibrate: wrote " << out_dir << "/" << file << ".yaml (" << table->table.size() << " rules, "
              << table->input.name << " -> " << table->output.name << ")\n";
  return 0;
  });
}
