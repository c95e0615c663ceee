// estimator_accuracy: sweeps a grid of views in the headless simulator (image noise of the
// scenario) and prints the error of the fuzzy estimator beside cv::solvePnP (IPPE_SQUARE) on the
// same corners: median, p95 and max of the relative yaw and of the distance.
#include <cstdio>
#include <iostream>

#include "fuzzy_visual_servo/estimation/sim_calibration.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
const char* const kUsage =
    "usage: estimator_accuracy [--rules-dir DIR] [--scenario FILE] [--urdf FILE] [--max-yaw RAD]\n"
    "                          [--max-pitch RAD] [--near M] [--far M] [--steps N]\n"
    "Rule tables DIR/yaw.yaml, pitch.yaml, range.yaml (default: the package's config/rules).\n"
    "Grid: yaw within +-max-yaw (0.349 rad = 20 deg), depth near..far (0.15..0.35 m), bearings\n"
    "within +-15 deg, heights -1.5/0/+1.5 cm; N values of each (default 7). --max-pitch RAD > 0 adds as many\n"
    "views with the square pitched within +-max-pitch instead (default 0: none).\n";
}

int main(int argc, char** argv)
{
  return fvs::tools::runTool("estimator_accuracy", kUsage, [&] {
  const fvs::tools::Options o(argc, argv,
                              { "--rules-dir", "--scenario", "--urdf", "--max-yaw", "--max-pitch", "--near", "--far", "--steps" },
                              { "--help" });
  if (o.has("--help"))
  {
    std::cout << kUsage;
    return 0;
  }
  const std::string dir = o.path("--rules-dir", "config/rules");
  const auto tables = fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(dir));
  fvs::sim::ScaraSimulator simulator(
      fvs::sim::loadScenario(o.path("--scenario", "config/scenario_paper.yaml")),
      o.path("--urdf", "urdf/scara.urdf"));
  const double near = o.number("--near", 0.15, 0.01, 10.0), far = o.number("--far", 0.35, 0.01, 10.0);
  if (!(near < far))
    throw fvs::tools::UsageError("--near " + std::to_string(near) + " m must be less than --far " + std::to_string(far) +
                                 " m");
  const auto grid = fvs::estimation::accuracyGrid(o.number("--max-yaw", 20.0 * M_PI / 180.0, 0.0, 1.4), near, far,
                                                  int(o.count("--steps", 7, 2)),
                                                  o.number("--max-pitch", 0.0, 0.0, 1.4));
  const fvs::estimation::AccuracyReport r =
      fvs::estimation::measureAccuracy(simulator, tables, grid, fvs::features::QuadDetectorConfig());
  std::printf("estimator_accuracy: %zu of %zu views (noise sigma %.1f grey levels)\n", r.views, grid.size(),
              simulator.scenario().render.noise_sigma);
  std::printf("%-34s %9s %9s %9s\n", "error", "median", "p95", "max");
  const auto row = [](const char* name, const fvs::estimation::ErrorStatistics& s) {
    std::printf("%-34s %9.3f %9.3f %9.3f\n", name, s.median, s.p95, s.max);
  };
  row("yaw [deg], fuzzy rules", r.fuzzy_yaw_deg);
  row("yaw [deg], solvePnP IPPE_SQ", r.pnp_yaw_deg);
  row("pitch [deg], fuzzy rules", r.fuzzy_pitch_deg);
  row("pitch [deg], solvePnP IPPE_SQ", r.pnp_pitch_deg);
  row("distance [%], fuzzy rules", r.fuzzy_range_percent);
  row("distance [%], Eq. (17) as printed", r.paper_range_percent);
  row("distance [%], solvePnP", r.pnp_range_percent);
  return r.views > 0 ? 0 : 1;
  });
}
