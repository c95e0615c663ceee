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
  const std::optional<double> previous_area = previous_area_;
  if (status.phase != ServoPhase::Lost)
    previous_area_ = status.f3_equivalent;
  if (status.phase == ServoPhase::DToT && !in_d_to_t_)
  {
    in_d_to_t_ = true;
    // An arrival the images took back resumes the same approach, on its clock since D.
    if (!arrived_)
    {
      // D: the delta F3 identified here picks the desired trajectory F3^R of this approach.
      crossed_ = false;
      const learning::ClassBracket b = library_->bracket(status.delta_f3);
      trajectory_class_ = b.upper_weight >= 0.5 ? b.upper : b.lower;
    }
  }
  else if (status.phase != ServoPhase::DToT && status.phase != ServoPhase::Lost)
    in_d_to_t_ = false;
  if (status.phase != ServoPhase::Lost)
    arrived_ = status.phase == ServoPhase::Arrived;

  Record r;
  if (!in_d_to_t_)
    return r;
  const learning::DesiredTrajectory& trajectory = library_->trajectory(trajectory_class_);
  if (!crossed_)
  {
    if (status.phase != ServoPhase::DToT || !(status.f3_equivalent >= trajectory.f3_at_d))
      return r;
    crossed_ = true;
    time_at_crossing_ = time;
    crossing_offset_ = 0.0;
    if (previous_area && *previous_area < trajectory.f3_at_d && status.f3_equivalent > *previous_area)
      crossing_offset_ = std::min(std::nextafter(1.0, 0.0), (status.f3_equivalent - trajectory.f3_at_d) /
                                                                 (status.f3_equivalent - *previous_area));
  }
  const auto t = std::size_t(std::max(0LL, std::llround((time - time_at_crossing_) / period_)));
  const double since_crossing = static_cast<double>(t) + crossing_offset_;
  r.f3_reference = trajectory.referenceSinceCrossing(since_crossing);
  if (status.phase == ServoPhase::DToT)
  {
    learning::TrajectorySample s;
    s.trial = trial;
    s.trajectory_class = trajectory_class_;
    s.t = t;
    s.time_since_d = since_crossing * period_;
    s.f3 = status.f3_equivalent;
    s.f3_reference = r.f3_reference;
    s.delta_f3_at_d = status.delta_f3;
    s.commanded_dx3 = status.approach_step;
    r.sample = s;
  }
  return r;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
