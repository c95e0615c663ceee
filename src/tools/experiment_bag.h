#ifndef FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_BAG_H
#define FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_BAG_H

// experiment --bag: the runs written with the topics and types record.launch records of the
// ROS pipeline, so that retrain and plot_experiment read headless runs like live ones.
#include <string>
#include <utility>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <tf2_eigen/tf2_eigen.h>

#include "fuzzy_visual_servo/control/trajectory_sample_recorder.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
namespace tools
{
class ExperimentBag
{
public:
  /// @param library the desired trajectories, published once as reference_trajectories and used
  ///        to pick F3^R of runs that do not learn (as the ServoController nodelet does); copied,
  ///        since the recorder keeps a reference to it
  ExperimentBag(const std::string& path, learning::TrajectoryLibraryFile library, const std::string& library_path)
    : bag_(path), library_(std::move(library)), recorder_(library_.library, library_.library.samplePeriod())
  {
    std_msgs::Header header;
    header.stamp = ros::Time(kFirstStamp);
    bag_.write("/reference_trajectories", header.stamp, bag_io::toMsg(library_, library_path, header));
  }

  /// One run (a servo trial). Each run's sim clock restarts at 0, so runs are laid one after the
  /// other in the bag's time, a second apart, and the trial number tells them apart.
  void writeRun(const std::vector<experiments::ServoSample>& samples, std::size_t trial)
  {
    recorder_.reset();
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
      // A learning trial's samples are the trainer's own records (retrain replays them exactly);
      // otherwise the nodelet's bookkeeping makes them.
      const control::TrajectorySampleRecorder::Record record = recorder_.observe(s.status, s.time, trial);
      std::optional<learning::TrajectorySample> sample = s.learning_sample ? s.learning_sample : record.sample;
      if (sample)
      {
        sample->trial = trial;  // the bag's trial count, as servo_state's (the trainer counts per class)
        bag_.write("/trajectory_samples", header.stamp, toMsg(*sample, header));
      }
      const double f3_reference = s.learning_sample ? s.learning_sample->f3_reference : record.f3_reference;
      bag_.write("/servo_state", header.stamp, toMsg(s.status, trial, f3_reference, header));
      bag_.write("/ground_truth/camera_pose", header.stamp, pose(s.camera_optical, header.stamp));
      bag_.write("/ground_truth/object_pose", header.stamp, pose(s.object_pose, header.stamp));
    }
    offset_ = last + 1.0;
  }

  void close() { bag_.close(); }

private:
  static constexpr double kFirstStamp = 1.0;  ///< bag time of the first run's clock zero [s]

  static geometry_msgs::PoseStamped pose(const Eigen::Isometry3d& p, const ros::Time& stamp)
  {
    geometry_msgs::PoseStamped msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = "world";
    msg.pose = tf2::toMsg(p);
    return msg;
  }

  bag_io::BagWriter bag_;
  const learning::TrajectoryLibraryFile library_;
  control::TrajectorySampleRecorder recorder_;
  double offset_ = kFirstStamp;
};

}  // namespace tools
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_BAG_H
