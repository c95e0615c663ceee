#include "fuzzy_visual_servo/ros/experiment_bag.h"

#include <optional>

#include <geometry_msgs/PoseStamped.h>
#include <tf2_eigen/tf2_eigen.h>

#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/rig_description.h"

namespace fuzzy_visual_servo
{
namespace bag_io
{
namespace
{
constexpr double kFirstStamp = 1.0;  ///< bag time of the first run's clock zero [s]

geometry_msgs::PoseStamped poseMsg(const Eigen::Isometry3d& p, const ros::Time& stamp)
{
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "world";
  msg.pose = tf2::toMsg(p);
  return msg;
}
}  // namespace

ExperimentBag::ExperimentBag(const std::string& path, const learning::TrajectoryLibraryFile& library,
                             const std::string& library_path, const sim::Scenario& scenario, bool replace)
  : bag_(path, replace), offset_(kFirstStamp)
{
  std_msgs::Header header;
  header.stamp = ros::Time(kFirstStamp);
  bag_.write("/reference_trajectories", header.stamp, toMsg(library, library_path, header));
  bag_.write("/rig_description", header.stamp, rigDescription(scenario, header));
}

void ExperimentBag::writeRun(const std::vector<experiments::ServoSample>& samples, std::size_t trial)
{
  double last = offset_;
  for (const experiments::ServoSample& s : samples)
  {
    std_msgs::Header header;
    header.stamp = ros::Time(offset_ + s.time);
    header.frame_id = "camera_optical_frame";
    last = offset_ + s.time;
    bag_.write("/features", header.stamp, toMsg(s.features, header));
    bag_.write("/estimate", header.stamp, toMsg(s.estimate, header));
    bag_.write("/camera_motion", header.stamp, toMsg(s.command, header));
    if (std::optional<learning::TrajectorySample> sample = s.trajectory_sample)
    {
      sample->trial = trial;  // the bag's count, as servo_state's
      bag_.write("/trajectory_samples", header.stamp, toMsg(*sample, header));
    }
    bag_.write("/servo_state", header.stamp, toMsg(s.status, trial, s.f3_reference.value_or(0.0), header));
    bag_.write("/ground_truth/camera_pose", header.stamp, poseMsg(s.camera_optical, header.stamp));
    bag_.write("/ground_truth/object_pose", header.stamp, poseMsg(s.object_pose, header.stamp));
  }
  offset_ = last + 1.0;
}

}  // namespace bag_io
}  // namespace fuzzy_visual_servo
