// The headless experiments of §5 on the real simulator: servo (Fig. 10), training (Fig. 9),
// tracking (Fig. 11), the shipped FMFNN tables as the experiment tool makes them, bad starts.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
namespace
{
namespace fs = std::filesystem;

constexpr double EPS = 1e-12;  // [m], geometry computed in closed form
const std::string kSource = FVS_SOURCE_DIR;
const std::string kRules = kSource + "/config/rules/";

// The goals of Fig. 10 and 11 (paper in brackets): D->T mean path error 1 mm [2 mm], final error
// 0.5 mm, A->D path ratio 1.01 ["almost linear"], tracking at 3 mm/s 0.2 mm [0.5 mm].
constexpr double kPathErrorGoal = 1e-3;    // [m]
constexpr double kFinalErrorGoal = 5e-4;   // [m]
constexpr double kPathRatioGoal = 1.01;    // [1]
constexpr double kTrackingGoal = 2e-4;     // [m]

std::string slurp(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The documented options of the shipped tables (docs/experiments.md).
TrainingOptions documentedTraining()
{
  TrainingOptions o;
  o.learning.credit_delay = 3;
  o.learning.eta = 1e-6;
  return o;
}

class ExperimentsTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    rig = std::make_unique<ExperimentRig>(
        sim::loadScenario(kSource + "/config/scenario_paper.yaml"), kSource + "/urdf/scara.urdf",
        estimation::loadEstimatorTables({ kRules + "yaw.yaml", kRules + "pitch.yaml", kRules + "range.yaml" }));
    networks = learning::loadFmfnnSet(kRules + "fmfnn.yaml").set;
    const learning::TrajectoryLibrary library = learning::loadTrajectoryLibrary(kRules + "trajectories.yaml").library;
    f3_at_d = library.trajectory(fullSpeedClass(library)).f3_at_d;
  }

  ServoRun servoFrom(const Eigen::Vector3d& start, double yaw = 0.0)
  {
    ServoRunner runner(*rig, *networks, rig->servoParameters(f3_at_d));
    return runServo(runner, start, yaw);
  }

  void expectServoGoals(const ServoRun& run)
  {
    const ServoMetrics& m = run.metrics;
    EXPECT_TRUE(m.arrived);
    EXPECT_LE(m.final_error, kFinalErrorGoal);
    EXPECT_LE(m.dt_path_error_mean, kPathErrorGoal);
    EXPECT_LE(m.ad_path_ratio, kPathRatioGoal);
    EXPECT_GE(m.ad_path_ratio, 1.0 - 1e-9);  // no path is shorter than the straight line
    EXPECT_GT(m.samples_a_to_d, 0u);
  }

  std::unique_ptr<ExperimentRig> rig;
  std::optional<learning::FmfnnSet> networks;  // the shipped config/rules/fmfnn.yaml
  double f3_at_d = 0.0;                         // of its full-speed class
};

TEST_F(ExperimentsTest, ServoFromA1MeetsThePathAndArrivalGoals)
{
  expectServoGoals(servoFrom(rig->scenario().points.test_starts.front()));
}

TEST_F(ExperimentsTest, ServoFromAStartNotInTheScenarioMeetsTheGoals)
{
  // Off the learning line sideways and below it, looking along robot +X.
  expectServoGoals(servoFrom(Eigen::Vector3d(0.15, 0.62, 0.09)));
}

TEST_F(ExperimentsTest, ServoFromTheSameStartIsDeterministic)
{
  const Eigen::Vector3d a1 = rig->scenario().points.test_starts.front();
  const ServoRun first = servoFrom(a1);
  const ServoRun second = servoFrom(a1);
  ASSERT_EQ(first.samples.size(), second.samples.size());
  EXPECT_EQ(formatSeriesCsv(first.samples), formatSeriesCsv(second.samples));
}

TEST_F(ExperimentsTest, StartsOutOfReachOrWithoutTheSquareInViewAreRefused)
{
  ServoRunner runner(*rig, *networks, rig->servoParameters(f3_at_d));
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(2.0, 0.0, 0.1), 0.0), std::invalid_argument);
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(0.13, 0.585, 2.0), 0.0), std::invalid_argument);
  // Looking away from the square.
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(0.13, 0.585, 0.108), M_PI), std::invalid_argument);
  // Turned so far that the square leaves the image.
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(0.13, 0.585, 0.108), 0.6), std::invalid_argument);
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(NAN, 0.585, 0.108), 0.0), std::invalid_argument);
}

TEST_F(ExperimentsTest, LearningMovesPassTheirDAtDistinctSpeedsAndAreaChanges)
{
  const auto classes = sortByDeltaF3(recordLinearMoves(*rig, rig->scenario().points.learning_starts));
  ASSERT_EQ(classes.size(), 4u);
  for (std::size_t i = 1; i < classes.size(); ++i)
  {
    EXPECT_GT(classes[i].trajectory.delta_f3_at_d, classes[i - 1].trajectory.delta_f3_at_d);
    // The longer the move, the faster it passes its D, and the farther from T that D is.
    EXPECT_GT(classes[i].speed_at_d, classes[i - 1].speed_at_d);
    EXPECT_LT(classes[i].trajectory.f3_at_d, classes[i - 1].trajectory.f3_at_d);
  }
  // The full-speed class is the longest move, L1.
  const learning::TrajectoryLibrary fresh = makeLibrary(classes, rig->scenario().timing.visual_period);
  EXPECT_LT((classes[fullSpeedClass(fresh)].start - rig->scenario().points.learning_starts.front()).norm(), EPS);
  // Every trajectory ends at rest at T.
  for (const LinearMoveRecording& r : classes)
    EXPECT_LT(r.distance_to_target.back(), 1e-4);
}

TEST_F(ExperimentsTest, TrainingLowersTheAreaErrorAndConverges)
{
  const auto classes = sortByDeltaF3(recordLinearMoves(*rig, rig->scenario().points.learning_starts));
  const learning::TrajectoryLibrary fresh = makeLibrary(classes, rig->scenario().timing.visual_period);
  std::vector<Eigen::Vector3d> starts;
  for (const LinearMoveRecording& r : classes)
    starts.push_back(r.start);
  const TrainingOptions options = documentedTraining();
  std::size_t reported = 0;
  const TrainingResult result = trainNetworks(*rig, fresh, starts, options, [&](const TrialResult&) { ++reported; });
  EXPECT_EQ(reported, fresh.size() * options.trials);
  EXPECT_GE(result.trials_to_converge, 1u);
  EXPECT_LE(result.trials_to_converge, options.trials);
  for (std::size_t c = 0; c < result.classes.size(); ++c)
  {
    const auto& trials = result.classes[c].trials;
    // Fig. 9: the error against F3^R falls with the trials, and the camera ends at F3^T.
    EXPECT_LT(trials.back().rms_f3_error, 0.6 * trials.front().rms_f3_error) << "class " << c;
    EXPECT_LT(trials.back().final_f3_error, options.convergence_fraction * fresh.trajectory(c).f3_at_t);
    EXPECT_NE(result.networks.network(c), learning::initialFmfnnSet(fresh, options.layout).network(c));
  }
  EXPECT_EQ(result.networks.deltaF3Keys(), fresh.deltaF3Keys());
}

TEST_F(ExperimentsTest, TrackingWithTargetPredictionKeepsTheSteadyStateGoal)
{
  TrackingOptions options = TrackingOptions::fromScenario(rig->scenario());
  const TrackingResult delayed = runTracking(*rig, *networks, rig->servoParameters(f3_at_d), options);
  options.predict_target = true;
  const TrackingResult predicted = runTracking(*rig, *networks, rig->servoParameters(f3_at_d), options);
  EXPECT_GT(predicted.steady_state_samples, 10u);
  EXPECT_EQ(predicted.lost_samples, 0u);
  EXPECT_LE(predicted.steady_state_error, kTrackingGoal);
  // The one-sample delay is what the prediction removes (paper: "mainly caused by computational
  // time delay of one visual sampling time").
  EXPECT_LT(predicted.steady_state_error, 0.5 * delayed.steady_state_error);
  // The camera started at T relative to the square.
  EXPECT_NEAR((predicted.camera_start - options.object_start).norm(), rig->targetDistance(), EPS);
}

TEST(ExperimentMetrics, PathErrorIsTheDistanceFromTheSegment)
{
  const Eigen::Vector3d a(0.0, 0.0, 0.0), b(1.0, 0.0, 0.0);
  EXPECT_NEAR(distanceToSegment(Eigen::Vector3d(0.5, 0.3, 0.4), a, b), 0.5, EPS);
  EXPECT_NEAR(distanceToSegment(Eigen::Vector3d(-3.0, 4.0, 0.0), a, b), 5.0, EPS);  // beyond an end
  EXPECT_NEAR(distanceToSegment(Eigen::Vector3d(1.0, 1.0, 0.0), a, a), std::sqrt(2.0), EPS);
}

TEST(ExperimentMetrics, ServoMetricsMeasureFromWhereTheRobotBeginsDToT)
{
  // A straight A->D along x, then D->T bending off by 1 mm at one sample.
  std::vector<ServoSample> samples(6);
  const double x[] = { 0.00, 0.01, 0.02, 0.03, 0.04, 0.05 };
  const double y[] = { 0.00, 0.00, 0.00, 0.00, 0.001, 0.00 };
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    samples[i].index = i + 1;
    samples[i].camera.position = Eigen::Vector3d(x[i], y[i], 0.0);
    samples[i].desired.position = Eigen::Vector3d(0.05, 0.0, 0.0);
    samples[i].status.phase = i < 2 ? control::ServoPhase::AToD
                                    : (i < 5 ? control::ServoPhase::DToT : control::ServoPhase::Arrived);
  }
  const ServoMetrics m = servoMetrics(samples, Eigen::Vector3d::Zero(), 1);
  EXPECT_TRUE(m.arrived);
  EXPECT_EQ(m.samples_to_arrive, 6u);
  EXPECT_EQ(m.samples_a_to_d, 2u);
  EXPECT_LT((m.d - Eigen::Vector3d(0.03, 0.0, 0.0)).norm(), EPS);
  EXPECT_LT((m.d_switch - Eigen::Vector3d(0.02, 0.0, 0.0)).norm(), EPS);
  EXPECT_NEAR(m.ad_path_ratio, 1.0, EPS);
  EXPECT_NEAR(m.dt_path_error_max, 0.001, EPS);
  EXPECT_NEAR(m.dt_path_error_mean, 0.001 / 3.0, EPS);  // samples at D, off by 1 mm, at T
  EXPECT_NEAR(m.final_error, 0.0, EPS);
  EXPECT_THROW(servoMetrics({}, Eigen::Vector3d::Zero(), 1), std::invalid_argument);
  std::vector<ServoSample> never(samples.begin(), samples.begin() + 2);
  EXPECT_THROW(servoMetrics(never, Eigen::Vector3d::Zero(), 1), std::invalid_argument);
}

TEST(ExperimentMetrics, TrialsToConvergeIsTheFirstTrialAfterWhichAllStayBelow)
{
  EXPECT_EQ(trialsToConverge({ 5.0, 0.5, 2.0, 0.5, 0.4 }, 1.0), 4u);
  EXPECT_EQ(trialsToConverge({ 0.5, 0.5 }, 1.0), 1u);
  EXPECT_EQ(trialsToConverge({ 0.5, 2.0 }, 1.0), 0u);
  EXPECT_EQ(trialsToConverge({}, 1.0), 0u);
}

TEST(ExperimentReport, SummaryIsJsonWithTheGoalFields)
{
  ServoRun run;
  run.start = Eigen::Vector3d(0.13, 0.585, 0.108);
  run.metrics.arrived = false;
  run.metrics.final_error = 2.5e-4;
  const std::string json = servoSummaryJson({ run }, { "servo_1.csv" }, 8900.5, { { "scenario", "a \"b\"" } });
  // JSON: one line, keys and texts double-quoted, numbers plain, null for "not arrived".
  EXPECT_EQ(json.find('\n'), json.size() - 1);
  EXPECT_NE(json.find("\"samples_to_arrive\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"arrived\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"final_error_mm\": 0.25"), std::string::npos) << json;
  const YAML::Node parsed = YAML::Load(json);
  EXPECT_EQ(parsed["settings"]["scenario"].as<std::string>(), "a \"b\"");
  for (const char* key : { "final_error_mm", "dt_path_error_mean_mm", "dt_path_error_max_mm", "ad_path_ratio",
                           "samples_to_arrive", "arrived" })
    EXPECT_TRUE(parsed["runs"][0][key]) << key;
}

// The shipped learnt tables are what the documented command makes, byte for byte
// (docs/experiments.md; the options of documentedTraining()).
TEST(ExperimentTool, TrainReproducesTheShippedTablesByteForByte)
{
  const fs::path out = fs::temp_directory_path() / ("fvs_experiment_" + std::to_string(::getpid()));
  fs::create_directories(out);
  const std::string date = learning::loadFmfnnSet(kRules + "fmfnn.yaml").provenance.date;
  const std::string common = " --scenario " + kSource + "/config/scenario_paper.yaml --urdf " + kSource +
                             "/urdf/scara.urdf --rules-dir " + kRules;
  const std::string command = std::string(EXPERIMENT_TOOL) + " train --credit-delay 3 --eta 1e-6 --date " + date +
                              " --tables-out " + out.string() + " --out " + (out / "run").string() + common +
                              " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* file : { "fmfnn.yaml", "trajectories.yaml" })
    EXPECT_EQ(slurp(out / file), slurp(fs::path(kRules) / file)) << file;
  EXPECT_TRUE(fs::exists(out / "run" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "run" / "trials.csv"));

  // Bad starts and unknown flags: a message and a non-zero exit, nothing run.
  const std::string servo = std::string(EXPERIMENT_TOOL) + " servo --out " + (out / "bad").string() + common +
                            " --fmfnn " + kRules + "fmfnn.yaml --trajectories " + kRules + "trajectories.yaml";
  for (const std::string& bad : { std::string(" --start 2.0,0.0,0.1"), std::string(" --start 0.13,0.585,0.108,3.1"),
                                  std::string(" --start 0.13,0.585"), std::string(" --start 0.13,x,0.1"),
                                  std::string(" --speed 0.003") })
  {
    const int status = std::system((servo + bad + " 2> /dev/null").c_str());
    EXPECT_NE(status, 0) << bad;
  }
  EXPECT_FALSE(fs::exists(out / "bad" / "summary.json"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace experiments
}  // namespace fuzzy_visual_servo
