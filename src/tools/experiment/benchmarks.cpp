// experiment compare, benchmark and plants: the fuzzy laws beside ViSP's servos from the same
// starts, on seeded random starts, and on every plant of a grid after training on it.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "fuzzy_visual_servo/experiments/comparison.h"
#include "fuzzy_visual_servo/experiments/plant_grid.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "subcommands.h"

namespace experiment_tool
{
namespace
{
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
}  // namespace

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

int benchmark(const fvs::tools::Options& o)
{
  if (o.has("--track"))
    return trackingBenchmark(o);
  benchmarkTables(o, true);
  return 0;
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

}  // namespace experiment_tool
