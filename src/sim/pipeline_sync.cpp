#include "fuzzy_visual_servo/sim/pipeline_sync.h"

#include <algorithm>
#include <thread>

namespace fuzzy_visual_servo
{
namespace sim
{
bool PauseGate::holdWhilePaused()
{
  std::unique_lock<std::mutex> lock(mutex_);
  if (!requested_ || shutdown_)
    return false;
  parked_ = true;
  cv_.notify_all();
  cv_.wait(lock, [&] { return !requested_ || shutdown_; });
  parked_ = false;
  return true;
}

bool PauseGate::pause(double timeout, const std::function<void()>& requested)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_ = true;
  }
  if (requested)
    requested();
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout), [&] { return parked_ || shutdown_; });
}

void PauseGate::unpause()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_ = false;
  }
  cv_.notify_all();
}

void PauseGate::shutdown()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
  }
  cv_.notify_all();
}

CommandLockstep::Wait CommandLockstep::await(std::int64_t image_stamp, double timeout, double connect_timeout)
{
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t resets = resets_;
  const double limit = answered_once_ ? timeout : std::min(timeout, connect_timeout);
  const bool done = cv_.wait_for(lock, std::chrono::duration<double>(limit), [&] {
    return shutdown_ || resets_ != resets || last_answer_ >= image_stamp;
  });
  if (!done)
    return Wait::TimedOut;
  return last_answer_ >= image_stamp && !shutdown_ && resets_ == resets ? Wait::Answered : Wait::Obsolete;
}

void CommandLockstep::answered(std::int64_t stamp)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_answer_ = std::max(last_answer_, stamp);
    answered_once_ = true;
  }
  cv_.notify_all();
}

void CommandLockstep::reset()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++resets_;
  }
  cv_.notify_all();
}

void CommandLockstep::shutdown()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
  }
  cv_.notify_all();
}

bool CommandLockstep::answeredOnce() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return answered_once_;
}

void RealTimePacer::pace(double sim_time, double factor)
{
  if (!(factor > 0.0))
  {
    anchored_factor_ = -1.0;
    return;
  }
  // Re-anchor whenever the factor changes, so that it applies from now on, and when the
  // simulation's clock went back (a reset restarts it at 0; measured from the old anchor, the
  // new run would race until it caught up with the old one).
  if (anchored_factor_ != factor || sim_time < last_sim_time_)
  {
    wall_start_ = std::chrono::steady_clock::now();
    sim_start_ = sim_time;
    anchored_factor_ = factor;
  }
  last_sim_time_ = sim_time;
  std::this_thread::sleep_until(wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>((sim_time - sim_start_) / factor)));
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
