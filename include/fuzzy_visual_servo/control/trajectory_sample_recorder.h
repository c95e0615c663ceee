#ifndef FUZZY_VISUAL_SERVO_CONTROL_TRAJECTORY_SAMPLE_RECORDER_H
#define FUZZY_VISUAL_SERVO_CONTROL_TRAJECTORY_SAMPLE_RECORDER_H

#include <optional>

#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace control
{
/// Turns a servo's statuses into the D->T feature-trajectory records of §3 (what a bag of
/// trajectory_samples holds): at D the class nearest the measured delta F3 picks F3^R(t), and t
/// counts visual samples on the clock since D, so that images the controller did not see (the
/// square lost) leave a gap in t, as FmfnnTrainer::replay expects.
class TrajectorySampleRecorder
{
public:
  /// @param library the desired trajectories, kept by reference: it must outlive the recorder
  /// @param sample_period visual sampling period [s]
  TrajectorySampleRecorder(const learning::TrajectoryLibrary& library, double sample_period)
    : library_(&library), period_(sample_period)
  {
  }

  struct Record
  {
    double f3_reference = 0.0;                         ///< F3^R(t) while in D->T (or lost in it), else 0
    std::optional<learning::TrajectorySample> sample;  ///< only on D->T samples
  };

  /// One status of the controller, at sim/ROS time `time` [s], in servo trial `trial`.
  Record observe(const ServoStatus& status, double time, std::size_t trial);

  /// Forgets D, e.g. when a new servo starts.
  void reset() { in_d_to_t_ = false; }

private:
  const learning::TrajectoryLibrary* library_;
  double period_;
  bool in_d_to_t_ = false;
  double time_at_d_ = 0.0;
  std::size_t trajectory_class_ = 0;
};

}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_CONTROL_TRAJECTORY_SAMPLE_RECORDER_H
