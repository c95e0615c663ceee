#include "fuzzy_visual_servo/ros/sim_state_publisher.h"

#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>

#include "fuzzy_visual_servo/ros/rig_description.h"

namespace fuzzy_visual_servo
{
namespace
{
void publishWorldPose(ros::Publisher& pub, const Eigen::Isometry3d& pose, const ros::Time& stamp)
{
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "world";
  msg.pose = tf2::toMsg(pose);
  pub.publish(msg);
}
}  // namespace

SimStatePublisher::SimStatePublisher(ros::NodeHandle& nh, const sim::ScaraSimulator& sim) : sim_(sim)
{
  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  joint_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  camera_truth_pub_ = nh.advertise<geometry_msgs::PoseStamped>("ground_truth/camera_pose", 1000);
  object_truth_pub_ = nh.advertise<geometry_msgs::PoseStamped>("ground_truth/object_pose", 1000);
  rig_pub_ = nh.advertise<RigDescription>("rig_description", 1, true);
  rig_pub_.publish(rigDescription(sim_.scenario(), std_msgs::Header()));

  geometry_msgs::TransformStamped base;
  base.header.frame_id = "world";
  base.child_frame_id = "base_link";
  base.transform.rotation.w = 1.0;
  if (sim_.robotKind() == sim::RobotKind::Scara)
  {
    static_tf_.sendTransform(base);
    return;
  }
  // The free camera's optical frame on its body, as the URDF's camera_optical_joint puts it.
  geometry_msgs::TransformStamped optical =
      tf2::eigenToTransform(Eigen::Isometry3d(sim_.cameraLinkPose().inverse() * sim_.cameraOpticalPose()));
  optical.transform.translation.x = optical.transform.translation.y = optical.transform.translation.z = 0.0;
  optical.header.frame_id = "camera_link";
  optical.child_frame_id = "camera_optical_frame";
  static_tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{ base, optical });
}

void SimStatePublisher::publish(const ros::Time& stamp)
{
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub_.publish(clock);

  if (sim_.robotKind() == sim::RobotKind::Scara)
  {
    sensor_msgs::JointState joints;
    joints.header.stamp = stamp;
    joints.name = sim_.jointNames();
    const sim::JointVector q = sim_.jointPositions(), qd = sim_.jointVelocities();
    joints.position.assign(q.data(), q.data() + q.size());
    joints.velocity.assign(qd.data(), qd.data() + qd.size());
    joint_pub_.publish(joints);
  }
  else
  {
    // No joints, no robot_state_publisher: the camera body's frame comes from here.
    geometry_msgs::TransformStamped camera = tf2::eigenToTransform(sim_.cameraLinkPose());
    camera.header.stamp = stamp;
    camera.header.frame_id = "world";
    camera.child_frame_id = "camera_link";
    tf_.sendTransform(camera);
  }

  geometry_msgs::TransformStamped object = tf2::eigenToTransform(sim_.objectPose());
  object.header.stamp = stamp;
  object.header.frame_id = "world";
  object.child_frame_id = "object";
  tf_.sendTransform(object);
  publishWorldPose(object_truth_pub_, sim_.objectPose(), stamp);
  publishWorldPose(camera_truth_pub_, sim_.cameraOpticalPose(), stamp);
}

}  // namespace fuzzy_visual_servo
