#ifndef FUZZY_VISUAL_SERVO_CONTROL_SETTLED_ARRIVAL_H
#define FUZZY_VISUAL_SERVO_CONTROL_SETTLED_ARRIVAL_H

#include <cstddef>

namespace fuzzy_visual_servo
{
namespace control
{

/// The rule that ends a servo run on arrival, in the experiments as in ROS: the servo reported
/// ARRIVED and kept it for `settle_samples` more images in a row, while the robot's lag runs
/// out. An arrival the images take back (ServoController leaves ARRIVED for D->T) starts the
/// count again, so a run never ends on an arrival it has left.
class SettledArrival
{
public:
  explicit SettledArrival(std::size_t settle_samples) : settle_samples_(settle_samples) {}
  /// Counts one image's phase; true once the run has settled.
  bool add(bool arrived)
  {
    in_a_row_ = arrived ? in_a_row_ + 1 : 0;
    return settled();
  }
  bool settled() const { return in_a_row_ > settle_samples_; }

private:
  std::size_t settle_samples_;
  std::size_t in_a_row_ = 0;
};

}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_CONTROL_SETTLED_ARRIVAL_H
