#include "fuzzy_visual_servo/ros/image_lockstep.h"

#include <ros/console.h>

namespace fuzzy_visual_servo
{
bool ImageLockstep::await(const ros::Time& stamp, double timeout)
{
  const bool answered_before = lockstep_.answeredOnce();
  const sim::CommandLockstep::Wait wait =
      lockstep_.await(static_cast<std::int64_t>(stamp.toNSec()), timeout, kConnectTimeout);
  if (wait == sim::CommandLockstep::Wait::Answered)
    ++answered_;
  if (wait == sim::CommandLockstep::Wait::TimedOut && answered_before)
  {
    ++timed_out_;
    ROS_WARN_THROTTLE_NAMED(5.0, name_, "no camera_motion answered the image of t = %.3f s within %.2f s",
                            stamp.toSec(), timeout);
  }
  return wait == sim::CommandLockstep::Wait::Answered;
}

void ImageLockstep::status(diagnostic_updater::DiagnosticStatusWrapper& status, const sim::CommandStatistics& commands,
                           double command_timeout, double real_time_factor)
{
  const std::size_t timed_out = timed_out_;
  status.add("images answered", answered_.load());
  status.add("waits timed out", timed_out);
  status.add("commands refused (NaN/inf)", commands.rejected_non_finite);
  status.add("command timeout [s]", command_timeout);
  status.add("real time factor", real_time_factor);
  if (timed_out > reported_timed_out_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   std::to_string(timed_out - reported_timed_out_) + " image(s) not answered within the command timeout");
  else if (commands.rejected_non_finite > reported_refused_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   std::to_string(commands.rejected_non_finite - reported_refused_) + " command(s) with NaN/inf refused");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "no image waited out the command timeout");
  reported_timed_out_ = timed_out;
  reported_refused_ = commands.rejected_non_finite;
}

}  // namespace fuzzy_visual_servo
