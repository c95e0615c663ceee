// demo.launch ns:=NS (test/ros/demo_namespace.test): the demo runs inside the namespace and says
// so in its summary (every start arrived), and everything of the pipeline is under NS: its
// topics, the simulator's and the controller's services, its nodes; nothing of it at the root.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/ros/spin_until.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool advertised(const std::string& topic)
{
  ros::master::V_TopicInfo topics;
  ros::master::getTopics(topics);
  for (const ros::master::TopicInfo& t : topics)
    if (t.name == topic)
      return true;
  return false;
}

bool hasNode(const std::string& node)
{
  std::vector<std::string> nodes;
  ros::master::getNodes(nodes);
  for (const std::string& n : nodes)
    if (n == node)
      return true;
  return false;
}
}  // namespace

TEST(DemoNamespace, TheDemoArrivesInsideItsNamespaceAndLeavesTheRootEmpty)
{
  ros::NodeHandle pnh("~");
  const std::string ns = pnh.param<std::string>("ns", "");
  const std::string summary_file = pnh.param<std::string>("summary_file", "");
  ASSERT_FALSE(ns.empty());
  ASSERT_FALSE(summary_file.empty());
  // The supervisor writes its summary at the end of its last run.
  ASSERT_TRUE(fvs::spinUntil([&] { return !readFile(summary_file).empty(); }, 200.0))
      << "no summary in " << summary_file;
  const std::string summary = readFile(summary_file);
  std::remove(summary_file.c_str());
  EXPECT_NE(summary.find("all arrived: yes"), std::string::npos) << summary;

  for (const char* topic : { "camera/image_raw", "camera/camera_info", "features", "estimate", "camera_motion",
                             "servo_state", "joint_states", "ground_truth/camera_pose" })
  {
    EXPECT_TRUE(advertised(ns + "/" + topic)) << ns << "/" << topic << " is not advertised";
    EXPECT_FALSE(advertised(std::string("/") + topic)) << "/" << topic << " is at the root";
  }
  for (const char* service : { "scara_sim/reset", "scara_sim/pause_physics", "servo_controller/start",
                               "fuzzy_estimator/reload_tables" })
  {
    EXPECT_TRUE(ros::service::exists(ns + "/" + service, false)) << ns << "/" << service;
    EXPECT_FALSE(ros::service::exists(std::string("/") + service, false)) << "/" << service << " is at the root";
  }
  for (const char* node : { "scara_sim", "feature_extractor", "fuzzy_estimator", "servo_controller", "demo_supervisor" })
  {
    EXPECT_TRUE(hasNode(ns + "/" + node)) << ns << "/" << node;
    EXPECT_FALSE(hasNode(std::string("/") + node)) << "/" << node << " is at the root";
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_demo_namespace");
  return RUN_ALL_TESTS();
}
