#ifndef FUZZY_VISUAL_SERVO_SIM_PIPELINE_SYNC_H
#define FUZZY_VISUAL_SERVO_SIM_PIPELINE_SYNC_H

// What running the simulator against a live pipeline takes besides the simulation itself, each
// a small thread-safe piece the ScaraSim node uses and the tests exercise on their own: the
// pause between two control periods, the lockstep of an image with the command answering it,
// and the pacing at a real-time factor. No ROS; stamps are integer nanoseconds.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>

namespace fuzzy_visual_servo
{
namespace sim
{
/// A pause requested by another thread and honoured by the simulation thread between two
/// control periods: pause() returns once the simulation thread is parked, so that everything it
/// published before has been handled.
class PauseGate
{
public:
  explicit PauseGate(bool start_paused = false) : requested_(start_paused) {}

  /// Simulation thread: parks while a pause is requested (until unpause() or shutdown()).
  /// @return whether it parked
  bool holdWhilePaused();
  /// Requests a pause and waits up to timeout [s] of wall time for the simulation thread to park.
  /// @param requested called once the pause is requested, before the wait: e.g. to release a wait
  ///        of the simulation thread that would otherwise hold it from parking
  /// @return whether it parked (true also after shutdown())
  bool pause(double timeout, const std::function<void()>& requested = {});
  void unpause();
  /// Releases every wait for good.
  void shutdown();

private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool requested_;
  bool parked_ = false;
  bool shutdown_ = false;
};

/// An image waits for the command that answers it, i.e. one stamped with the image's stamp or a
/// later one. A reset makes the images waiting obsolete.
class CommandLockstep
{
public:
  enum class Wait
  {
    Answered,  ///< a command with this stamp or a later one came
    Obsolete,  ///< a reset (or shutdown()) came first
    TimedOut,
  };

  /// Waits for the answer to the image stamped image_stamp [ns]: up to timeout [s] of wall time,
  /// and up to connect_timeout [s] until the first answer ever (while a pipeline's connections
  /// are being made an image may be lost and never be answered).
  Wait await(std::int64_t image_stamp, double timeout, double connect_timeout);
  /// A command stamped `stamp` [ns] came (0: a command answering no image).
  void answered(std::int64_t stamp);
  /// The run was reset: waiting images are obsolete.
  void reset();
  /// Releases every wait for good.
  void shutdown();
  bool answeredOnce() const;

private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::int64_t last_answer_ = 0;  ///< the latest stamp a command answered [ns]
  bool answered_once_ = false;
  std::uint64_t resets_ = 0;
  bool shutdown_ = false;
};

/// Holds the simulation thread back to a real-time factor: sim time advances `factor` times as
/// fast as wall time, measured from where the factor last changed, the pacing restarted or the
/// simulation's clock went back (a reset).
class RealTimePacer
{
public:
  /// After a step that reached sim time `sim_time` [s]: sleeps until the wall time that factor
  /// gives for it; factor <= 0 runs as fast as possible.
  void pace(double sim_time, double factor);
  /// The next pace() measures from there (after a pause, when wall time went on alone).
  void restart() { anchored_factor_ = -1.0; }

private:
  std::chrono::steady_clock::time_point wall_start_;
  double sim_start_ = 0.0;
  double anchored_factor_ = -1.0;
  double last_sim_time_ = 0.0;
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_PIPELINE_SYNC_H
