#include "fuzzy_visual_servo/control/trajectory_sample_recorder.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_visual_servo
{
namespace control
{
TrajectorySampleRecorder::Record TrajectorySampleRecorder::observe(const ServoStatus& status, double time,
                                                                   std::size_t trial)
{
  if (status.phase == ServoPhase::DToT && !in_d_to_t_)
  {
    // D: the delta F3 measured here picks the desired trajectory F3^R(t) of this approach.
    in_d_to_t_ = true;
    time_at_d_ = time;
    const learning::ClassBracket b = library_->bracket(status.delta_f3);
    trajectory_class_ = b.upper_weight >= 0.5 ? b.upper : b.lower;
  }
  else if (status.phase != ServoPhase::DToT && status.phase != ServoPhase::Lost)
    in_d_to_t_ = false;

  Record r;
  if (!in_d_to_t_)
    return r;
  const auto t = std::size_t(std::max(0LL, std::llround((time - time_at_d_) / period_)));
  r.f3_reference = library_->trajectory(trajectory_class_).reference(t);
  if (status.phase == ServoPhase::DToT)
  {
    learning::TrajectorySample s;
    s.trial = trial;
    s.trajectory_class = trajectory_class_;
    s.t = t;
    s.time_since_d = double(t) * period_;
    s.f3 = status.f3;
    s.f3_reference = r.f3_reference;
    s.delta_f3_at_d = status.delta_f3;
    s.commanded_dx3 = status.approach_step;
    r.sample = s;
  }
  return r;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
