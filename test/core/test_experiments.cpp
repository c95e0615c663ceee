// The headless experiments of §5 on the real simulator: servo (Fig. 10) with both laws, training
// (Fig. 9) by the frozen-learning metric, tracking (Fig. 11), the one D of the trajectory
// library, the ablation that shows the learnt networks are what servos, the shipped FMFNN tables
// as the experiment tool makes them, bad starts.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include <sys/stat.h>

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/tracking.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "../support/run_command.h"
#include "../support/paper_rig.h"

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

// The goals of issue 11 (paper in brackets): D->T mean path error 1 mm [2 mm], final error 0.5 mm,
// A->D path ratio 1.01 ["almost linear"], F3 error against F3^R 1 % of F3^T, no overshoot past T
// beyond 0.5 mm, tracking at 3 mm/s along the camera's Y axis 0.2 mm [0.5 mm].
constexpr double kPathErrorGoal = 1e-3;     // [m]
constexpr double kFinalErrorGoal = 5e-4;    // [m]
constexpr double kPathRatioGoal = 1.01;     // [1]
constexpr double kF3ErrorGoalPct = 1.0;     // [% of F3^T]
constexpr double kOvershootGoal = 5e-4;     // [m]
constexpr double kTrackingGoal = 2e-4;      // [m]
constexpr std::size_t kTrialsGoal = 10;     // Fig. 9 [30]
constexpr double kAblationMargin = 2.0;     // the learnt networks beat the ablations by this factor

std::string slurp(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The options of the shipped tables: `experiment train`'s defaults on the paper's plant, Eq. (11)'s
/// d = 3 and eta = 1e-6 derived from its one sample of delay and 6.5/(s + 6.5) lag.
TrainingOptions documentedTraining()
{
  TrainingOptions o;
  o.learning = learning::learningParametersFor(1, 6.5, 0.16);
  return o;
}

class ExperimentsTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    rig = test_support::makePaperRig();
    learned = learning::loadFmfnnSet(kRules + "fmfnn.yaml");
    library = learning::loadTrajectoryLibrary(kRules + "trajectories.yaml").library;
    f3_at_d = library->fullSpeedF3AtD();
  }

  control::ServoParameters law(control::ControlLaw l) const
  {
    return control::applyLawFile(kSource + "/config/law_" + control::toString(l) + ".yaml",
                                 rig->servoParameters(f3_at_d));
  }

  ServoRun servoFrom(const Eigen::Vector3d& start, control::ControlLaw l = control::kDefaultLaw,
                     const NetworkChoice& network = NetworkChoice())
  {
    ServoRunner runner(*rig, chooseNetworks(network, *learned, *library), *library, law(l));
    ServoRunOptions options;
    options.library = &*library;
    return runServo(runner, start, 0.0, options);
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
    EXPECT_LE(m.f3_rms_error_pct, kF3ErrorGoalPct);
    EXPECT_LE(m.overshoot, kOvershootGoal);
  }

  std::vector<Eigen::Vector3d> testStarts() const { return rig->scenario().points.test_starts; }

  std::unique_ptr<ExperimentRig> rig;
  std::optional<learning::FmfnnSetFile> learned;      // the shipped config/rules/fmfnn.yaml
  std::optional<learning::TrajectoryLibrary> library;  // ... and trajectories.yaml
  double f3_at_d = 0.0;                               // their shared F3^D
};

TEST_F(ExperimentsTest, PredictiveLawFromA1MeetsTheGoals)
{
  expectServoGoals(servoFrom(testStarts().front(), control::ControlLaw::Predictive));
}

TEST_F(ExperimentsTest, PapersLawFromA1MeetsTheGoals)
{
  expectServoGoals(servoFrom(testStarts().front(), control::ControlLaw::Paper));
}

TEST_F(ExperimentsTest, ServoFromAStartNotInTheScenarioMeetsTheGoals)
{
  // Off the learning line sideways and below it, looking along robot +X.
  expectServoGoals(servoFrom(Eigen::Vector3d(0.15, 0.62, 0.09)));
}

TEST_F(ExperimentsTest, ServoFromStartsJustBeforeTArrivesWithBothLaws)
{
  // Already past F3^D: D->T from the first image, at rest (issue 13: the servo stalled there).
  for (const control::ControlLaw l : { control::ControlLaw::Paper, control::ControlLaw::Predictive })
    for (const double x : { 0.249, 0.25, 0.256 })
    {
      const ServoRun run = servoFrom(Eigen::Vector3d(x, 0.558, 0.108), l);
      EXPECT_TRUE(run.metrics.arrived) << control::toString(l) << " from x = " << x;
      EXPECT_LE(run.metrics.final_error, kFinalErrorGoal) << control::toString(l) << " from x = " << x;
      EXPECT_EQ(run.metrics.samples_a_to_d, 0u);
    }
}

TEST_F(ExperimentsTest, ServoFromTheSameStartIsDeterministic)
{
  const ServoRun first = servoFrom(testStarts().front());
  const ServoRun second = servoFrom(testStarts().front());
  ASSERT_EQ(first.samples.size(), second.samples.size());
  EXPECT_EQ(formatSeriesCsv(first.samples), formatSeriesCsv(second.samples));
}

TEST_F(ExperimentsTest, StartsOutOfReachOrWithoutTheSquareInViewAreRefused)
{
  ServoRunner runner(*rig, learned->set, *library, law(control::kDefaultLaw));
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(2.0, 0.0, 0.1), 0.0), std::invalid_argument);
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(0.13, 0.585, 2.0), 0.0), std::invalid_argument);
  // Looking away from the square.
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(0.13, 0.585, 0.108), M_PI), std::invalid_argument);
  // Turned so far that the square leaves the image.
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(0.13, 0.585, 0.108), 0.6), std::invalid_argument);
  EXPECT_THROW(runServo(runner, Eigen::Vector3d(NAN, 0.585, 0.108), 0.0), std::invalid_argument);
}

TEST_F(ExperimentsTest, TheLearningMovesPassOneDAtDistinctSpeeds)
{
  const auto classes = sortByDeltaF3(recordLinearMoves(*rig, rig->scenario().points.learning_starts));
  ASSERT_EQ(classes.size(), 4u);
  const LinearMoveRecording& l1 = *std::find_if(classes.begin(), classes.end(), [&](const LinearMoveRecording& r) {
    return (r.start - rig->scenario().points.learning_starts.front()).norm() < EPS;
  });
  for (std::size_t i = 0; i < classes.size(); ++i)
  {
    const learning::DesiredTrajectory& t = classes[i].trajectory;
    // One D: every class begins at the F3^D the move from L1 measured at its t_D.
    EXPECT_EQ(t.f3_at_d, l1.trajectory.f3_at_d) << "class " << i;
    EXPECT_GE(t.f3.front(), t.f3_at_d);
    EXPECT_GE(t.crossing_offset, 0.0);
    EXPECT_LT(t.crossing_offset, 1.0);
    // Every trajectory ends at rest at T.
    EXPECT_LT(classes[i].distance_to_target.back(), 1e-4);
    if (i > 0)
    {
      // The faster a move passes D, the larger its delta F3 there.
      EXPECT_GT(t.delta_f3_at_d, classes[i - 1].trajectory.delta_f3_at_d);
      EXPECT_GT(classes[i].speed_at_d, classes[i - 1].speed_at_d);
    }
  }
  EXPECT_EQ(l1.trajectory.crossing_offset, 0.0);  // its D is where F3^D was measured
  // L1, the longest move, is the one at full speed.
  const learning::TrajectoryLibrary fresh = makeLibrary(classes, rig->scenario().timing.visual_period);
  EXPECT_LT((classes[fresh.fullSpeedClass()].start - l1.start).norm(), EPS);
}

TEST_F(ExperimentsTest, EquationTwelveBlendsTwoClassesOnMostTestStarts)
{
  std::size_t blended = 0;
  for (const Eigen::Vector3d& a : testStarts())
  {
    const ServoMetrics m = servoFrom(a).metrics;
    EXPECT_EQ(m.eq12.upper, m.eq12.lower + 1);
    blended += m.eq12.upper_weight > 0.0 && m.eq12.upper_weight < 1.0 ? 1 : 0;
  }
  EXPECT_GE(blended, 3u);
}

TEST_F(ExperimentsTest, TrainingConvergesByTheFrozenRunWithinTenTrials)
{
  const auto classes = sortByDeltaF3(recordLinearMoves(*rig, rig->scenario().points.learning_starts));
  const learning::TrajectoryLibrary fresh = makeLibrary(classes, rig->scenario().timing.visual_period);
  const std::vector<Eigen::Vector3d> starts = trainingStarts(*rig, fresh, rig->scenario().points.learning_starts.front());
  const TrainingOptions options = documentedTraining();
  std::size_t reported = 0;
  const TrainingResult result = trainNetworks(*rig, fresh, starts, options, [&](const TrialResult&) { ++reported; });
  EXPECT_EQ(reported, fresh.size() * options.trials);
  EXPECT_GE(result.trials_to_converge, 1u);
  EXPECT_LE(result.trials_to_converge, kTrialsGoal);
  for (std::size_t c = 0; c < result.classes.size(); ++c)
  {
    const ClassTraining& training = result.classes[c];
    ASSERT_TRUE(training.initial_evaluation);
    ASSERT_TRUE(training.trials.back().evaluation);
    // Fig. 9: the frozen run's error against F3^R falls with the trials below 1 % of F3^T.
    EXPECT_LT(training.trials.back().evaluation->rms_f3_error, 0.5 * training.initial_evaluation->rms_f3_error)
        << "class " << c;
    EXPECT_LT(training.trials.back().evaluation->rms_f3_error,
              options.convergence_fraction * fresh.trajectory(c).f3_at_t);
    EXPECT_NE(result.networks.network(c), learning::initialFmfnnSet(fresh, options.layout).network(c));
  }
  EXPECT_EQ(result.networks.deltaF3Keys(), fresh.deltaF3Keys());
}

TEST_F(ExperimentsTest, TrialsReachDWhereTheirClassesMovesDid)
{
  const std::vector<Eigen::Vector3d> starts =
      trainingStarts(*rig, *library, rig->scenario().points.learning_starts.front());
  ASSERT_EQ(starts.size(), library->size());
  for (std::size_t c = 0; c < library->size(); ++c)
  {
    // A servo at the class's speed from its start: its first image past F3^D is near the class's.
    ServoRunner runner(*rig, learned->set, *library,
                       control::learningTrialParameters(rig->servoParameters(f3_at_d), rig->tables().range,
                                                        library->trajectory(c)));
    runner.begin(starts[c], 0.0);
    std::optional<double> f3;
    for (int k = 0; k < 100 && !f3; ++k)
    {
      const ServoSample s = runner.step();
      if (s.status.phase == control::ServoPhase::DToT)
        f3 = s.features.f3;
    }
    ASSERT_TRUE(f3) << "class " << c;
    EXPECT_NEAR(*f3, library->trajectory(c).f3.front(), 0.1 * library->trajectory(c).delta_f3_at_d) << "class " << c;
  }
}

TEST_F(ExperimentsTest, ACommandShowsInTheAreaOnlyTwoSamplesLater)
{
  // Why Eq. (11) charged to the current or the previous sample cannot converge here: the error
  // it sees was not made by the rules it changes (docs/paper_notes.md, Eq. 11).
  const std::size_t c = library->fullSpeedClass();
  const std::vector<Eigen::Vector3d> starts =
      trainingStarts(*rig, *library, rig->scenario().points.learning_starts.front());
  const std::vector<double> response =
      areaResponseToCommand(*rig, *library, c, starts[c], learned->set.network(c), 3, 1e-3, 5);
  ASSERT_EQ(response.size(), 5u);
  EXPECT_EQ(response[0], 0.0);
  EXPECT_EQ(response[1], 0.0);
  for (std::size_t k = 2; k < response.size(); ++k)
    EXPECT_GT(response[k], 0.0) << "sample t + " << k;
}

/// Mean of a metric over runs.
template <class Get>
double mean(const std::vector<ServoRun>& runs, Get get)
{
  double sum = 0.0;
  for (const ServoRun& r : runs)
    sum += get(r.metrics);
  return sum / static_cast<double>(runs.size());
}

class AblationTest : public ExperimentsTest
{
protected:
  /// The ablation: the learnt networks, with the law given, beat Eq. (3)'s rules before learning
  /// and a network that knows nothing (every weight 11 mm) by a clear margin on the F3 error the
  /// FMFNN is trained to minimise, and on the final error or the overshoot past T, from A1..A4.
  void expectTheLearntNetworksMatter(control::ControlLaw l)
  {
    const auto runs = [&](const char* network) {
      std::vector<ServoRun> r;
      for (const Eigen::Vector3d& a : testStarts())
        r.push_back(servoFrom(a, l, NetworkChoice::parse(network)));
      return r;
    };
    const auto f3 = [](const ServoMetrics& m) { return std::isfinite(m.f3_rms_error_pct) ? m.f3_rms_error_pct : 1e9; };
    const auto final_error = [](const ServoMetrics& m) { return m.final_error; };
    const auto overshoot = [](const ServoMetrics& m) { return m.overshoot; };
    const std::vector<ServoRun> learned = runs("learned");
    for (const char* ablated : { "initial", "constant:11" })
    {
      const std::vector<ServoRun> other = runs(ablated);
      EXPECT_LE(kAblationMargin * mean(learned, f3), mean(other, f3)) << control::toString(l) << " vs " << ablated;
      EXPECT_TRUE(kAblationMargin * mean(learned, final_error) <= mean(other, final_error) ||
                  kAblationMargin * mean(learned, overshoot) <= mean(other, overshoot))
          << control::toString(l) << " vs " << ablated << ": final error " << mean(learned, final_error) << " vs "
          << mean(other, final_error) << " m, overshoot " << mean(learned, overshoot) << " vs "
          << mean(other, overshoot) << " m";
    }
  }
};

TEST_F(AblationTest, TheLearntNetworksAreWhatServesWithTheDefaultLaw)
{
  expectTheLearntNetworksMatter(control::kDefaultLaw);
}

TEST_F(AblationTest, TheLearntNetworksAreWhatServesWithThePapersLaw)
{
  expectTheLearntNetworksMatter(control::ControlLaw::Paper);
}

TEST_F(ExperimentsTest, TrackingWithThePredictiveLawKeepsTheSteadyStateGoal)
{
  const TrackingOptions options = TrackingOptions::fromScenario(rig->scenario());
  const TrackingResult paper = runTracking(*rig, learned->set, *library, law(control::ControlLaw::Paper), options);
  const TrackingResult predictive = runTracking(*rig, learned->set, *library, law(control::ControlLaw::Predictive), options);
  EXPECT_GT(predictive.steady_state_samples, 10u);
  EXPECT_EQ(predictive.lost_samples, 0u);
  EXPECT_LE(predictive.steadyStateErrorY(), kTrackingGoal);
  // The one-sample delay is what the prediction removes (paper: "mainly caused by computational
  // time delay of one visual sampling time").
  EXPECT_LT(predictive.steady_state_error, 0.5 * paper.steady_state_error);
  // The camera started where the paper's did, and servoed to T first.
  EXPECT_LT((predictive.camera_start - rig->scenario().tracking.camera_start).norm(), EPS);
  // The learnt networks are in the loop: a network that knows nothing tracks far worse.
  const TrackingResult constant = runTracking(*rig, chooseNetworks(NetworkChoice::parse("constant:11"), *learned,
                                                                   *library),
                                              *library, law(control::ControlLaw::Predictive), options);
  EXPECT_GT(constant.steady_state_error, 4.0 * predictive.steady_state_error);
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
  // A straight A->D along x, then D->T bending off by 1 mm at one sample and overshooting T by
  // 2 mm before coming back.
  std::vector<ServoSample> samples(7);
  const double x[] = { 0.00, 0.01, 0.02, 0.03, 0.04, 0.052, 0.05 };
  const double y[] = { 0.00, 0.00, 0.00, 0.00, 0.001, 0.00, 0.00 };
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    samples[i].index = i + 1;
    samples[i].camera.position = Eigen::Vector3d(x[i], y[i], 0.0);
    samples[i].desired.position = Eigen::Vector3d(0.05, 0.0, 0.0);
    samples[i].status.phase = i < 2 ? control::ServoPhase::AToD
                                    : (i < 6 ? control::ServoPhase::DToT : control::ServoPhase::Arrived);
    samples[i].status.limited = i == 4;
  }
  const ServoMetrics m = servoMetrics(samples, Eigen::Vector3d::Zero(), 1);
  EXPECT_TRUE(m.arrived);
  EXPECT_EQ(m.samples_to_arrive, 7u);
  EXPECT_EQ(m.samples_a_to_d, 2u);
  EXPECT_LT((m.d - Eigen::Vector3d(0.03, 0.0, 0.0)).norm(), EPS);
  EXPECT_LT((m.d_switch - Eigen::Vector3d(0.02, 0.0, 0.0)).norm(), EPS);
  EXPECT_NEAR(m.ad_path_ratio, 1.0, EPS);
  EXPECT_NEAR(m.dt_path_error_max, 0.002, EPS);  // beyond the end T, from T
  EXPECT_NEAR(m.overshoot, 0.002, EPS);
  EXPECT_EQ(m.cap_bound_samples, 1u);
  EXPECT_NEAR(m.final_error, 0.0, EPS);
  EXPECT_TRUE(std::isnan(m.f3_rms_error_pct));  // no library given
  EXPECT_THROW(servoMetrics({}, Eigen::Vector3d::Zero(), 1), std::invalid_argument);
  std::vector<ServoSample> never(samples.begin(), samples.begin() + 2);
  EXPECT_THROW(servoMetrics(never, Eigen::Vector3d::Zero(), 1), std::invalid_argument);
}

TEST(ExperimentMetrics, TheF3ErrorIsZeroForARunThatIsTheDesiredTrajectory)
{
  // A run whose network-input area is F3^R of its class, crossing F3^D as the class did (0.4
  // samples before its first D->T image): the metric aligns the two on the crossing and finds
  // no error; 1 % larger everywhere, about 1 %.
  learning::DesiredTrajectory t;
  t.delta_f3_at_d = 500.0;
  t.f3_at_d = 10000.0;
  t.crossing_offset = 0.4;
  t.f3 = { 10200.0, 10800.0, 11300.0, 11600.0, 11700.0 };
  t.f3_at_t = 11700.0;
  const learning::TrajectoryLibrary library(0.16, { t });
  for (const double scale : { 1.0, 1.01 })
  {
    std::vector<ServoSample> samples(2 + t.f3.size());
    samples[0].status.f3_equivalent = 9100.0;
    samples[1].status.f3_equivalent = 10200.0 - 500.0;  // the crossing lies 0.6 samples after it
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
      samples[i].index = i + 1;
      samples[i].status.phase = i < 2 ? control::ServoPhase::AToD : control::ServoPhase::DToT;
      if (i >= 2)
        samples[i].status.f3_equivalent = t.f3[i - 2] * scale;
    }
    const ServoMetrics m = servoMetrics(samples, Eigen::Vector3d::Zero(), 1, &library);
    EXPECT_GE(m.f3_reference_samples, t.f3.size() - 1) << "scale " << scale;
    if (scale == 1.0)
    {
      EXPECT_EQ(m.f3_reference_samples, t.f3.size());
      EXPECT_NEAR(m.f3_rms_error_pct, 0.0, 1e-9);
    }
    else
    {
      EXPECT_GT(m.f3_rms_error_pct, 0.5);
      EXPECT_LT(m.f3_rms_error_pct, 1.5);
    }
  }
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
  run.metrics.eq12 = { 1, 2, 0.25 };
  const std::string json = servoSummaryJson({ run }, { "servo_1.csv" }, 8900.5, { { "scenario", "a \"b\"" } });
  // JSON: one line, keys and texts double-quoted, numbers plain, null for "not arrived".
  EXPECT_EQ(json.find('\n'), json.size() - 1);
  EXPECT_NE(json.find("\"samples_to_arrive\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"arrived\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"final_error_mm\": 0.25"), std::string::npos) << json;
  EXPECT_NE(json.find("\"f3_rms_error_pct\": null"), std::string::npos) << json;
  const YAML::Node parsed = YAML::Load(json);
  EXPECT_EQ(parsed["settings"]["scenario"].as<std::string>(), "a \"b\"");
  for (const char* key : { "final_error_mm", "dt_path_error_mean_mm", "dt_path_error_max_mm", "ad_path_ratio",
                           "samples_to_arrive", "arrived", "overshoot_mm", "f3_rms_error_pct", "eq12_classes",
                           "eq12_weights", "cap_bound_samples", "dt_path_error_mean_from_switch_mm" })
    EXPECT_TRUE(parsed["runs"][0][key]) << key;
  EXPECT_EQ(parsed["runs"][0]["eq12_classes"][1].as<int>(), 2);
  EXPECT_DOUBLE_EQ(parsed["runs"][0]["eq12_weights"][0].as<double>(), 0.75);
}

TEST(NetworkChoice, NamesParseBackAndBadOnesAreRefused)
{
  for (const char* name : { "learned", "initial", "constant:11", "constant:2.5", "constant:-1" })
    EXPECT_EQ(NetworkChoice::parse(name).name(), name);
  EXPECT_DOUBLE_EQ(NetworkChoice::parse("constant:11").constant_step, 0.011);
  for (const char* bad : { "", "learnt", "constant:", "constant:x", "constant:nan", "constant:inf", "initial:1" })
    EXPECT_THROW(NetworkChoice::parse(bad), std::invalid_argument) << bad;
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
  // --full-frame: the shipped tables were learnt with every image searched whole (README, Tools).
  // Nothing else: the credit delay and eta are derived from the plant train identifies.
  const std::string command = std::string(EXPERIMENT_TOOL) + " train --full-frame --date " + date +
                              " --tables-out " + out.string() + " --out " + (out / "run").string() + common +
                              " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* file : { "fmfnn.yaml", "trajectories.yaml" })
    EXPECT_EQ(slurp(out / file), slurp(fs::path(kRules) / file)) << file;
  EXPECT_TRUE(fs::exists(out / "run" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "run" / "trials.csv"));

  // Bad starts, laws, networks and unknown flags: a message and a non-zero exit, nothing run.
  const std::string servo = std::string(EXPERIMENT_TOOL) + " servo --out " + (out / "bad").string() + common +
                            " --laws-dir " + kSource + "/config --fmfnn " + kRules + "fmfnn.yaml --trajectories " +
                            kRules + "trajectories.yaml";
  for (const std::string& bad :
       { std::string(" --start 2.0,0.0,0.1"), std::string(" --start 0.13,0.585,0.108,3.1"),
         std::string(" --start 0.13,0.585"), std::string(" --start 0.13,x,0.1"), std::string(" --speed 0.003"),
         std::string(" --law fuzzy"), std::string(" --network constant:x") })
  {
    const int status = std::system((servo + bad + " 2> /dev/null").c_str());
    EXPECT_NE(status, 0) << bad;
  }
  EXPECT_FALSE(fs::exists(out / "bad" / "summary.json"));
  fs::remove_all(out);
}

TEST(ExperimentTool, AblationWritesOneRowPerLawNetworkAndStart)
{
  const fs::path out = fs::temp_directory_path() / ("fvs_ablation_" + std::to_string(::getpid()));
  const std::string command = std::string(EXPERIMENT_TOOL) + " ablation --start 0.13,0.585,0.108 --out " +
                              out.string() + " --scenario " + kSource + "/config/scenario_paper.yaml --urdf " +
                              kSource + "/urdf/scara.urdf --rules-dir " + kRules + " --laws-dir " + kSource +
                              "/config --fmfnn " + kRules + "fmfnn.yaml --trajectories " + kRules +
                              "trajectories.yaml > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const YAML::Node summary = YAML::LoadFile((out / "summary.json").string());
  ASSERT_EQ(summary["runs"].size(), 6u);  // two laws x learned, initial, constant:11
  std::set<std::string> rows;
  for (const YAML::Node& run : summary["runs"])
    rows.insert(run["law"].as<std::string>() + "/" + run["network"].as<std::string>());
  EXPECT_EQ(rows, (std::set<std::string>{ "paper/learned", "paper/initial", "paper/constant:11", "predictive/learned",
                                          "predictive/initial", "predictive/constant:11" }));
  EXPECT_NE(slurp(out / "ablation.md").find("| predictive | learned |"), std::string::npos);
  fs::remove_all(out);
}

/// A fresh folder for one test, removed afterwards.
class ExperimentOutputs : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("fvs_outputs_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    common_ = " --scenario " + kSource + "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf --rules-dir " +
              kRules + " --laws-dir " + kSource + "/config --trajectories " + kRules + "trajectories.yaml";
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// `experiment servo` from A1 with the shipped networks and `extra` options.
  test_support::CommandResult servo(const std::string& extra) const
  {
    return test_support::runCommand(std::string(EXPERIMENT_TOOL) + " servo --start 0.13,0.585,0.108 --fmfnn " + kRules +
                                    "fmfnn.yaml" + common_ + extra);
  }

  /// Every entry of the folder, for "nothing new was written".
  std::set<std::string> entries() const
  {
    std::set<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      names.insert(fs::relative(e.path(), dir_).string());
    return names;
  }

  fs::path dir_;
  std::string common_;
};

TEST_F(ExperimentOutputs, NothingIsWrittenOverAnInputOrAnythingButARegularFile)
{
  // An input, under its own name and under another spelling of it.
  const fs::path fmfnn = dir_ / "my.yaml";
  fs::copy_file(kRules + "fmfnn.yaml", fmfnn);
  const std::string before = slurp(fmfnn);
  const std::string with_mine = std::string(EXPERIMENT_TOOL) + " servo --start 0.13,0.585,0.108 --fmfnn " +
                                fmfnn.string() + common_ + " --out " + (dir_ / "out").string();
  for (const std::string& bag : { fmfnn.string(), (dir_ / "." / "my.yaml").string() })
  {
    const test_support::CommandResult r = test_support::runCommand(with_mine + " --bag " + bag + " --force");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("is the input"), std::string::npos) << r.output;
  }
  EXPECT_EQ(slurp(fmfnn), before);
  // A FIFO and a symbolic link are not regular files, with or without --force.
  const fs::path fifo = dir_ / "fifo.bag", link = dir_ / "link.bag";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(fmfnn, link);
  for (const fs::path& p : { fifo, link })
  {
    const test_support::CommandResult r = servo(" --out " + (dir_ / "out").string() + " --bag " + p.string() + " --force");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("not a regular file"), std::string::npos) << r.output;
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(slurp(fmfnn), before);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // A summary.json that is a FIFO in the output folder is refused too, before anything runs.
  fs::create_directories(dir_ / "fifo_out");
  ASSERT_EQ(::mkfifo((dir_ / "fifo_out" / "summary.json").c_str(), 0600), 0);
  EXPECT_EQ(servo(" --out " + (dir_ / "fifo_out").string()).status, 2);
  EXPECT_TRUE(fs::is_fifo(dir_ / "fifo_out" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "fifo_out" / "servo_1.csv"));
}

TEST_F(ExperimentOutputs, ABagIsNotReplacedWithoutForce)
{
  const fs::path bag = dir_ / "run.bag";
  {
    std::ofstream(bag) << "somebody's recording";
  }
  const test_support::CommandResult refused = servo(" --out " + (dir_ / "a").string() + " --bag " + bag.string());
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_EQ(slurp(bag), "somebody's recording");
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  const test_support::CommandResult forced = servo(" --out " + (dir_ / "a").string() + " --bag " + bag.string() + " --force");
  EXPECT_EQ(forced.status, 0) << forced.output;
  EXPECT_NE(slurp(bag), "somebody's recording");
  EXPECT_FALSE(fs::exists(bag.string() + ".active"));
}

TEST_F(ExperimentOutputs, ASubcommandThatFailsLeavesNothingBehind)
{
  // A bag in a folder that does not exist, the bag where the output folder goes, a bad range
  // table, too few rules: refused before anything runs, nothing written.
  fs::create_directories(dir_ / "bad_rules");
  for (const char* table : { "yaw.yaml", "pitch.yaml" })
    fs::copy_file(kRules + table, dir_ / "bad_rules" / table);
  {
    std::ofstream(dir_ / "bad_rules" / "range.yaml") << "not: a rule table\n";
  }
  const std::set<std::string> before = entries();
  const std::string out = " --out " + (dir_ / "o6").string();
  for (const std::string& bad : { servo(out + " --bag " + (dir_ / "nodir" / "x.bag").string()).output,
                                  servo(out + " --bag " + (dir_ / "o6").string()).output })
    EXPECT_FALSE(bad.empty());
  const test_support::CommandResult bad_table = test_support::runCommand(
      std::string(EXPERIMENT_TOOL) + " servo --start 0.13,0.585,0.108 --fmfnn " + kRules + "fmfnn.yaml --scenario " +
      kSource + "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf --rules-dir " +
      (dir_ / "bad_rules").string() + " --laws-dir " + kSource + "/config --trajectories " + kRules +
      "trajectories.yaml" + out);
  EXPECT_NE(bad_table.status, 0);
  EXPECT_NE(bad_table.output.find("range.yaml"), std::string::npos) << bad_table.output;
  // train takes no --laws-dir or --trajectories: its own inputs only, so that each refusal
  // below is the one named (the usage alone names every option).
  const std::string train = std::string(EXPERIMENT_TOOL) + " train --scenario " + kSource +
                            "/config/scenario_paper.yaml --urdf " + kSource + "/urdf/scara.urdf --rules-dir " + kRules;
  const test_support::CommandResult rules = test_support::runCommand(train + " --rules 1 --trials 1" + out);
  EXPECT_EQ(rules.status, 2) << rules.output;
  EXPECT_EQ(rules.output.rfind("experiment: --rules", 0), 0u) << rules.output;
  // Counts are capped (issue 26): 10^9 trials ran past every timeout without output.
  const test_support::CommandResult trials = test_support::runCommand(train + " --trials 1000000000" + out);
  EXPECT_EQ(trials.status, 2) << trials.output;
  EXPECT_EQ(trials.output.rfind("experiment: --trials: at most 1000", 0), 0u) << trials.output;
  const test_support::CommandResult date = test_support::runCommand(train + " --date 2026-13-45 --trials 1" + out);
  EXPECT_EQ(date.status, 2) << date.output;
  EXPECT_EQ(date.output.rfind("experiment: --date", 0), 0u) << date.output;
  EXPECT_EQ(entries(), before);
}

TEST_F(ExperimentOutputs, AFullDiskEndsInAnErrorAndLeavesNothingBehind)
{
  // Issue 26: with the file size limit of a full disk the bag's write threw out of rosbag's
  // destructor (exit 134), and a failed CSV write left an empty output folder. Each now exits 1
  // naming the file, and leaves no bag, no bag.active, no temporary file and no folder.
  const std::set<std::string> before = entries();
  // 4 KiB: the CSV (12 KiB) cannot be written; 50 KiB: the bag (180 KiB) cannot.
  const std::string bag = " --bag " + (dir_ / "x.bag").string();
  for (const auto& [extra, blocks] : std::vector<std::pair<std::string, int>>{ { "", 4 }, { bag, 4 }, { bag, 50 } })
    {
      const test_support::CommandResult r = test_support::runCommand(
          "trap '' XFSZ; ulimit -f " + std::to_string(blocks) + "; " + std::string(EXPERIMENT_TOOL) +
          " servo --start 0.13,0.585,0.108 --fmfnn " + kRules + "fmfnn.yaml" + common_ + " --out " +
          (dir_ / "o").string() + extra);
      EXPECT_EQ(r.status, 1) << blocks << " blocks" << extra << "\n" << r.output;
      EXPECT_NE(r.output.find(dir_.string()), std::string::npos) << r.output;  // names the file
      EXPECT_EQ(entries(), before) << blocks << " blocks" << extra;
    }
}

TEST_F(ExperimentOutputs, AnArrivalTheGroundTruthContradictsFailsTheRun)
{
  // Issue 26, row 8: a square of 4.6 cm where the tables were made for 4 cm; the servo reported
  // ARRIVED 37 mm from T and the tool exited 0.
  const fs::path scenario = dir_ / "big_square.yaml";
  {
    std::ofstream(scenario) << "extends: " << kSource << "/config/scenario_paper.yaml\nobject:\n  side: 0.046\n";
  }
  const test_support::CommandResult r = test_support::runCommand(
      std::string(EXPERIMENT_TOOL) + " servo --start 0.13,0.585,0.108 --fmfnn " + kRules + "fmfnn.yaml --scenario " +
      scenario.string() + " --urdf " + kSource + "/urdf/scara.urdf --rules-dir " + kRules + " --laws-dir " + kSource +
      "/config --trajectories " + kRules + "trajectories.yaml --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("a false arrival"), std::string::npos) << r.output;
  // The shipped scenario still exits 0.
  EXPECT_EQ(servo(" --out " + (dir_ / "p").string()).status, 0);
}

TEST_F(ExperimentOutputs, ThePlantTheLawModelsIsTheTablesUnlessToldAndAMismatchIsNamed)
{
  // Issue 22, "the plant as data": the tables record the plant they were learnt on (the shipped
  // ones the paper's, one sample of command delay), and the law models it; on a scenario with
  // two samples the tool names the difference once, and --plant-model scenario models the
  // scenario's plant instead, which changes the run.
  const fs::path scenario = dir_ / "delay2.yaml";
  {
    std::ofstream(scenario) << "extends: " << kSource << "/config/scenario_paper.yaml\ntiming:\n  command_delay_samples: 2\n";
  }
  const auto run = [&](const std::string& model, const fs::path& out) {
    return test_support::runCommand(std::string(EXPERIMENT_TOOL) + " servo --start 0.13,0.585,0.108 --fmfnn " + kRules +
                                    "fmfnn.yaml --scenario " + scenario.string() + " --urdf " + kSource +
                                    "/urdf/scara.urdf --rules-dir " + kRules + " --laws-dir " + kSource +
                                    "/config --trajectories " + kRules + "trajectories.yaml --out " + out.string() + model);
  };
  const test_support::CommandResult tables = run("", dir_ / "tables");
  EXPECT_NE(tables.output.find("command_delay_samples 2 vs 1"), std::string::npos) << tables.output;
  EXPECT_NE(tables.output.find("the law models the tables'"), std::string::npos) << tables.output;
  const std::string::size_type first = tables.output.find("plant is not the one");
  ASSERT_NE(first, std::string::npos) << tables.output;
  EXPECT_EQ(tables.output.find("plant is not the one", first + 1), std::string::npos) << "said once";
  const test_support::CommandResult scenario_model = run(" --plant-model scenario", dir_ / "scenario");
  EXPECT_NE(scenario_model.output.find("the law models the scenario's"), std::string::npos) << scenario_model.output;
  ASSERT_TRUE(fs::exists(dir_ / "tables" / "summary.json"));
  ASSERT_TRUE(fs::exists(dir_ / "scenario" / "summary.json"));
  EXPECT_NE(io::readTextFile((dir_ / "tables" / "summary.json").string()),
            io::readTextFile((dir_ / "scenario" / "summary.json").string()))
      << "the model the law is given must change its run";
  EXPECT_EQ(run(" --plant-model truth", dir_ / "bad").status, 2);
  // On the tables' own plant nothing is said.
  EXPECT_EQ(servo(" --out " + (dir_ / "paper").string()).output.find("plant is not"), std::string::npos);
}

TEST_F(ExperimentOutputs, TrainRecordsThePlantItIdentifiesNotTheScenarios)
{
  // Issue 22: train identifies the command delay and the lag from its identification moves (the
  // commands against the estimated distances) and the tables record what it found; on a plant
  // with two samples of delay and a 13/(s + 13) lag, not the paper's one and 6.5.
  const fs::path scenario = dir_ / "other_plant.yaml";
  {
    std::ofstream(scenario) << "extends: " << kSource << "/config/scenario_paper.yaml\ntiming:\n  command_delay_samples: 2\n"
                            << "motion:\n  lag_pole: 13\n  rotation_lag_pole: 13\n";
  }
  const test_support::CommandResult r = test_support::runCommand(
      std::string(EXPERIMENT_TOOL) + " train --trials 1 --scenario " + scenario.string() + " --urdf " + kSource +
      "/urdf/scara.urdf --rules-dir " + kRules + " --out " + (dir_ / "t").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("plant identified from the identification moves: command delay 2"), std::string::npos)
      << r.output;
  const learning::TrajectoryLibraryFile library = learning::loadTrajectoryLibrary((dir_ / "t" / "trajectories.yaml").string());
  ASSERT_TRUE(library.plant);
  EXPECT_EQ(library.plant->command_delay_samples, 2);
  EXPECT_EQ(library.plant->lag_pole, 13.0) << "within 10 %, recorded to two digits";
  const YAML::Node summary = YAML::LoadFile((dir_ / "t" / "summary.json").string());
  EXPECT_EQ(summary["plant"]["command_delay_samples"].as<int>(), 2);
  EXPECT_NEAR(summary["plant"]["lag_pole_per_s"].as<double>(), 13.0, 1.3);
  EXPECT_EQ(summary["plant"]["visual_period_s"].as<double>(), 0.16);
  EXPECT_LT(summary["plant"]["residual"].as<double>(), 0.3);
}

TEST_F(ExperimentOutputs, OneSetOfTablesServesFourCamerasOrRefusesOneTooCoarse)
{
  // Issue 23: with the shipped tables (the paper's camera, 750 px), f = 6 mm reported ARRIVED
  // 49 mm from T, f = 10 mm 82 mm, fy != fx 8 mm. The features are measured in the tables'
  // camera's pixels: each arrives (exit 0: ARRIVED, and the ground truth within 0.5 mm).
  const auto servo_with = [&](const std::string& name, const std::string& camera, const std::string& rules) {
    const fs::path scenario = dir_ / (name + ".yaml");
    {
      std::ofstream(scenario) << "extends: " << kSource << "/config/scenario_paper.yaml\ncamera:\n" << camera;
    }
    return test_support::runCommand(std::string(EXPERIMENT_TOOL) + " servo --start 0.13,0.585,0.108 --fmfnn " + kRules +
                                    "fmfnn.yaml --scenario " + scenario.string() + " --urdf " + kSource +
                                    "/urdf/scara.urdf --rules-dir " + rules + " --laws-dir " + kSource +
                                    "/config --trajectories " + kRules + "trajectories.yaml --out " +
                                    (dir_ / ("o_" + name)).string());
  };
  const std::vector<std::pair<std::string, std::string>> cameras = {
    { "f6", "  focal_length: 0.006\n" },
    { "f10", "  focal_length: 0.010\n" },
    { "fy800", "  sensor_height: 0.0045\n" },
    { "hd", "  width: 1280\n  height: 720\n  sensor_width: 0.0128\n  sensor_height: 0.0072\n" },
    // A lens that is no pinhole (config/scenario_distorted_camera.yaml's k1 = -0.3): the edges
    // are fitted straight in the pinhole's pixels and the corners undistorted.
    { "k1", "  distortion: [-0.3, 0.0, 0.0, 0.0, 0.0]\n" },
  };
  for (const auto& [name, camera] : cameras)
  {
    const test_support::CommandResult r = servo_with(name, camera, kRules);
    EXPECT_EQ(r.status, 0) << name << "\n" << r.output;
    EXPECT_NE(r.output.find("arrived after"), std::string::npos) << name << "\n" << r.output;
  }
  const test_support::CommandResult coarse = servo_with("f35", "  focal_length: 0.0035\n", kRules);
  EXPECT_EQ(coarse.status, 1) << coarse.output;
  EXPECT_NE(coarse.output.find("too coarse for the tables"), std::string::npos) << coarse.output;
  EXPECT_NE(coarse.output.find("fx 350"), std::string::npos) << coarse.output;

  // The metric can fail: tables that claim to have been calibrated with a 600 px camera, on the
  // f = 6 mm camera, are not rescaled for, and the servo does not arrive where it says.
  const fs::path lying = dir_ / "lying_rules";
  fs::create_directories(lying);
  for (const char* table : { "yaw.yaml", "pitch.yaml" })
    fs::copy_file(kRules + table, lying / table);
  io::RuleTable range = io::loadRuleTable(kRules + "range.yaml");
  range.provenance.setParameter("camera_fx", 600.0);
  range.provenance.setParameter("camera_fy", 600.0);
  io::saveRuleTable(range, (lying / "range.yaml").string());
  EXPECT_NE(servo_with("f6_lying", "  focal_length: 0.006\n", lying.string() + "/").status, 0);
}

TEST_F(ExperimentOutputs, AHugeStartHeadingIsBoundedWork)
{
  // Issue 26: `--start x,y,z,1e300` (and +-1e17) never returned. The heading is reduced like any
  // other, so each answers at once: here the heading points away from the square, refused.
  for (const char* yaw : { "1e300", "1e17", "-1e17" })
  {
    const test_support::CommandResult r = test_support::runCommand(
        "timeout -s KILL 60 " + std::string(EXPERIMENT_TOOL) + " servo --start 0.13,0.585,0.108," + yaw +
        " --fmfnn " + kRules + "fmfnn.yaml" + common_ + " --out " + (dir_ / "o").string());
    EXPECT_EQ(r.status, 1) << yaw << "\n" << r.output;
    EXPECT_NE(r.output.find("not in view"), std::string::npos) << r.output;
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(ExperimentOutputs, TablesThatDoNotBelongTogetherAreRefusedAsTheNodeletRefusesThem)
{
  // Three networks for a library of four classes: accepted headless before, refused by the
  // nodelet's reload; now one validation (control::ServoTables::validate) for both.
  learning::FmfnnSetFile shipped = learning::loadFmfnnSet(kRules + "fmfnn.yaml");
  std::vector<double> keys(shipped.set.deltaF3Keys().begin(), shipped.set.deltaF3Keys().end() - 1);
  std::vector<learning::Fmfnn> networks;
  for (std::size_t i = 0; i + 1 < shipped.set.size(); ++i)
    networks.push_back(shipped.set.network(i));
  shipped.set = learning::FmfnnSet(keys, networks);
  const fs::path three = dir_ / "three.yaml";
  learning::saveFmfnnSet(shipped, three.string());
  const test_support::CommandResult r = test_support::runCommand(
      std::string(EXPERIMENT_TOOL) + " servo --fmfnn " + three.string() + common_ + " --out " + (dir_ / "s").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("do not belong together"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "s"));
}

TEST_F(ExperimentOutputs, TrackingThatCannotBeOrLosesTheSquareFails)
{
  const std::string track = std::string(EXPERIMENT_TOOL) + " track --fmfnn " + kRules + "fmfnn.yaml" + common_ +
                            " --out " + (dir_ / "t").string();
  for (const char* bad : { " --speed 10", " --speed 1e-12", " --from 0.43,0.558,0.43 --to 0.43,0.558,0.43",
                           " --speed nan" })
  {
    const test_support::CommandResult r = test_support::runCommand(track + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "t"));
  // The square carried out of view: a non-zero exit that says so.
  const test_support::CommandResult lost = test_support::runCommand(track + " --to 0.5,2.0,0.108 --speed 0.05");
  EXPECT_EQ(lost.status, 1) << lost.output;
  EXPECT_NE(lost.output.find("lost"), std::string::npos) << lost.output;
}

}  // namespace
}  // namespace experiments
}  // namespace fuzzy_visual_servo
