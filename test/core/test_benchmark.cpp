// `experiment benchmark` (issue 22): seeded random starts in the scenario's envelope, every
// controller from the same starts, success rates with 95 % Wilson intervals. The interval
// against values computed independently, the draw against its envelope, the tool's output
// against itself for one seed, and the metric against a configuration that must fail.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/benchmark.h"
#include "fuzzy_visual_servo/experiments/plant_grid.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/control/law_file.h"
#include "../support/paper_rig.h"
#include "../support/run_command.h"
#include "../support/temp_dir_test.h"

namespace fuzzy_visual_servo
{
namespace
{
using namespace experiments;
namespace fs = std::filesystem;
const std::string kSource = FVS_SOURCE_DIR;
const std::string kRules = kSource + "/config/rules/";
constexpr double EPS = 1e-9;

std::string slurp(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(WilsonInterval, MatchesTheRootsOfTheScoreEquation)
{
  // The bounds p solve (k/n - p)^2 = z^2 p (1 - p) / n; these roots were computed from that
  // quadratic, not from the closed form the code uses.
  struct Known
  {
    std::size_t k, n;
    double low, high;
  };
  for (const Known& c : { Known{ 5, 10, 0.236593090512564, 0.763406909487436 },
                          Known{ 55, 100, 0.4524460299744212, 0.6438546202048804 },
                          Known{ 99, 100, 0.9455138038212931, 0.9982325679358607 },
                          Known{ 1, 3, 0.061491944720396215, 0.7923403991979523 } })
  {
    const WilsonInterval w = wilsonInterval(c.k, c.n);
    EXPECT_NEAR(w.low, c.low, EPS) << c.k << " of " << c.n;
    EXPECT_NEAR(w.high, c.high, EPS) << c.k << " of " << c.n;
  }
}

TEST(WilsonInterval, IsExactAtTheEndsAndNarrowsWithTrials)
{
  EXPECT_EQ(wilsonInterval(0, 10).low, 0.0);
  EXPECT_NEAR(wilsonInterval(0, 10).high, 0.2775327998628892, EPS);  // z^2 / (n + z^2)
  EXPECT_EQ(wilsonInterval(10, 10).high, 1.0);
  EXPECT_NEAR(wilsonInterval(10, 10).low, 1.0 - 0.2775327998628892, EPS);
  EXPECT_EQ(wilsonInterval(0, 0).low, 0.0);
  EXPECT_EQ(wilsonInterval(0, 0).high, 1.0);
  // 100 of 100 still leaves a 95 % chance that the true rate is as low as 96.3 %.
  EXPECT_NEAR(wilsonInterval(100, 100).low, 0.963, 1e-3);
  double width = 1.0;
  for (std::size_t n : { 10u, 100u, 1000u, 10000u })
  {
    const WilsonInterval w = wilsonInterval(n / 2, n);
    EXPECT_LT(w.high - w.low, width) << n;
    EXPECT_LE(w.low, 0.5);
    EXPECT_GE(w.high, 0.5);
    width = w.high - w.low;
  }
  EXPECT_THROW(wilsonInterval(3, 2), std::invalid_argument);
}

TEST(BenchmarkStarts, AreDrawnInTheEnvelopeWithTheSquareInViewAndDependOnlyOnTheSeed)
{
  auto rig = test_support::makePaperRig();
  const sim::BenchmarkEnvelope& e = *rig->scenario().benchmark;
  const BenchmarkStarts a = drawBenchmarkStarts(*rig, e, 40, 7);
  const BenchmarkStarts b = drawBenchmarkStarts(*rig, e, 40, 7);
  const BenchmarkStarts other = drawBenchmarkStarts(*rig, e, 40, 8);
  ASSERT_EQ(a.poses.size(), 40u);
  std::size_t same_as_other = 0;
  for (std::size_t i = 0; i < a.poses.size(); ++i)
  {
    const sim::CameraPose& p = a.poses[i];
    EXPECT_GE(p.position.x(), e.x.x());
    EXPECT_LE(p.position.x(), e.x.y());
    EXPECT_GE(p.position.y(), e.y.x());
    EXPECT_LE(p.position.y(), e.y.y());
    EXPECT_GE(p.position.z(), e.z.x());
    EXPECT_LE(p.position.z(), e.z.y());
    EXPECT_GE(p.yaw, e.yaw.x());
    EXPECT_LE(p.yaw, e.yaw.y());
    EXPECT_EQ(p.pitch, 0.0);  // the SCARA's
    EXPECT_NO_THROW(rig->placeCamera(p));
    EXPECT_EQ(p.position, b.poses[i].position);
    EXPECT_EQ(p.yaw, b.poses[i].yaw);
    same_as_other += p.position == other.poses[i].position ? 1 : 0;
  }
  EXPECT_EQ(a.redrawn_not_in_view, b.redrawn_not_in_view);
  EXPECT_EQ(same_as_other, 0u);
  // The paper's envelope reaches past the field of view: some draws are refused and drawn again.
  EXPECT_GT(a.redrawn_not_in_view, 0u);
  EXPECT_THROW(drawBenchmarkStarts(*rig, e, kMaxBenchmarkStarts + 1, 1), std::invalid_argument);
  // An envelope with no start in view is refused, not drawn for ever.
  sim::BenchmarkEnvelope away = e;
  away.yaw = Eigen::Vector2d(2.5, 3.0);  // looking away from the square
  EXPECT_THROW(drawBenchmarkStarts(*rig, away, 1, 1), std::invalid_argument);
}

TEST(BenchmarkStatistics, SplitTheStartsInThirdsByDistanceAndCountOnlyWhatTheTruthConfirms)
{
  std::vector<BenchmarkRun> runs(7);
  std::vector<const BenchmarkRun*> all;
  for (std::size_t i = 0; i < runs.size(); ++i)
  {
    runs[i].start_index = i;
    runs[i].distance_to_target = 0.1 + 0.01 * static_cast<double>(i);
    runs[i].samples = 10 + i;
    runs[i].final_error = 1e-4 * static_cast<double>(i + 1);
    runs[i].verdict = i == 3 ? BenchmarkVerdict::FalseArrival : i == 5 ? BenchmarkVerdict::NotArrived
                                                                      : BenchmarkVerdict::Success;
    all.push_back(&runs[i]);
  }
  const BenchmarkStatistics s = benchmarkStatistics(all);
  EXPECT_EQ(s.starts, 7u);
  EXPECT_EQ(s.successes, 5u);
  EXPECT_EQ(s.false_arrivals, 1u);
  EXPECT_NEAR(s.success_rate, 5.0 / 7.0, EPS);
  EXPECT_EQ(s.samples_median, 12.0);  // of 10, 11, 12, 14, 16: the successes only
  EXPECT_EQ(s.samples_p90, 16.0);
  EXPECT_EQ(s.samples_max, 16.0);
  EXPECT_NEAR(s.final_error_max, 7e-4, EPS);  // over every run, failures included
  EXPECT_TRUE(std::isnan(benchmarkStatistics({ &runs[5] }).samples_median));
}

class BenchmarkTool : public test_support::TempDirTest
{
protected:
  BenchmarkTool() : TempDirTest("fvs_benchmark") {}

  test_support::CommandResult benchmark(const std::string& out, const std::string& extra) const
  {
    return test_support::runCommand(std::string(EXPERIMENT_TOOL) + " benchmark --scenario " + kSource +
                                    "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf --rules-dir " +
                                    kRules + " --laws-dir " + kSource + "/config --fmfnn " + kRules +
                                    "fmfnn.yaml --trajectories " + kRules + "trajectories.yaml --out " + path(out) +
                                    " " + extra);
  }
};

TEST_F(BenchmarkTool, TheSameSeedGivesTheSameFilesByteForByte)
{
  const std::string options = "--starts 4 --seed 3 --controllers fuzzy-predictive,ibvs";
  const test_support::CommandResult first = benchmark("a", options);
  ASSERT_EQ(first.status, 0) << first.output;
  const test_support::CommandResult second = benchmark("b", options);
  ASSERT_EQ(second.status, 0) << second.output;
  for (const char* file : { "summary.json", "benchmark.md", "runs.csv" })
  {
    EXPECT_FALSE(slurp(fs::path(path("a")) / file).empty()) << file;
    EXPECT_EQ(slurp(fs::path(path("a")) / file), slurp(fs::path(path("b")) / file)) << file;
  }
  EXPECT_NE(first.output.find("benchmark: start 4 of 4 done"), std::string::npos) << first.output;
  const std::string summary = slurp(fs::path(path("a")) / "summary.json");
  for (const char* field : { "\"wilson_low\"", "\"wilson_high\"", "\"samples_p90\"", "\"overshoot_max_mm\"",
                             "\"by_distance\"", "\"controller\": \"ibvs\"" })
    EXPECT_NE(summary.find(field), std::string::npos) << field;
  // Another seed, other starts.
  ASSERT_EQ(benchmark("c", "--starts 4 --seed 4 --controllers fuzzy-predictive,ibvs").status, 0);
  EXPECT_NE(slurp(fs::path(path("a")) / "runs.csv"), slurp(fs::path(path("c")) / "runs.csv"));
}

TEST_F(BenchmarkTool, ABadConfigurationFailsTheMetric)
{
  // A metric must be able to fail: every network weight 11 mm flies into the square (the
  // ablation's constant network), and an unknown or repeated controller is refused.
  const test_support::CommandResult bad = benchmark("bad", "--starts 6 --controllers fuzzy-predictive --network constant:11");
  ASSERT_EQ(bad.status, 0) << bad.output;
  EXPECT_NE(slurp(fs::path(path("bad")) / "summary.json").find("\"successes\": 0,"), std::string::npos)
      << slurp(fs::path(path("bad")) / "benchmark.md");
  const test_support::CommandResult twice = benchmark("twice", "--starts 2 --controllers ibvs,ibvs");
  EXPECT_EQ(twice.status, 2) << twice.output;
  EXPECT_NE(twice.output.find("named twice"), std::string::npos) << twice.output;
  EXPECT_EQ(benchmark("many", "--starts 100001").status, 2);
  EXPECT_FALSE(fs::exists(path("twice")));
}

TEST(TrackingMotions, AreDrawnOnTheSphereInTheSpeedRangeAndDependOnlyOnTheSeed)
{
  auto rig = test_support::makePaperRig();
  const TrackingOptions base = TrackingOptions::fromScenario(rig->scenario());
  const TrackingEnvelope envelope;
  const TrackingMotions a = drawTrackingMotions(*rig, base, envelope, 40, 3);
  ASSERT_EQ(a.motions.size(), 40u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double above = 0.0;
  for (const TrackingOptions& m : a.motions)
  {
    EXPECT_EQ(m.object_start, base.object_start);
    EXPECT_FALSE(m.camera_start) << "the camera starts at T";
    EXPECT_GE(m.speed, envelope.speed_min);
    EXPECT_LE(m.speed, envelope.speed_max);
    const Eigen::Vector3d path = m.object_end - m.object_start;
    EXPECT_NEAR(path.norm(), m.speed * envelope.duration, 1e-12);
    mean += path.normalized();
    above += path.z() > 0.0 ? 1.0 : 0.0;
  }
  // Any direction: neither the line of sight's nor one hemisphere's.
  EXPECT_LT((mean / 40.0).norm(), 0.35);
  EXPECT_GT(above, 8.0);
  EXPECT_LT(above, 32.0);
  const TrackingMotions again = drawTrackingMotions(*rig, base, envelope, 40, 3);
  const TrackingMotions other = drawTrackingMotions(*rig, base, envelope, 40, 4);
  for (std::size_t i = 0; i < a.motions.size(); ++i)
  {
    EXPECT_EQ(again.motions[i].object_end, a.motions[i].object_end);
    EXPECT_EQ(again.motions[i].speed, a.motions[i].speed);
  }
  EXPECT_NE(other.motions[0].object_end, a.motions[0].object_end);
  TrackingEnvelope bad = envelope;
  bad.speed_min = 0.0;
  EXPECT_THROW(drawTrackingMotions(*rig, base, bad, 1, 1), std::invalid_argument);
  bad = envelope;
  bad.speed_max = 0.5 * bad.speed_min;
  EXPECT_THROW(drawTrackingMotions(*rig, base, bad, 1, 1), std::invalid_argument);
  bad = envelope;
  bad.duration = std::nan("");
  EXPECT_THROW(drawTrackingMotions(*rig, base, bad, 1, 1), std::invalid_argument);
}

TEST_F(BenchmarkTool, TrackingIsTheSameForOneSeedAndAMetricThatCanFail)
{
  // --track: seeded motions of the square; the same seed gives the same files, and a network
  // of constant 11 mm steps (the ablation's) tracks far worse than the learnt one.
  const std::string options = "--track --starts 3 --seed 2 --controllers fuzzy-predictive,ibvs";
  ASSERT_EQ(benchmark("a", options).status, 0);
  const test_support::CommandResult second = benchmark("b", options);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("benchmark --track: motion 3 of 3 done"), std::string::npos) << second.output;
  for (const char* file : { "summary.json", "benchmark.md", "runs.csv" })
  {
    EXPECT_FALSE(slurp(fs::path(path("a")) / file).empty()) << file;
    EXPECT_EQ(slurp(fs::path(path("a")) / file), slurp(fs::path(path("b")) / file)) << file;
  }
  ASSERT_EQ(benchmark("bad", "--track --starts 3 --seed 2 --controllers fuzzy-predictive --network constant:11").status, 0);
  const YAML::Node good = YAML::LoadFile(path("a") + "/summary.json");
  const YAML::Node bad = YAML::LoadFile(path("bad") + "/summary.json");
  ASSERT_EQ(good["controllers"][0]["controller"].as<std::string>(), "fuzzy-predictive");
  EXPECT_EQ(good["controllers"][0]["tracked"].as<int>(), 3);
  EXPECT_GT(bad["controllers"][0]["steady_error_median_mm"].as<double>(),
            3.0 * good["controllers"][0]["steady_error_median_mm"].as<double>());
  EXPECT_EQ(benchmark("fault", "--track --starts 2 --fault drop=0.1").status, 2);
  EXPECT_FALSE(fs::exists(path("fault")));
}

TEST(PlantGrid, EachPlantKeepsTheSpeedsPerSecondAndItsScenarioLoadsBackAsThatPlant)
{
  const std::string base = kSource + "/config/scenario_paper.yaml";
  const Plant paper = sim::loadScenario(base).plant();
  const std::vector<Plant> grid = plantGrid(paper, { 0.04, 0.16 }, { 0, 3 }, { 3.0, 15.0 });
  ASSERT_EQ(grid.size(), 8u);
  std::set<std::string> names;
  for (const Plant& p : grid)
  {
    names.insert(plantName(p));
    EXPECT_NEAR(p.max_translation / p.visual_period, paper.max_translation / paper.visual_period, 1e-12);
    EXPECT_NEAR(p.max_rotation / p.visual_period, paper.max_rotation / paper.visual_period, 1e-12);
    EXPECT_EQ(p.rotation_lag_pole, p.lag_pole);
    // The scenario written for it is that plant, every other field the base's.
    const fs::path file = fs::temp_directory_path() / ("fvs_plant_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(file) << plantScenarioYaml(base, p);
    const sim::Scenario loaded = sim::loadScenario(file.string());
    fs::remove(file);
    EXPECT_EQ(loaded.plant(), p) << plantName(p) << "\n" << plantScenarioYaml(base, p);
    EXPECT_EQ(loaded.points.target, sim::loadScenario(base).points.target);
  }
  EXPECT_EQ(names.size(), grid.size()) << "one folder per plant";
  EXPECT_EQ(plantName(grid.front()), "T0.04_d0_a3");
  EXPECT_EQ(grid.front().visual_period, 0.04) << "periods outermost";
  EXPECT_EQ(grid[1].lag_pole, 15.0) << "lags innermost";
  EXPECT_THROW(plantGrid(paper, {}, { 1 }, { 6.5 }), std::invalid_argument);
  try
  {
    plantGrid(paper, { 0.16 }, { 1 }, { -2.0 });
    ADD_FAILURE() << "a negative lag pole accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("lag_pole"), std::string::npos) << e.what();
  }
}

TEST_F(BenchmarkTool, PlantsTrainsAndBenchmarksEveryPlantOfItsGrid)
{
  // Two plants, two starts: the table has a row for each, with the plant identified from its
  // own recording and Eq. (11)'s parameters derived from it.
  const std::string command = std::string(EXPERIMENT_TOOL) + " plants --periods 0.16 --delays 1,2 --lags 6.5 --starts 2 "
                              "--trials 2 --controllers fuzzy-predictive --full-frame --scenario " + kSource +
                              "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf --rules-dir " + kRules +
                              " --laws-dir " + kSource + "/config --out " + path("grid");
  const test_support::CommandResult r = test_support::runCommand(command);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("plants: plant 2 of 2, T0.16_d2_a6.5"), std::string::npos) << r.output;
  const std::string table = slurp(fs::path(path("grid")) / "plants.md");
  EXPECT_NE(table.find("| 0.16 | 1 | 6.5 | 1, 6.50 | 3, 1e-06 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 0.16 | 2 | 6.5 | 2, "), std::string::npos) << table;
  const YAML::Node summary = YAML::LoadFile(path("grid") + "/summary.json");
  ASSERT_EQ(summary["plants"].size(), 2u);
  EXPECT_EQ(summary["plants"][1]["identified"]["command_delay_samples"].as<int>(), 2);
  // The trials of the late plant predict the delay beyond one sample: Eq. (11) learns as on the
  // paper's delay, d = 3 (docs/paper_notes.md, "Trials that predict the delay").
  EXPECT_EQ(summary["plants"][1]["credit_delay"].as<int>(), 3);
  EXPECT_EQ(summary["plants"][0]["controllers"][0]["starts"].as<int>(), 2);
  EXPECT_TRUE(fs::exists(fs::path(path("grid")) / "T0.16_d2_a6.5" / "train" / "fmfnn.yaml"));
  EXPECT_TRUE(fs::exists(fs::path(path("grid")) / "T0.16_d2_a6.5" / "benchmark" / "runs.csv"));
  // A plant no scenario can hold is refused before anything runs.
  const test_support::CommandResult bad =
      test_support::runCommand(std::string(EXPERIMENT_TOOL) + " plants --delays 1.5 --scenario " + kSource +
                               "/config/scenario_paper.yaml --out " + path("bad"));
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--delays"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(path("bad")));
}

/// `experiment train` then `experiment servo` (A1..A4) on one plant of the grid, in `dir`.
class LatePlantTraining : public test_support::TempDirTest
{
protected:
  LatePlantTraining() : TempDirTest("fvs_late_plant") {}

  struct Trained
  {
    YAML::Node summary;                    ///< train's summary.json
    test_support::CommandResult train;     ///< train's status and output
    test_support::CommandResult servo;     ///< servo's, from A1..A4 with the tables train wrote
  };

  Trained trainAndServo(double period, int delay, double lag, const std::string& dir, const std::string& extra = "")
  {
    Plant plant = sim::loadScenario(kSource + "/config/scenario_paper.yaml").plant();
    plant = plantGrid(plant, { period }, { delay }, { lag }).front();
    const std::string scenario = path(dir + ".yaml");
    std::ofstream(scenario) << plantScenarioYaml(kSource + "/config/scenario_paper.yaml", plant);
    const std::string common = " --full-frame --scenario " + scenario + " --urdf " + kSource + "/urdf/scara.urdf --rules-dir " +
                               kRules;
    Trained t;
    t.train = test_support::runCommand(std::string(EXPERIMENT_TOOL) + " train" + common + " --out " + path(dir) + " " + extra);
    if (t.train.status != 0)
      return t;
    t.summary = YAML::LoadFile(path(dir) + "/summary.json");
    t.servo = test_support::runCommand(std::string(EXPERIMENT_TOOL) + " servo" + common + " --laws-dir " + kSource +
                                       "/config --fmfnn " + path(dir) +
                                       "/fmfnn.yaml --trajectories " + path(dir) + "/trajectories.yaml --out " +
                                       path(dir + "_servo"));
    return t;
  }
};

TEST_F(LatePlantTraining, ALatePlantIsTrainedByTrialsThatPredictItsDelayAndNotByThePapersTrials)
{
  // Issue 22: at the paper's 0.16 s with two samples of command delay the paper's trials, a
  // static map from area to step, ring about T and training never converged (frozen RMS 1.4 %
  // after 10 trials), and the servo did not arrive. The trials now predict the delay beyond one
  // sample away; their ablation (--paper-trials) is the paper's law on that plant, and fails.
  const Trained predicted = trainAndServo(0.16, 2, 6.5, "predicted");
  ASSERT_EQ(predicted.train.status, 0) << predicted.train.output;
  EXPECT_NE(predicted.train.output.find("the trials run the predictive law"), std::string::npos) << predicted.train.output;
  ASSERT_FALSE(predicted.summary["trials_to_converge"].IsNull()) << predicted.train.output;
  EXPECT_LE(predicted.summary["trials_to_converge"].as<int>(), 10);
  EXPECT_EQ(predicted.servo.status, 0) << predicted.servo.output;  // every start arrived, none falsely

  const Trained paper = trainAndServo(0.16, 2, 6.5, "paper", "--paper-trials");
  ASSERT_EQ(paper.train.status, 0) << paper.train.output;
  EXPECT_NE(paper.train.output.find("the trials run the paper's law"), std::string::npos) << paper.train.output;
  EXPECT_TRUE(paper.summary["trials_to_converge"].IsNull()) << paper.train.output;
  EXPECT_EQ(paper.servo.status, 1) << paper.servo.output;
}

TEST_F(LatePlantTraining, TrainedOnItsOwnPlantTheServoArrivesFromA1ToA4OnEachCornerOfTheGrid)
{
  // Issue 22's test list: train with the defaults, then servo from A1..A4, on plants with a
  // command delay of 0, 2 and 3 samples and lag poles of 3 and 15 1/s, at the paper's period.
  for (int delay : { 0, 2, 3 })
    for (double lag : { 3.0, 15.0 })
    {
      const std::string name = "d" + std::to_string(delay) + "_a" + std::to_string(static_cast<int>(lag));
      const Trained t = trainAndServo(0.16, delay, lag, name);
      ASSERT_EQ(t.train.status, 0) << name << ": " << t.train.output;
      ASSERT_FALSE(t.summary["trials_to_converge"].IsNull()) << name << ": " << t.train.output;
      EXPECT_LE(t.summary["trials_to_converge"].as<int>(), 10) << name;
      EXPECT_EQ(t.servo.status, 0) << name << ": " << t.servo.output;
    }
}

/// The predictive law with the shipped tables from `count` seeded starts of the paper's
/// envelope (or A1..A4 when count is 0) on the paper's plant with `delay` samples of command
/// delay and images `late` samples late; `adjust` changes the law's parameters.
class PlantLatency : public ::testing::Test
{
protected:
  void SetUp() override
  {
    learned = learning::loadFmfnnSet(kRules + "fmfnn.yaml");
    library = learning::loadTrajectoryLibrary(kRules + "trajectories.yaml").library;
  }

  BenchmarkStatistics run(int delay, int late, std::size_t count, const std::string& network = "learned",
                          const std::function<void(control::ServoParameters&)>& adjust = nullptr) const
  {
    sim::Scenario scenario = sim::loadScenario(kSource + "/config/scenario_paper.yaml");
    scenario.timing.command_delay_samples = delay;
    return runOn(scenario, late, count, network, adjust);
  }

  /// The same on `scenario`'s plant.
  BenchmarkStatistics runOn(const sim::Scenario& scenario, int late, std::size_t count,
                            const std::string& network = "learned",
                            const std::function<void(control::ServoParameters&)>& adjust = nullptr) const
  {
    auto rig = test_support::makeRig(scenario);
    control::ServoParameters law = control::applyLawFile(kSource + "/config/law_predictive.yaml",
                                                         rig->servoParameters(library->fullSpeedF3AtD()));
    if (adjust)
      adjust(law);
    const BenchmarkOptions options;
    const learning::FmfnnSet networks = chooseNetworks(NetworkChoice::parse(network), *learned, *library);
    TaughtControllers taught(*rig, { comparedController("fuzzy-predictive", law, law) }, networks, *library,
                             options.comparison);
    sim::FaultSettings faults;
    faults.delay_samples = late;
    faults.jitter_ms = jitter_ms;
    rig->setFaults(faults);
    BenchmarkStarts starts;
    if (count == 0)
      starts.poses = testStarts(rig->scenario());
    else
      starts = drawBenchmarkStarts(*rig, *rig->scenario().benchmark, count, 5);
    return runBenchmark(*rig, taught, starts, options).controllers.at(0).all;
  }

  std::optional<learning::FmfnnSetFile> learned;
  std::optional<learning::TrajectoryLibrary> library;
  double jitter_ms = 0.0;  ///< the runs' jitter fault [ms]
};

TEST_F(PlantLatency, ImagesThatArriveLateAreActedOnAsLateAndTheServoArrives)
{
  // Issue 22: with the shipped tables, images one sample late made 49 of 100 starts fail. The
  // law reads each image's age from its stamp and plans over it.
  const BenchmarkStatistics late = run(1, 1, 10);
  EXPECT_GE(late.successes, 9u);
  EXPECT_EQ(late.false_arrivals, 0u);
  EXPECT_GE(run(1, 2, 0).successes, 4u) << "two samples late, A1..A4";
}

TEST_F(PlantLatency, JitterWithinASampleChangesNothingAndWholeSamplesLateAreActedOnAsLate)
{
  // Issue 22's jitter=MS: each image a random 0..MS ms late, stamped with its exposure. An image
  // that arrives within its own sample has its command start on schedule: the age, rounded
  // down, is 0, and the runs are those without jitter (rounded to the nearest, as before, an
  // image 80-160 ms late was taken a whole sample late: median 26 samples against 21 over 100
  // seeded starts, measured). Up to 1.5 samples late, the late ones are acted on as late.
  const BenchmarkStatistics on_time = run(1, 0, 10);
  jitter_ms = 160.0;
  const BenchmarkStatistics within = run(1, 0, 10);
  EXPECT_EQ(within.successes, on_time.successes);
  EXPECT_EQ(within.samples_median, on_time.samples_median);
  EXPECT_EQ(within.final_error_max, on_time.final_error_max);
  jitter_ms = 240.0;
  const BenchmarkStatistics beyond = run(1, 0, 10);
  EXPECT_GE(beyond.successes, 9u);
  EXPECT_EQ(beyond.false_arrivals, 0u);
}

TEST_F(PlantLatency, APlantWithAnotherCommandDelayArrivesWithTheShippedTablesWhenTheLawKnowsIt)
{
  for (int delay : { 0, 2, 3 })
  {
    const BenchmarkStatistics s = run(delay, 0, 0);
    EXPECT_EQ(s.successes, 4u) << "command delay " << delay << ", A1..A4";
  }
}

TEST_F(PlantLatency, ALawToldTheWrongDelayFailsOnThatPlant)
{
  // The metric can fail: two samples of command delay, the law told one (and not reading the
  // images' age, which is 0 here) flies past T by millimetres and takes longer (its arrivals,
  // revoked while the images disagree, come late); told two, it stops within the tolerance.
  const BenchmarkStatistics wrong =
      run(2, 0, 10, "learned", [](control::ServoParameters& p) { p.command_delay_samples = 1; });
  const BenchmarkStatistics told = run(2, 0, 10);
  EXPECT_GE(told.successes, 9u);
  EXPECT_LE(told.overshoot_max, 1e-3);
  EXPECT_GT(wrong.overshoot_max, 3e-3);
  EXPECT_GT(wrong.samples_median, told.samples_median + 3.0);
}

TEST_F(PlantLatency, ARobotWithAnotherLagArrivesWithTheShippedTablesAndModel)
{
  // Issue 22's mismatch goal: the lag pole halved or doubled, the law modelling the tables'
  // plant (6.5/s, not told). With the shipped tables this was 51 and 60 of 100: crediting the
  // motion under way as the networks' plant had it (credit_learnt_motion) lets the servo close
  // the last millimetres from rest; without it (its ablation) a slow robot overshoots and comes
  // to rest where the networks' step vanishes, millimetres before T.
  sim::Scenario slow = sim::loadScenario(kSource + "/config/scenario_paper.yaml");
  slow.motion.lag_pole = slow.motion.rotation_lag_pole = 3.25;
  sim::Scenario fast = slow;
  fast.motion.lag_pole = fast.motion.rotation_lag_pole = 13.0;
  const auto tables_model = [](control::ServoParameters& p) { p.lag_pole = 6.5; };
  EXPECT_GE(runOn(slow, 0, 10, "learned", tables_model).successes, 9u);
  EXPECT_GE(runOn(fast, 0, 10, "learned", tables_model).successes, 9u);
  const BenchmarkStatistics ablated = runOn(slow, 0, 10, "learned", [&](control::ServoParameters& p) {
    tables_model(p);
    p.credit_learnt_motion = false;
  });
  EXPECT_LE(ablated.successes, 7u);
  // The credit does not replace the networks: with every weight 11 mm it flies into the square.
  EXPECT_EQ(runOn(slow, 0, 4, "constant:11", tables_model).successes, 0u);
}

TEST_F(PlantLatency, TheLearntNetworksAndTheirHorizonAreWhatServesAtAnotherLatency)
{
  // Ablation of what the latency model adds: Psi evaluated on the image's own area instead of
  // the area the networks' one-sample plant would have shown (network_latency_samples = the
  // plant's latency) overshoots T on a two-sample plant and arrives later; with the horizon but every weight 11 mm
  // instead of the learnt networks the camera flies into the square. The networks serve.
  const BenchmarkStatistics no_horizon =
      run(2, 0, 10, "learned", [](control::ServoParameters& p) { p.network_latency_samples = 2; });
  const BenchmarkStatistics horizon = run(2, 0, 10);
  EXPECT_GT(no_horizon.overshoot_max, 3.0 * horizon.overshoot_max);
  EXPECT_GT(no_horizon.samples_median, horizon.samples_median);
  EXPECT_EQ(run(2, 0, 4, "constant:11").successes, 0u);
}

}  // namespace
}  // namespace fuzzy_visual_servo
