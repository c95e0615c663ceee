// Online learning through ROS (ServoController ~learn): learning trials of class 0 from its start
// through the whole pipeline teach the network exactly what the headless training of the same trials
// (experiments::trainNetworks, as `experiment train`) teaches it, and ~save_tables writes it.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/ros_servo_runner.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;
namespace fs = std::filesystem;

namespace
{
constexpr double EPS = 0.0;  // the same arithmetic on the same images: the same weights

bool call(const std::string& service, std::string* message)
{
  std_srvs::Trigger trigger;
  const bool ok = ros::service::call(service, trigger) && trigger.response.success;
  *message = trigger.response.message;
  return ok;
}

class ServoLearning : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    ros::NodeHandle pnh("~");
    scenario_ = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
    rules_ = pnh.param<std::string>("rules_dir", "");
    trials_ = std::size_t(pnh.param("trials", 2));
    const fvs::learning::TrajectoryLibraryFile library_file =
        fvs::learning::loadTrajectoryLibrary(rules_ + "/trajectories.yaml");
    library_.emplace(library_file.library);
    // Each class's start L_i, as experiment train recorded it (the classes are sorted by delta F3
    // at D, not by L_i).
    for (const std::optional<Eigen::Vector3d>& start :
         fvs::learning::recordedStarts(library_file.provenance, library_->size(), "trajectories.yaml"))
    {
      ASSERT_TRUE(start) << "the shipped library records no start for class " << starts_.size();
      starts_.push_back(*start);
    }
    std::string pattern = (fs::temp_directory_path() / "fvs_servo_learning_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;

    // The learning the shipped tables were made with (paper's sign rule, credited 3 samples back).
    learning_.rule = fvs::learning::LearningRule::PaperSign;
    learning_.eta = 1e-6;
    learning_.credit_delay = 3;
    // Untrained networks, as `experiment train` starts from.
    initial_.emplace(fvs::learning::initialFmfnnSet(*library_, fvs::learning::FmfnnLayout{}, 1.0));
    fvs::learning::FmfnnSetFile file{ "initial", {}, *initial_ };
    file.provenance.tool = "test_servo_learning";
    file.provenance.scenario = scenario_.source;
    file.provenance.date = "2026-12-13";
    fvs::learning::recordTraining(fvs::learning::FmfnnLayout{}, 1.0, learning_, 0, &file.provenance);
    initial_file_ = (dir_ / "initial.yaml").string();
    fvs::learning::saveFmfnnSet(file, initial_file_);

    // Headless: the same trials of class 0 from its start (trainNetworks trains every class;
    // class 0 is the one compared).
    ex::ExperimentRig rig(scenario_, pnh.param<std::string>("urdf_file", ""),
                          fvs::estimation::loadEstimatorTables(
                              fvs::estimation::EstimatorTablePaths::inDirectory(rules_)));
    ex::TrainingOptions options;
    options.trials = trials_;
    options.learning = learning_;
    headless_.emplace(ex::trainNetworks(rig, *library_, starts_, options).networks);
  }

  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fvs::sim::Scenario scenario_;
  static std::string rules_;
  static std::size_t trials_;
  static std::optional<fvs::learning::TrajectoryLibrary> library_;
  static std::vector<Eigen::Vector3d> starts_;
  static fvs::learning::LearningParameters learning_;
  static std::optional<fvs::learning::FmfnnSet> initial_, headless_;
  static fs::path dir_;
  static std::string initial_file_;
};

fvs::sim::Scenario ServoLearning::scenario_;
std::string ServoLearning::rules_;
std::size_t ServoLearning::trials_ = 0;
std::optional<fvs::learning::TrajectoryLibrary> ServoLearning::library_;
std::vector<Eigen::Vector3d> ServoLearning::starts_;
fvs::learning::LearningParameters ServoLearning::learning_;
std::optional<fvs::learning::FmfnnSet> ServoLearning::initial_;
std::optional<fvs::learning::FmfnnSet> ServoLearning::headless_;
fs::path ServoLearning::dir_;
std::string ServoLearning::initial_file_;

TEST_F(ServoLearning, LearningTrialsThroughRosTeachWhatTheHeadlessTrainingTeaches)
{
  const std::string learned_file = (dir_ / "learned.yaml").string();
  ros::param::set("/servo_controller/fmfnn_file", initial_file_);
  ros::param::set("/servo_controller/learn", true);
  ros::param::set("/servo_controller/learn_class", 0);
  ros::param::set("/servo_controller/learned_fmfnn_file", learned_file);

  fvs::RosServoOptions options;
  options.wall_timeout = 120.0;
  fvs::RosServoRunner runner(ros::NodeHandle(), scenario_, options);
  ASSERT_EQ(runner.waitForPipeline(), "");
  std::string message;
  ASSERT_TRUE(call("/servo_controller/reload_tables", &message)) << message;

  const std::size_t length = library_->trajectory(0).size() + ex::TrainingOptions().hold_samples;
  for (std::size_t trial = 1; trial <= trials_; ++trial)
  {
    const fvs::RosServoRun run = runner.servoFrom(starts_[0]);
    ASSERT_EQ(run.failure, "") << "trial " << trial;
    ASSERT_FALSE(run.samples.empty());
    // The trial ends by itself (IDLE) after the trajectory's length plus the hold, in D->T.
    EXPECT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Idle) << "trial " << trial;
    std::size_t d_to_t = 0;
    for (const fvs::experiments::ServoSample& s : run.samples)
      d_to_t += s.status.phase == fvs::control::ServoPhase::DToT ? 1 : 0;
    EXPECT_EQ(d_to_t, length) << "trial " << trial;
  }

  ASSERT_TRUE(call("/servo_controller/save_tables", &message)) << message;
  const fvs::learning::FmfnnSetFile learned = fvs::learning::loadFmfnnSet(learned_file);
  ASSERT_EQ(learned.set.size(), library_->size());
  const fvs::learning::Fmfnn& ros_network = learned.set.network(0);
  const fvs::learning::Fmfnn& headless_network = headless_->network(0);
  ASSERT_EQ(ros_network.size(), headless_network.size());
  double largest_change = 0.0;
  for (std::size_t j = 0; j < ros_network.size(); ++j)
  {
    EXPECT_NEAR(ros_network.weights()[j], headless_network.weights()[j], EPS) << "rule " << j;
    largest_change = std::max(largest_change, std::abs(ros_network.weights()[j] - initial_->network(0).weights()[j]));
  }
  EXPECT_GT(largest_change, 1e-4) << "the trials taught the network nothing";
  // Only the trained class changes.
  for (std::size_t c = 1; c < library_->size(); ++c)
    EXPECT_EQ(learned.set.network(c), initial_->network(c)) << "class " << c;
  EXPECT_EQ(learned.provenance.parameters.at("learning_trials"), std::to_string(trials_));

  // The trusted table is never the one written.
  ros::param::set("/servo_controller/learned_fmfnn_file", initial_file_);
  EXPECT_FALSE(call("/servo_controller/save_tables", &message));
  EXPECT_NE(message.find("fmfnn_file"), std::string::npos) << message;
  EXPECT_EQ(fvs::learning::loadFmfnnSet(initial_file_).set, *initial_);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_servo_learning");
  return RUN_ALL_TESTS();
}
