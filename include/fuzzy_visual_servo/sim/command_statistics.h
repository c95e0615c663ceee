#ifndef FUZZY_VISUAL_SERVO_SIM_COMMAND_STATISTICS_H
#define FUZZY_VISUAL_SERVO_SIM_COMMAND_STATISTICS_H

#include <cstddef>

#include "fuzzy_visual_servo/common/camera_increment.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// What happened to the commands given to the simulator since its last reset.
struct CommandStatistics
{
  std::size_t applied = 0;             ///< increments executed (possibly saturated)
  std::size_t rejected_non_finite = 0; ///< NaN/inf commands refused; the robot was held still
  std::size_t saturated = 0;           ///< increments clipped to the per-sample limits
  std::size_t unactuated = 0;          ///< increments with a non-zero pitch δX4 or roll δX6
  std::size_t workspace_limited = 0;   ///< control ticks at which the goal was cut at the reach or joint limits
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_COMMAND_STATISTICS_H
