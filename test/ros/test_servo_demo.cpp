// The whole ROS pipeline of the demo (ScaraSim -> FeatureExtractor -> FuzzyEstimator ->
// ServoController in one manager under /use_sim_time) servos from A1 to T, and ends where the
// headless runner of the experiments, stepping the same core objects, ends.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/ResetCamera.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;

namespace
{
constexpr double EPS = 1e-9;            // [m]
constexpr double kWallTimeout = 120.0;  // [s] for one servo through ROS

/// Spins until `done` or `seconds` of wall time passed (ros::Duration runs on the simulator's clock).
template <class Done>
bool spinUntil(Done done, double seconds)
{
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && !done() && ros::WallTime::now() < deadline)
  {
    ros::spinOnce();
    ros::WallDuration(0.0005).sleep();
  }
  return done();
}

/// A servo from a start through the ROS pipeline, recorded as the headless runner records one:
/// the servo states of the trial with the simulator's ground truth at each image.
class RosServo
{
public:
  RosServo()
  {
    state_sub_ = nh_.subscribe<fvs::ServoState>("servo_state", 1000, [this](const fvs::ServoState::ConstPtr& m) {
      if (m->header.stamp < last_state_stamp_)
        ++clock_restarts_;
      last_state_stamp_ = m->header.stamp;
      states_.push_back(m);
      last_trial_ = std::max(last_trial_, m->trial);
    });
    truth_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
        "ground_truth/camera_pose", 4000, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
          if (m->header.stamp < last_truth_stamp_)
            truth_.clear();
          last_truth_stamp_ = m->header.stamp;
          truth_[m->header.stamp] = fvs::cameraPoseFromMsg(m->pose);
        });
  }

  /// Resets the simulator to `start` and servos until ARRIVED plus settle_samples, or
  /// max_samples; the sample times are those of the simulator after its reset.
  std::vector<ex::ServoSample> run(const Eigen::Vector3d& start, const fvs::sim::Scenario& scenario,
                                   const fvs::sim::CameraPose& desired, const ex::ServoRunOptions& options)
  {
    std::vector<ex::ServoSample> samples;
    const double period = scenario.timing.visual_period;
    const auto ready = [&] {
      return ros::service::exists("reset", false) && ros::service::exists("servo_controller/start", false) &&
             last_state_stamp_.toSec() > 2.5 * period;
    };
    if (!spinUntil(ready, kWallTimeout))
      return samples;
    // As demo_supervisor: on only once the controller answers images later than any before
    // the reset, so that nothing of before it is part of the run.
    const ros::Time before_reset = last_state_stamp_;
    const std::size_t restarts = clock_restarts_;
    fvs::ResetCamera reset;
    reset.request.position.x = start.x();
    reset.request.position.y = start.y();
    reset.request.position.z = start.z();
    if (!ros::service::call("reset", reset) || !reset.response.success)
      return samples;
    const auto answered_after_reset = [&] {
      return clock_restarts_ > restarts && last_state_stamp_ > before_reset + ros::Duration(2 * period);
    };
    if (!spinUntil(answered_after_reset, kWallTimeout))
      return samples;
    states_.clear();
    const std::uint32_t trial_before = last_trial_;
    std_srvs::Trigger trigger;
    if (!ros::service::call("servo_controller/start", trigger) || !trigger.response.success)
      return samples;

    std::vector<fvs::ServoState::ConstPtr> run;
    std::size_t arrived = 0;
    spinUntil([&] {
      for (const fvs::ServoState::ConstPtr& m : states_)
        if (m->trial > trial_before && run.size() < options.max_samples && arrived <= options.settle_samples)
        {
          run.push_back(m);
          arrived += m->phase == fvs::ServoState::ARRIVED ? 1 : 0;
        }
      states_.clear();
      return run.size() >= options.max_samples || arrived > options.settle_samples;
    }, kWallTimeout);
    if (run.empty())
      return samples;
    const ros::Time last = run.back()->header.stamp;
    spinUntil([&] { return !truth_.empty() && truth_.rbegin()->first >= last; }, 10.0);
    for (const fvs::ServoState::ConstPtr& m : run)
    {
      const auto truth = truth_.find(m->header.stamp);
      if (truth == truth_.end())
      {
        ADD_FAILURE() << "no ground truth at t = " << m->header.stamp.toSec() << " s";
        return {};
      }
      ex::ServoSample s;
      s.index = samples.size() + 1;
      s.time = m->header.stamp.toSec();
      s.features_valid = m->phase != fvs::ServoState::LOST;
      s.status = fvs::fromMsg(*m);
      s.camera = truth->second;
      s.object_centre = scenario.object.centre;
      s.desired = desired;
      samples.push_back(s);
    }
    return samples;
  }

private:
  ros::NodeHandle nh_;
  ros::Subscriber state_sub_, truth_sub_;
  std::vector<fvs::ServoState::ConstPtr> states_;
  std::uint32_t last_trial_ = 0;
  ros::Time last_state_stamp_;
  std::size_t clock_restarts_ = 0;
  std::map<ros::Time, fvs::sim::CameraPose> truth_;
  ros::Time last_truth_stamp_;
};

class ServoDemo : public ::testing::Test
{
protected:
  /// One servo from A1 through ROS and one headless, shared by the tests.
  static void SetUpTestSuite()
  {
    ros::NodeHandle pnh("~");
    scenario_ = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
    const Eigen::Vector3d to_object = scenario_.object.centre - scenario_.points.target;
    fvs::sim::CameraPose desired;
    desired.position = scenario_.points.target;
    desired.yaw = std::atan2(to_object.y(), to_object.x());
    a1_ = scenario_.points.test_starts.at(0);
    const std::size_t delay = std::size_t(scenario_.timing.command_delay_samples);

    RosServo ros_servo;
    ros_samples_ = ros_servo.run(a1_, scenario_, desired, ex::ServoRunOptions());
    if (!ros_samples_.empty())
      ros_metrics_ = ex::servoMetrics(ros_samples_, a1_, delay);

    const std::string rules = pnh.param<std::string>("rules_dir", "");
    const std::string learned = pnh.param<std::string>("learned_dir", "");
    const fvs::learning::TrajectoryLibrary library =
        fvs::learning::loadTrajectoryLibrary(learned + "/trajectories.yaml").library;
    ex::ExperimentRig rig(scenario_, pnh.param<std::string>("urdf_file", ""),
                          fvs::estimation::loadEstimatorTables(
                              { rules + "/yaw.yaml", rules + "/pitch.yaml", rules + "/range.yaml" }));
    ex::ServoRunner runner(rig, fvs::learning::loadFmfnnSet(learned + "/fmfnn.yaml").set,
                           rig.servoParameters(library.trajectory(ex::fullSpeedClass(library)).f3_at_d));
    headless_ = ex::runServo(runner, a1_, 0.0);
  }

  static fvs::sim::Scenario scenario_;
  static Eigen::Vector3d a1_;
  static std::vector<ex::ServoSample> ros_samples_;
  static std::optional<ex::ServoMetrics> ros_metrics_;
  static ex::ServoRun headless_;
};

fvs::sim::Scenario ServoDemo::scenario_;
Eigen::Vector3d ServoDemo::a1_;
std::vector<ex::ServoSample> ServoDemo::ros_samples_;
std::optional<ex::ServoMetrics> ServoDemo::ros_metrics_;
ex::ServoRun ServoDemo::headless_;

TEST_F(ServoDemo, RosPipelineArrivesAtTFromA1WithinTolerance)
{
  const double tolerance = ros::NodeHandle("~").param("final_error_tolerance", 1e-3);
  ASSERT_FALSE(ros_samples_.empty()) << "the ROS servo from A1 did not run (services, reset or start failed)";
  ASSERT_TRUE(ros_metrics_);
  EXPECT_TRUE(ros_metrics_->arrived) << "not arrived after " << ros_samples_.size() << " samples";
  RecordProperty("final_error_um", std::to_string(int(std::lround(1e6 * ros_metrics_->final_error))));
  EXPECT_LE(ros_metrics_->final_error, tolerance);
  EXPECT_NEAR((ros_metrics_->a - a1_).norm(), 0.0, EPS);
  EXPECT_LE((ros_samples_.front().camera.position - a1_).norm(), 1e-6) << "the run did not begin at rest at A1";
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

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_servo_demo");
  return RUN_ALL_TESTS();
}
