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
/// trajectory_samples holds), as the networks saw them, so that replaying them through Eq. (11)
/// (learning::retrainOpenLoop) learns from what the networks did: the records begin at the first
/// D->T image whose network-input area (ServoStatus::f3_equivalent) reaches F3^D (before it, off
/// the L path, the step was the approach's speed at D, not the networks'); the class nearest the
/// delta F3 identified at D picks F3^R; t counts visual samples on the clock from there, so that
/// images the controller did not see (the square lost) leave a gap in t, as FmfnnTrainer::replay
/// expects; time_since_d is the time since the area crossed F3^D (interpolated between the two
/// images around it) and f3_reference F3^R at that time, so that a servo that crossed F3^D at
/// another instant between two images than the class's move did is compared with F3^R at the
/// same time since the crossing (DesiredTrajectory::referenceSinceCrossing()).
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
    /// F3^R at the time since the crossing while in D->T (or lost in it) and past it, else 0
    double f3_reference = 0.0;
    std::optional<learning::TrajectorySample> sample;  ///< only on D->T samples past the crossing
  };

  /// One status of the controller, at sim/ROS time `time` [s], in servo trial `trial`.
  Record observe(const ServoStatus& status, double time, std::size_t trial);

  /// Forgets D, e.g. when a new servo starts.
  void reset()
  {
    in_d_to_t_ = false;
    crossed_ = false;
    arrived_ = false;
    previous_area_.reset();
  }

private:
  const learning::TrajectoryLibrary* library_;
  double period_;
  bool in_d_to_t_ = false;
  bool crossed_ = false;
  bool arrived_ = false;  ///< the last phase but Lost was ARRIVED
  double time_at_crossing_ = 0.0;  ///< of the first image past the crossing [s]
  double crossing_offset_ = 0.0;   ///< samples from the crossing to that image, in [0, 1)
  std::optional<double> previous_area_;  ///< network-input area of the last status seen [px^2]
  std::size_t trajectory_class_ = 0;
};

}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_CONTROL_TRAJECTORY_SAMPLE_RECORDER_H
