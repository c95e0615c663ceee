// sim/pipeline_sync.h: the pause between two control periods, the lockstep of an image with its
// command, and the pacing, each on its own threads.
#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "fuzzy_visual_servo/sim/pipeline_sync.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
using std::chrono::milliseconds;

TEST(PauseGate, APauseReturnsOnceTheSimulationIsParkedAndHoldsItUntilUnpaused)
{
  PauseGate gate;
  std::atomic<int> periods{ 0 };
  std::atomic<bool> running{ true };
  std::thread simulation([&] {
    while (running)
    {
      gate.holdWhilePaused();
      ++periods;
      std::this_thread::sleep_for(milliseconds(1));
    }
  });
  ASSERT_TRUE(gate.pause(10.0));
  const int parked_at = periods;
  std::this_thread::sleep_for(milliseconds(30));
  EXPECT_EQ(periods, parked_at);  // parked: no period runs
  gate.unpause();
  for (int i = 0; i < 5000 && periods == parked_at; ++i)
    std::this_thread::sleep_for(milliseconds(1));
  EXPECT_GT(periods, parked_at);
  running = false;
  gate.shutdown();
  simulation.join();
}

TEST(PauseGate, APauseNobodyHonoursFailsAndShutdownReleasesEveryWait)
{
  PauseGate gate;
  EXPECT_FALSE(gate.pause(0.02));  // no simulation thread parks
  PauseGate started_paused(true);
  std::thread simulation([&] { started_paused.holdWhilePaused(); });
  started_paused.shutdown();
  simulation.join();  // released
  EXPECT_TRUE(started_paused.pause(0.0));
  EXPECT_FALSE(started_paused.holdWhilePaused());
}

// Issue 26, item 3: with a component gone, the image in flight waits for an answer that never
// comes; a pause that releases that wait parks the simulation within its own timeout, where
// one that does not times out (the 60 s wait outlasts the 3 s pause).
TEST(PauseGate, APauseThatReleasesTheLockstepWaitParksASimulationWaitingForAnAnswer)
{
  for (const bool release : { false, true })
  {
    PauseGate gate;
    CommandLockstep lockstep;
    lockstep.answered(1);  // a controller answered once: the long timeout applies
    std::atomic<bool> running{ true };
    std::thread simulation([&] {
      std::int64_t stamp = 2;
      while (running)
      {
        gate.holdWhilePaused();
        lockstep.await(stamp++, 60.0, 60.0);  // never answered
      }
    });
    std::this_thread::sleep_for(milliseconds(20));  // the simulation is in its wait
    const bool parked = release ? gate.pause(3.0, [&] { lockstep.reset(); }) : gate.pause(3.0);
    EXPECT_EQ(parked, release) << (release ? "released" : "not released");
    running = false;
    gate.shutdown();
    lockstep.shutdown();
    simulation.join();
  }
}

TEST(CommandLockstep, AnImageWaitsForTheCommandStampedWithItOrALaterOne)
{
  CommandLockstep lockstep;
  EXPECT_FALSE(lockstep.answeredOnce());
  lockstep.answered(100);
  EXPECT_TRUE(lockstep.answeredOnce());
  EXPECT_EQ(lockstep.await(100, 10.0, 10.0), CommandLockstep::Wait::Answered);
  EXPECT_EQ(lockstep.await(50, 10.0, 10.0), CommandLockstep::Wait::Answered);
  std::thread controller([&] {
    std::this_thread::sleep_for(milliseconds(10));
    lockstep.answered(200);
  });
  EXPECT_EQ(lockstep.await(200, 10.0, 10.0), CommandLockstep::Wait::Answered);
  controller.join();
  EXPECT_EQ(lockstep.await(300, 0.01, 10.0), CommandLockstep::Wait::TimedOut);
}

TEST(CommandLockstep, AResetMakesTheWaitingImageObsoleteAndTheFirstAnswerIsAwaitedBriefly)
{
  CommandLockstep lockstep;
  // Before any answer ever, the connect timeout bounds the wait.
  const auto before = std::chrono::steady_clock::now();
  EXPECT_EQ(lockstep.await(100, 60.0, 0.01), CommandLockstep::Wait::TimedOut);
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(30));
  std::thread reset([&] {
    std::this_thread::sleep_for(milliseconds(10));
    lockstep.reset();
  });
  EXPECT_EQ(lockstep.await(100, 60.0, 60.0), CommandLockstep::Wait::Obsolete);
  reset.join();
  lockstep.shutdown();
  EXPECT_EQ(lockstep.await(100, 60.0, 60.0), CommandLockstep::Wait::Obsolete);
}

TEST(RealTimePacer, SimulationTimeRunsNoFasterThanTheFactorAllows)
{
  RealTimePacer pacer;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i <= 10; ++i)
    pacer.pace(0.004 * i, 2.0);  // 40 ms of sim time at twice real time: at least 20 ms
  EXPECT_GE(std::chrono::steady_clock::now() - start, milliseconds(20));
  // As fast as possible does not sleep at all, and a restart measures from there.
  pacer.pace(100.0, 0.0);
  pacer.restart();
  const auto again = std::chrono::steady_clock::now();
  pacer.pace(1000.0, 1.0);  // anchors here: no sleep for the first step
  EXPECT_LT(std::chrono::steady_clock::now() - again, std::chrono::seconds(30));
}

TEST(RealTimePacer, AResetThatRestartsTheClockIsPacedFromThere)
{
  // At real time, a run reset to sim time 0 after 1 s used to race until its clock caught up.
  RealTimePacer pacer;
  pacer.pace(0.96, 1.0);
  pacer.pace(1.0, 1.0);
  const auto reset = std::chrono::steady_clock::now();
  pacer.pace(0.0, 1.0);
  pacer.pace(0.05, 1.0);
  EXPECT_GE(std::chrono::steady_clock::now() - reset, milliseconds(45));
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
