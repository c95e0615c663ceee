// Start-up failures reach the user: a nodelet whose ROS object cannot start (a table parameter
// not set, a file that is not there) logs the reason at FATAL, naming the parameter or file, and
// the message is on /rosout; the manager's load service answers false. The same object held by
// a test (not a nodelet) throws the same message.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nodelet/NodeletLoad.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include "fuzzy_visual_servo/ros/ros_servo_controller.h"
#include "fuzzy_visual_servo/ros/spin_until.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
class StartupErrors : public ::testing::Test
{
protected:
  /// One subscription to /rosout for all tests, connected to the manager's publisher before the
  /// first test (/rosout is not latched: a message sent before that is lost).
  static void SetUpTestSuite()
  {
    nh_ = std::make_unique<ros::NodeHandle>();
    rosout_ = nh_->subscribe("/rosout", 1000, &StartupErrors::onLog);
  }
  static void onLog(const rosgraph_msgs::Log::ConstPtr& m) { logs_.push_back(m); }
  static void TearDownTestSuite()
  {
    rosout_.shutdown();
    nh_.reset();
  }

  void SetUp() override
  {
    rules_ = ros::NodeHandle("~").param<std::string>("rules_dir", "");
    ASSERT_TRUE(ros::service::waitForService("manager/load_nodelet", ros::Duration(30.0)));
    // This node's own /rosout publisher and the manager's.
    ASSERT_TRUE(fvs::spinUntil([&] { return rosout_.getNumPublishers() >= 2; }, 20.0, 0.01))
        << rosout_.getNumPublishers() << " publishers on /rosout";
  }

  /// Loads a nodelet of `type` named `name` into the manager; returns the load service's answer.
  bool load(const std::string& name, const std::string& type)
  {
    nodelet::NodeletLoad load;
    load.request.name = name;
    load.request.type = type;
    // The loader passes onInit's exception on to roscpp, which fails the call.
    return ros::service::call("manager/load_nodelet", load) && load.response.success;
  }

  /// The FATAL messages on /rosout that contain every one of `parts`, after waiting a while.
  bool fatalSaying(const std::vector<std::string>& parts)
  {
    return fvs::spinUntil(
        [&] {
          for (const rosgraph_msgs::Log::ConstPtr& m : logs_)
          {
            bool all = m->level == rosgraph_msgs::Log::FATAL;
            for (const std::string& p : parts)
              all = all && m->msg.find(p) != std::string::npos;
            if (all)
              return true;
          }
          return false;
        },
        20.0);
  }

  static std::string allFatal()
  {
    std::string text;
    for (const rosgraph_msgs::Log::ConstPtr& m : logs_)
      if (m->level == rosgraph_msgs::Log::FATAL)
        text += m->name + ": " + m->msg + "\n";
    return text;
  }

  static std::unique_ptr<ros::NodeHandle> nh_;
  static ros::Subscriber rosout_;
  static std::vector<rosgraph_msgs::Log::ConstPtr> logs_;
  std::string rules_;
};

std::unique_ptr<ros::NodeHandle> StartupErrors::nh_;
ros::Subscriber StartupErrors::rosout_;
std::vector<rosgraph_msgs::Log::ConstPtr> StartupErrors::logs_;

TEST_F(StartupErrors, AControllerWithoutItsTableSaysWhichParameterOnRosout)
{
  EXPECT_FALSE(load("controller_without_table", "fuzzy_visual_servo/ServoController"));
  EXPECT_TRUE(fatalSaying({ "cannot start", "/controller_without_table/fmfnn_file", "not set" })) << allFatal();
}

TEST_F(StartupErrors, AControllerWithAMissingFileSaysWhichFileOnRosout)
{
  ros::NodeHandle pnh("controller_missing_file");
  pnh.setParam("fmfnn_file", rules_ + "/fmfnn.yaml");
  pnh.setParam("trajectory_library_file", "/nonexistent/trajectories.yaml");
  pnh.setParam("range_table", rules_ + "/range.yaml");
  EXPECT_FALSE(load("controller_missing_file", "fuzzy_visual_servo/ServoController"));
  EXPECT_TRUE(fatalSaying({ "cannot start", "/nonexistent/trajectories.yaml" })) << allFatal();
}

TEST_F(StartupErrors, ASimulatorWithoutItsScenarioSaysSoOnRosout)
{
  ros::NodeHandle pnh("sim_missing_scenario");
  pnh.setParam("scenario_file", "/nonexistent/scenario.yaml");
  pnh.setParam("urdf_file", "/nonexistent/scara.urdf");
  EXPECT_FALSE(load("sim_missing_scenario", "fuzzy_visual_servo/ScaraSim"));
  EXPECT_TRUE(fatalSaying({ "cannot start", "/nonexistent/scenario.yaml" })) << allFatal();
}

TEST_F(StartupErrors, TheObjectHeldByATestThrowsTheSameMessage)
{
  try
  {
    fvs::RosServoController controller(*nh_, ros::NodeHandle("held_without_table"));
    ADD_FAILURE() << "a controller without fmfnn_file started";
  }
  catch (const std::exception& e)
  {
    EXPECT_NE(std::string(e.what()).find("/held_without_table/fmfnn_file"), std::string::npos) << e.what();
  }
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_startup_errors");
  return RUN_ALL_TESTS();
}
