#include "common.h"

#include <cstdio>

namespace experiment_tool
{
namespace
{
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
}  // namespace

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

LearntTables loadLearntTables(const fvs::tools::Options& o)
{
  // Validated as the ServoController nodelet validates its tables.
  const auto tables = fvs::control::loadServoTables(
      { o.path("--fmfnn", kInputDefaults.at("--fmfnn")), o.path("--trajectories", kInputDefaults.at("--trajectories")),
        fvs::estimation::EstimatorTablePaths::inDirectory(o.path("--rules-dir", "config/rules")).range });
  return LearntTables{ tables->paths.fmfnn, tables->paths.trajectory_library, tables->fmfnn, tables->trajectories,
                       tables->trajectories.library.fullSpeedF3AtD(), fvs::control::recordedPlant(*tables) };
}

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

void writeBag(const Outputs& out, const fvs::learning::TrajectoryLibraryFile& library, const std::string& library_path,
              const fvs::sim::Scenario& scenario, const std::vector<const std::vector<ex::ServoSample>*>& runs)
{
  if (!out.hasBag())
    return;
  const std::unique_ptr<fvs::bag_io::ExperimentBag> bag = out.openBag(library, library_path, scenario);
  for (std::size_t i = 0; i < runs.size(); ++i)
    bag->writeRun(*runs[i], i + 1);
  bag->close();
  std::printf("wrote %s\n", out.bag().c_str());
}

void writeSummaryAndTable(const Outputs& out, const std::string& summary, const std::string& table,
                          const std::string& table_file, bool print)
{
  out.write("summary.json", summary);
  out.write(table_file, table);
  if (print)
    std::printf("%swrote %s and %s\n", table.c_str(), (out.folder() / "summary.json").c_str(),
              (out.folder() / table_file).c_str());
}

ServoSetup makeServoSetup(const fvs::tools::Options& o)
{
  ServoSetup s{ makeRig(o), loadLearntTables(o), o.get("--law", defaultLaw()), {}, parseNetwork(o.get("--network", "learned")) };
  s.parameters = lawParameters(o, *s.setup.rig, s.learnt, s.law);
  return s;
}

std::size_t trialCount(const fvs::tools::Options& o, std::size_t fallback)
{
  const std::size_t trials = o.count("--trials", fallback, 1);
  if (trials > kMaxTrials)
    throw fvs::tools::UsageError("--trials: at most " + std::to_string(kMaxTrials));
  return trials;
}

}  // namespace experiment_tool
