// Issue 22, item 6: the record -> retrain -> reload workflow on a plant with two samples of
// command delay, through the real nodelets and the simulator. The shipped tables, the law
// modelling the one-sample plant they record, overshoot T there. Learning trials of every class
// run on that plant through the ServoController (~learn, the law told the delay: the trials
// predict the sample beyond the networks' one); record.launch's recorder writes them into a bag;
// `retrain` learns from the bag open loop what the trials learnt online; reloaded, the tables
// and the told law arrive from A1..A4 within 0.5 mm without passing T by more than 0.5 mm.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/ros_servo_runner.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "../support/run_command.h"

namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;
namespace fs = std::filesystem;

namespace
{
constexpr double kTolerance = 0.5e-3;  // [m] issue 22's arrival and overshoot bound

bool call(const std::string& service, std::string* message)
{
  std_srvs::Trigger trigger;
  const bool ok = ros::service::call(service, trigger) && trigger.response.success;
  *message = trigger.response.message;
  return ok;
}

/// The servos from A1..A4 with the tables loaded now, as the demo measures them.
/// Whether `node` has an inbound connection on `topic` that is up (its slave API's getBusInfo,
/// as `rosnode info` reads it).
bool connectedInbound(const std::string& node, const std::string& topic)
{
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = node;
  if (!ros::master::execute("lookupNode", request, response, payload, false))
    return false;
  const std::string uri = payload;
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(uri, host, port))
    return false;
  XmlRpc::XmlRpcClient client(host.c_str(), int(port), "/");
  XmlRpc::XmlRpcValue args, info;
  args[0] = ros::this_node::getName();
  if (!client.execute("getBusInfo", args, info) || info.getType() != XmlRpc::XmlRpcValue::TypeArray || info.size() < 3)
    return false;
  XmlRpc::XmlRpcValue& connections = info[2];
  for (int i = 0; i < connections.size(); ++i)
  {
    XmlRpc::XmlRpcValue& c = connections[i];
    // [id, peer, direction, transport, topic, connected, ...]
    if (c.size() >= 6 && std::string(c[2]) == "i" && std::string(c[4]) == topic && bool(c[5]))
      return true;
  }
  return false;
}

std::vector<ex::ServoMetrics> servoFromTestStarts(fvs::RosServoRunner& runner, const fvs::sim::Scenario& scenario)
{
  std::vector<ex::ServoMetrics> metrics;
  for (const fvs::sim::CameraPose& start : ex::testStarts(scenario))
  {
    const fvs::RosServoRun run = runner.servoFrom(start.position, start.yaw);
    EXPECT_EQ(run.failure, "") << fvs::sim::describePose(start);
    if (!run.failure.empty() || run.samples.empty())
      continue;
    metrics.push_back(ex::servoMetrics(run.samples, start.position,
                                       static_cast<std::size_t>(scenario.timing.command_delay_samples)));
  }
  return metrics;
}

double largestOvershoot(const std::vector<ex::ServoMetrics>& metrics)
{
  double largest = 0.0;
  for (const ex::ServoMetrics& m : metrics)
    largest = std::max(largest, m.overshoot);
  return largest;
}

/// One line per stage on stdout, for the rostest's log: samples, final error, overshoot.
void report(const char* stage, const std::vector<ex::ServoMetrics>& metrics)
{
  std::printf("late_plant_retrain: %s:", stage);
  for (std::size_t i = 0; i < metrics.size(); ++i)
    std::printf(" A%zu %s %zu samples, %.3f mm, overshoot %.3f mm;", i + 1, metrics[i].arrived ? "arrived" : "NOT arrived",
                metrics[i].samples_to_arrive, 1e3 * metrics[i].final_error, 1e3 * metrics[i].overshoot);
  std::printf("\n");
  std::fflush(stdout);
}

TEST(LatePlantRetrain, RecordRetrainReloadGivesAServoThatArrivesOnATwoSampleDelayPlant)
{
  ros::NodeHandle pnh("~");
  const fvs::sim::Scenario scenario = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
  ASSERT_EQ(scenario.timing.command_delay_samples, 2);
  const std::string rules = pnh.param<std::string>("rules_dir", "");
  const std::string bag = pnh.param<std::string>("bag", "");
  const int trials = pnh.param("trials", 3);
  const std::string shipped = rules + "/fmfnn.yaml";
  const fvs::learning::TrajectoryLibraryFile library_file = fvs::learning::loadTrajectoryLibrary(rules + "/trajectories.yaml");
  const std::vector<std::optional<Eigen::Vector3d>> starts =
      fvs::learning::recordedStarts(library_file.provenance, library_file.library.size(), "trajectories.yaml");
  std::string pattern = (fs::temp_directory_path() / "fvs_late_plant_XXXXXX").string();
  ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
  const fs::path dir = pattern;

  fvs::RosServoOptions options;
  options.wall_timeout = 120.0;
  fvs::RosServoRunner runner(ros::NodeHandle(), scenario, options);
  ASSERT_EQ(runner.waitForPipeline(), "");
  // The recorder records before the first trial. rosbag record subscribes, then waits for a valid
  // ROS time, and only then starts writing and spinning: until it spins, each subscription keeps
  // its last 100 messages and drops the older ones. Two kept bags of failed runs began at
  // receipt times 85 s and 177 s with messages stamped 20-30 s earlier, class 0's trials gone.
  // So: its begin_write (record_args --publish, sent when it opens the bag, just before its
  // spinner starts), then its connection on every topic the run publishes.
  bool began = false;
  ros::NodeHandle nh;
  const ros::Subscriber begin_write =
      nh.subscribe<std_msgs::String>("begin_write", 1, [&began](const std_msgs::String::ConstPtr&) { began = true; });
  ASSERT_TRUE(fvs::spinUntil([&began] { return began; }, 60.0)) << "record.launch's recorder never published begin_write";
  ros::WallDuration(0.5).sleep();  // from opening the bag to its spinner: a thread start, no signal
  for (const char* topic : { "/trajectory_samples", "/servo_state", "/camera_motion", "/estimate", "/features" })
    ASSERT_TRUE(fvs::spinUntil([topic] { return connectedInbound("/record_run", topic); }, 60.0))
        << "record.launch's recorder never connected to " << topic;
  std::string message;

  // Record: learning trials of each class from its start L_i, the law told the plant's delay.
  // Each class continues from the tables the trials of the class before it saved.
  ros::param::set("/servo_controller/command_delay_samples", 2);
  ros::param::set("/servo_controller/learn", true);
  std::string current = shipped;
  for (std::size_t c = 0; c < library_file.library.size(); ++c)
  {
    ASSERT_TRUE(starts[c]) << "the shipped library records no start for class " << c;
    const std::string learned = (dir / ("learned_" + std::to_string(c) + ".yaml")).string();
    ros::param::set("/servo_controller/fmfnn_file", current);
    ros::param::set("/servo_controller/learn_class", static_cast<int>(c));
    ros::param::set("/servo_controller/learned_fmfnn_file", learned);
    ASSERT_TRUE(call("/servo_controller/reload_tables", &message)) << message;
    for (int trial = 1; trial <= trials; ++trial)
    {
      const fvs::RosServoRun run = runner.servoFrom(*starts[c]);
      ASSERT_EQ(run.failure, "") << "class " << c << ", trial " << trial;
      ASSERT_FALSE(run.samples.empty());
      EXPECT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Idle) << "class " << c << ", trial " << trial;
    }
    ASSERT_TRUE(call("/servo_controller/save_tables", &message)) << message;
    current = learned;
  }
  const fvs::learning::FmfnnSetFile online = fvs::learning::loadFmfnnSet(current);

  // The recorder closes the bag when it is shut down, as on Ctrl-C.
  ASSERT_EQ(std::system("rosnode kill /record_run > /dev/null 2>&1"), 0);
  for (int i = 0; i < 300 && !(fs::exists(bag) && !fs::exists(bag + ".active")); ++i)
    ros::WallDuration(0.1).sleep();
  ASSERT_TRUE(fs::exists(bag)) << bag << " was not closed";

  // Before: the shipped tables, the law modelling the plant they record (one sample).
  ros::param::del("/servo_controller/command_delay_samples");
  ros::param::set("/servo_controller/learn", false);
  ros::param::set("/servo_controller/fmfnn_file", shipped);
  ASSERT_TRUE(call("/servo_controller/reload_tables", &message)) << message;
  const std::vector<ex::ServoMetrics> before = servoFromTestStarts(runner, scenario);
  report("shipped tables, the law modelling their one-sample plant", before);
  ASSERT_EQ(before.size(), 4u);
  EXPECT_GT(largestOvershoot(before), 2.0 * kTolerance) << "the shipped tables did not overshoot the late plant";

  // Retrain from the bag, open loop: the trials' samples replayed teach what they taught online.
  const std::string retrained = (dir / "retrained.yaml").string();
  const fvs::test_support::CommandResult r =
      fvs::test_support::runCommand(std::string(RETRAIN_TOOL) + " --bag " + bag + " --table " + shipped + " --out " + retrained);
  ASSERT_EQ(r.status, 0) << r.output;
  const fvs::learning::FmfnnSetFile offline = fvs::learning::loadFmfnnSet(retrained);
  ASSERT_EQ(offline.set.size(), online.set.size());
  for (std::size_t c = 0; c < online.set.size(); ++c)
    for (std::size_t j = 0; j < online.set.network(c).size(); ++j)
      EXPECT_NEAR(offline.set.network(c).weights()[j], online.set.network(c).weights()[j], 1e-12)
          << "class " << c << ", rule " << j;
  if (HasFailure())
    ADD_FAILURE() << "what retrain read from " << bag << ":\n" << r.output;

  // Reload: the retrained tables, the law told the plant.
  ros::param::set("/servo_controller/command_delay_samples", 2);
  ros::param::set("/servo_controller/fmfnn_file", retrained);
  ASSERT_TRUE(call("/servo_controller/reload_tables", &message)) << message;
  const std::vector<ex::ServoMetrics> after = servoFromTestStarts(runner, scenario);
  report("retrained tables, the law told the delay", after);
  ASSERT_EQ(after.size(), 4u);
  for (std::size_t i = 0; i < after.size(); ++i)
  {
    EXPECT_TRUE(after[i].arrived) << "A" << i + 1;
    EXPECT_LE(after[i].final_error, kTolerance) << "A" << i + 1;
    EXPECT_LE(after[i].overshoot, kTolerance) << "A" << i + 1;
  }
  fs::remove_all(dir);
  if (HasFailure())
    ADD_FAILURE() << "the recording is kept for a look: " << bag;
  else
    fs::remove(bag);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_late_plant_retrain");
  return RUN_ALL_TESTS();
}
