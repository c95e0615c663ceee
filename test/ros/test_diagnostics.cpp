// Every nodelet publishes /diagnostics (test/ros/diagnostics.test): during a servo from A1 each
// reports the rates of its inputs and outputs near the camera's 6.25 Hz and its own statuses
// OK, the estimator and the controller name the tables they run on; with the square hidden the
// extractor says there is no square and the controller that the target is lost and the robot
// stopped.
#include <cstdlib>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/ros/ros_servo_runner.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;
using diagnostic_msgs::DiagnosticStatus;

namespace
{
std::string value(const DiagnosticStatus& s, const std::string& key)
{
  for (const auto& kv : s.values)
    if (kv.key == key)
      return kv.value;
  return "";
}

/// Hides the square from the first image after the next reset, for good (ScaraSim's faults).
bool hideTheSquare()
{
  dynamic_reconfigure::Reconfigure srv;
  for (const auto& [name, v] : { std::pair<const char*, int>{ "occlusion_start", 1 }, { "occlusion_samples", -1 } })
  {
    dynamic_reconfigure::IntParameter i;
    i.name = name;
    i.value = v;
    srv.request.config.ints.push_back(i);
  }
  return ros::service::call("scara_sim/set_parameters", srv);
}

class Diagnostics : public testing::Test
{
protected:
  void SetUp() override
  {
    sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const DiagnosticStatus& s : m->status)
          {
            latest_[s.name] = s;
            if (m->header.stamp > since_)
              ++updates_since_[s.name];
          }
        });
  }

  /// Spins until each status named has come in at least n updates stamped after `since` (ROS
  /// time). A nodelet publishes at most once per ~diagnostic_period of ROS time and at most ten
  /// times per wall second, so how much simulated time that takes depends on the machine's pace.
  template <typename Names>
  bool waitForUpdates(const Names& names, const ros::Time& since, int n)
  {
    since_ = since;
    updates_since_.clear();
    return fvs::spinUntil(
        [&] {
          for (const auto& name : names)
            if (updates_since_[name] < n)
              return false;
          return true;
        },
        120.0);
  }

  /// The latest status of that name; fails the test when there is none.
  DiagnosticStatus status(const std::string& name)
  {
    const auto it = latest_.find(name);
    if (it == latest_.end())
    {
      std::string names;
      for (const auto& [n, s] : latest_)
        names += "\n  " + n;
      ADD_FAILURE() << "no status " << name << " on /diagnostics; there are:" << names;
      return DiagnosticStatus();
    }
    return it->second;
  }

  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  std::map<std::string, DiagnosticStatus> latest_;
  ros::Time since_;
  std::map<std::string, int> updates_since_;
};
}  // namespace

TEST_F(Diagnostics, EveryNodeletReportsItsRatesAndStatusesAndALostTarget)
{
  ros::NodeHandle pnh("~");
  const fvs::sim::Scenario scenario = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
  const std::string rules = pnh.param<std::string>("rules_dir", "");
  fvs::RosServoOptions options;
  options.wall_timeout = 120.0;
  options.max_samples = 60;
  fvs::RosServoRunner runner(nh_, scenario, options);
  ASSERT_EQ(runner.waitForPipeline(), "");
  const fvs::RosServoRun run = runner.servoFrom(scenario.points.test_starts.at(0));
  ASSERT_EQ(run.failure, "");
  ASSERT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Arrived);
  // Rates, in ROS time (the simulator's): an image every visual period, each answered. Read
  // after the simulation ran on at rest for longer than the rates' window (5 updates): the
  // reset's jump of the clock (to a whole second, docs/simulator.md) has no images. The wait
  // counts updates, not seconds: on a fast machine the simulation outruns the wall-clock bound
  // on updates, and 7 s of ROS time could still hold the jump.
  const std::vector<std::string> rates = { "scara_sim: images out", "scara_sim: commands in",
                                           "feature_extractor: images in", "feature_extractor: features out",
                                           "fuzzy_estimator: features in", "fuzzy_estimator: estimate out",
                                           "servo_controller: features in", "servo_controller: camera_motion out",
                                           "servo_markers: servo_state in" };
  ASSERT_TRUE(runner.unpause());
  ASSERT_TRUE(waitForUpdates(rates, ros::Time::now(), 7)) << "fewer than 7 /diagnostics updates of each rate";
  const double camera_rate = 1.0 / scenario.timing.visual_period;
  for (const std::string& name : rates)
  {
    const DiagnosticStatus s = status(name);
    EXPECT_EQ(s.level, DiagnosticStatus::OK) << name << ": " << s.message;
    const double hz = std::atof(value(s, "Actual frequency (Hz)").c_str());
    EXPECT_NEAR(hz, camera_rate, 0.15 * camera_rate) << name;
  }
  for (const std::string name : { "scara_sim: lockstep", "feature_extractor: features", "feature_extractor: camera",
                            "fuzzy_estimator: tables", "fuzzy_estimator: estimate", "servo_controller: servo",
                            "servo_controller: tables", "servo_markers: tf" })
  {
    const DiagnosticStatus s = status(name);
    EXPECT_EQ(s.level, DiagnosticStatus::OK) << name << ": " << s.message;
    EXPECT_EQ(s.hardware_id, "/" + name.substr(0, name.find(':'))) << name;
  }
  // Which tables, and where they came from.
  EXPECT_EQ(value(status("fuzzy_estimator: tables"), "range table"), rules + "/range.yaml");
  EXPECT_EQ(value(status("servo_controller: tables"), "fmfnn"), rules + "/fmfnn.yaml");
  EXPECT_NE(value(status("servo_controller: tables"), "fmfnn made by"), "");

  // The square hidden from the first image of the next run: no square, a lost target.
  ASSERT_TRUE(hideTheSquare());
  const fvs::RosServoRun lost = runner.servoFrom(scenario.points.test_starts.at(0));
  ASSERT_EQ(lost.failure, "");
  ASSERT_FALSE(lost.samples.empty());
  EXPECT_EQ(lost.samples.back().status.phase, fvs::control::ServoPhase::Lost);
  // Updates made after the loss (the simulation runs on, the square still hidden).
  ASSERT_TRUE(runner.unpause());
  const std::vector<std::string> lost_statuses = { "feature_extractor: features", "servo_controller: servo" };
  ASSERT_TRUE(waitForUpdates(lost_statuses, ros::Time::now(), 2));
  const DiagnosticStatus features = status("feature_extractor: features");
  EXPECT_EQ(features.level, DiagnosticStatus::WARN);
  EXPECT_NE(features.message.find("no square in view"), std::string::npos) << features.message;
  const DiagnosticStatus servo = status("servo_controller: servo");
  EXPECT_EQ(servo.level, DiagnosticStatus::WARN);
  EXPECT_NE(servo.message.find("target lost"), std::string::npos) << servo.message;
  EXPECT_EQ(value(servo, "phase"), "LOST");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_diagnostics");
  return RUN_ALL_TESTS();
}
