// experiment servo, ablation and track: from any start to T with the learnt tables (Fig. 10),
// the laws and networks side by side, and T kept on a moving square (Fig. 11).
#include <cmath>
#include <cstdio>

#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "subcommands.h"

namespace experiment_tool
{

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
  writeBag(out, learnt.library, learnt.library_path, rig.scenario(), series);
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
  writeBag(out, learnt.library, learnt.library_path, rig.scenario(), { &result.samples });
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

}  // namespace experiment_tool
