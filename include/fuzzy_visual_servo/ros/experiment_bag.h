#ifndef FUZZY_VISUAL_SERVO_ROS_EXPERIMENT_BAG_H
#define FUZZY_VISUAL_SERVO_ROS_EXPERIMENT_BAG_H

#include <cstddef>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fuzzy_visual_servo
{
namespace bag_io
{
/// Headless runs (experiments::ServoRunner) written with the topics and types record.launch
/// records of the ROS pipeline, so that retrain and plot_experiment read them like live ones:
/// features, estimate, camera_motion, servo_state, trajectory_samples, ground_truth/camera_pose
/// and ground_truth/object_pose at each image, and the latched reference_trajectories and
/// rig_description (the scenario's robot, square and camera) once. The
/// samples carry what control::ServoSession made of each image, as the ServoController nodelet
/// publishes it.
class ExperimentBag
{
public:
  /// @param library the desired trajectories the runs used, published once as reference_trajectories
  /// @param library_path the file it was read from (the message's source)
  /// @param scenario what the runs were simulated on, published once as rig_description
  /// @param replace replace an existing regular file at path (BagWriter)
  /// @throws std::runtime_error naming the file when it cannot be created
  ExperimentBag(const std::string& path, const learning::TrajectoryLibraryFile& library,
                const std::string& library_path, const sim::Scenario& scenario, bool replace = false);

  /// One run as trial `trial` of the bag. Each run's sim clock restarts at 0, so runs are laid one
  /// after the other in the bag's time, a second apart; the trial number tells them apart.
  void writeRun(const std::vector<experiments::ServoSample>& samples, std::size_t trial);

  /// Writes the index and renames the bag to its path (BagWriter::close()).
  void close() { bag_.close(); }

private:
  BagWriter bag_;
  double offset_;  ///< bag time of the next run's clock zero [s]
};

}  // namespace bag_io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_EXPERIMENT_BAG_H
