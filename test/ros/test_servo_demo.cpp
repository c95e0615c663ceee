// The whole ROS pipeline of the demo (ScaraSim -> FeatureExtractor -> FuzzyEstimator ->
// ServoController in one manager under /use_sim_time) servos from A1 to T, and ends where the
// headless runner of the experiments, stepping the same core objects, ends.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/ros_servo_runner.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;

namespace
{
constexpr double EPS = 1e-9;            // [m]
constexpr double kWallTimeout = 120.0;  // [s] for one servo through ROS

class ServoDemo : public ::testing::Test
{
protected:
  /// One servo from A1 through ROS and one headless, shared by the tests.
  static void SetUpTestSuite()
  {
    ros::NodeHandle pnh("~");
    scenario_ = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
    // A1 with its angles (points.test_start_angles: the free camera's are turned in all three).
    start_ = ex::testStarts(scenario_).at(0);
    a1_ = start_.position;
    const std::size_t delay = std::size_t(scenario_.timing.command_delay_samples);

    // What demo_supervisor does for each start, with the headless runner's limits.
    fvs::RosServoOptions options;
    options.max_samples = ex::ServoRunOptions().max_samples;
    options.settle_samples = ex::ServoRunOptions().settle_samples;
    options.wall_timeout = kWallTimeout;
    // With ~twist_frame: every camera_twist of the run, to check its frame.
    ros::Subscriber twist_sub;
    if (pnh.getParam("twist_frame", twist_frame_))
      twist_sub = ros::NodeHandle().subscribe<geometry_msgs::TwistStamped>(
          "camera_twist", 1000, [&twists = twists_](const geometry_msgs::TwistStamped::ConstPtr& m) { twists.push_back(*m); });
    fvs::RosServoRunner ros_runner(ros::NodeHandle(), scenario_, options);
    ros_failure_ = ros_runner.waitForPipeline();
    if (ros_failure_.empty())
    {
      fvs::RosServoRun run = ros_runner.servoFrom(start_);
      ros_samples_ = std::move(run.samples);
      ros_failure_ = run.failure;
    }
    if (!ros_samples_.empty())
      ros_metrics_ = ex::servoMetrics(ros_samples_, a1_, delay);

    const std::string rules = pnh.param<std::string>("rules_dir", "");
    const std::string learned = pnh.param<std::string>("learned_dir", "");
    const fvs::learning::TrajectoryLibrary library =
        fvs::learning::loadTrajectoryLibrary(learned + "/trajectories.yaml").library;
    ex::ExperimentRig rig(scenario_, pnh.param<std::string>("urdf_file", ""),
                          fvs::estimation::loadEstimatorTables(
                              fvs::estimation::EstimatorTablePaths::inDirectory(rules)));
    ex::ServoRunner runner(rig, fvs::learning::loadFmfnnSet(learned + "/fmfnn.yaml").set, library,
                           rig.servoParameters(library.fullSpeedF3AtD()));
    headless_ = ex::runServo(runner, start_);
  }

  static fvs::sim::Scenario scenario_;
  static fvs::sim::CameraPose start_;
  static Eigen::Vector3d a1_;
  static std::vector<ex::ServoSample> ros_samples_;
  static std::string ros_failure_;
  static std::optional<ex::ServoMetrics> ros_metrics_;
  static ex::ServoRun headless_;
  static std::string twist_frame_;
  static std::vector<geometry_msgs::TwistStamped> twists_;
};

fvs::sim::Scenario ServoDemo::scenario_;
fvs::sim::CameraPose ServoDemo::start_;
Eigen::Vector3d ServoDemo::a1_;
std::vector<ex::ServoSample> ServoDemo::ros_samples_;
std::string ServoDemo::ros_failure_;
std::optional<ex::ServoMetrics> ServoDemo::ros_metrics_;
ex::ServoRun ServoDemo::headless_;
std::string ServoDemo::twist_frame_;
std::vector<geometry_msgs::TwistStamped> ServoDemo::twists_;

// With ~twist_frame (demo_servo_twist_tool.test): the commands went out in that frame, and the
// run is still the headless one (the tests below), so the simulator read them back exactly.
TEST_F(ServoDemo, TheTwistsAreInTheFrameAsked)
{
  if (twist_frame_.empty())
    GTEST_SKIP() << "no ~twist_frame";
  ASSERT_FALSE(twists_.empty()) << "no camera_twist heard";
  std::size_t moving = 0;
  for (const geometry_msgs::TwistStamped& t : twists_)
  {
    EXPECT_EQ(t.header.frame_id, twist_frame_);
    moving += std::abs(t.twist.linear.x) + std::abs(t.twist.linear.y) + std::abs(t.twist.linear.z) > 0.0;
  }
  EXPECT_GT(moving, 10u) << "the twists in " << twist_frame_ << " commanded no motion";
}

TEST_F(ServoDemo, RosPipelineArrivesAtTFromA1WithinTolerance)
{
  const double tolerance = ros::NodeHandle("~").param("final_error_tolerance", 1e-3);
  ASSERT_FALSE(ros_samples_.empty()) << "the ROS servo from A1 did not run: " << ros_failure_;
  ASSERT_TRUE(ros_metrics_);
  EXPECT_TRUE(ros_metrics_->arrived) << "not arrived after " << ros_samples_.size() << " samples";
  RecordProperty("final_error_um", std::to_string(int(std::lround(1e6 * ros_metrics_->final_error))));
  EXPECT_LE(ros_metrics_->final_error, tolerance);
  EXPECT_NEAR((ros_metrics_->a - a1_).norm(), 0.0, EPS);
  EXPECT_LE((ros_samples_.front().camera.position - a1_).norm(), 1e-6) << "the run did not begin at rest at A1";
  // In each angle too (0 on the SCARA; the free camera's goal, issue 12: 0.3 deg).
  const double angle_tolerance = ros::NodeHandle("~").param("final_angle_tolerance", 0.3 * M_PI / 180.0);
  RecordProperty("final_angle_error_udeg",
                 std::to_string(int(std::lround(1e6 * ros_metrics_->finalAngleError() * 180.0 / M_PI))));
  EXPECT_LE(ros_metrics_->finalAngleError(), angle_tolerance);
  EXPECT_NEAR(ros_samples_.front().camera.pitch, start_.pitch, 1e-5);
  EXPECT_NEAR(ros_samples_.front().camera.roll, start_.roll, 1e-5);
}

TEST_F(ServoDemo, RosPipelineEndsWhereTheHeadlessRunnerEnds)
{
  const double tolerance = ros::NodeHandle("~").param("parity_tolerance", 1e-3);
  ASSERT_FALSE(ros_samples_.empty());
  ASSERT_TRUE(headless_.metrics.arrived);
  const Eigen::Vector3d ros_end = ros_samples_.back().camera.position;
  const Eigen::Vector3d headless_end = headless_.samples.back().camera.position;
  RecordProperty("parity_distance_um", std::to_string(int(std::lround(1e6 * (ros_end - headless_end).norm()))));
  EXPECT_LE((ros_end - headless_end).norm(), tolerance)
      << "ROS ends at " << ros_end.transpose() << ", headless at " << headless_end.transpose();
  // Both pass D at the same image: A->D is the same law on the same start.
  EXPECT_EQ(ros_metrics_->samples_a_to_d, headless_.metrics.samples_a_to_d);
}

// Begun as the headless runner begins (paused, reset, start, unpaused) and in lockstep, the run
// through ROS is the headless run, image for image: the same number of samples, phases and
// camera positions. Only the stamps differ (the ROS clock goes on across resets).
TEST_F(ServoDemo, RosRunIsTheHeadlessRunSampleForSample)
{
  if (!ros::NodeHandle("~").param("sample_parity", true))
    GTEST_SKIP() << "~sample_parity false: the ROS run's images are not the headless run's";
  const double tolerance = ros::NodeHandle("~").param("sample_parity_tolerance", 1e-9);
  ASSERT_FALSE(ros_samples_.empty());
  ASSERT_EQ(ros_samples_.size(), headless_.samples.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < ros_samples_.size(); ++k)
  {
    const ex::ServoSample& r = ros_samples_[k];
    const ex::ServoSample& h = headless_.samples[k];
    EXPECT_EQ(r.status.phase, h.status.phase) << "sample " << k + 1;
    EXPECT_NEAR(r.time, h.time, 1e-6) << "sample " << k + 1 << ": the run's own time";
    worst = std::max(worst, (r.camera.position - h.camera.position).norm());
  }
  RecordProperty("sample_parity_distance_nm", std::to_string(int(std::lround(1e9 * worst))));
  EXPECT_LE(worst, tolerance);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_servo_demo");
  return RUN_ALL_TESTS();
}
