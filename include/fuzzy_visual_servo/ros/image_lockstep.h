#ifndef FUZZY_VISUAL_SERVO_ROS_IMAGE_LOCKSTEP_H
#define FUZZY_VISUAL_SERVO_ROS_IMAGE_LOCKSTEP_H

#include <atomic>
#include <cstddef>
#include <string>
#include <utility>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/time.h>

#include "fuzzy_visual_servo/sim/command_statistics.h"
#include "fuzzy_visual_servo/sim/pipeline_sync.h"

namespace fuzzy_visual_servo
{
/// The simulator's lockstep in ROS stamps (sim::CommandLockstep): each image published waits for
/// the command that answers it, counted for /diagnostics, a wait that times out after the
/// pipeline answered once logged. Thread-safe but for status(), which the diagnostics' updater
/// alone calls.
class ImageLockstep
{
public:
  /// [s] of wall time an image waits for its answer before any answer ever came
  static constexpr double kConnectTimeout = 0.2;

  explicit ImageLockstep(std::string log_name) : name_(std::move(log_name)) {}

  /// Waits up to `timeout` [s] of wall time for the command answering the image of `stamp`.
  /// @return whether it was answered
  bool await(const ros::Time& stamp, double timeout);
  /// A command answering the image of `stamp` came (zero: one answering no image).
  void answered(const ros::Time& stamp) { lockstep_.answered(static_cast<std::int64_t>(stamp.toNSec())); }
  /// A reset: the images waiting are obsolete.
  void reset() { lockstep_.reset(); }
  /// Releases every wait for good.
  void shutdown() { lockstep_.shutdown(); }

  /// The lockstep's status: images answered and waits timed out so far, with the simulator's
  /// `commands`, and a warning for waits timed out or commands refused since the last status.
  void status(diagnostic_updater::DiagnosticStatusWrapper& status, const sim::CommandStatistics& commands,
              double command_timeout, double real_time_factor);

private:
  std::string name_;
  sim::CommandLockstep lockstep_;
  std::atomic<std::size_t> answered_{ 0 }, timed_out_{ 0 };
  std::size_t reported_timed_out_ = 0, reported_refused_ = 0;  ///< at the last status()
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_IMAGE_LOCKSTEP_H
