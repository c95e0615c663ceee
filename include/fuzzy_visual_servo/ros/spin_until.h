#ifndef FUZZY_VISUAL_SERVO_ROS_SPIN_UNTIL_H
#define FUZZY_VISUAL_SERVO_ROS_SPIN_UNTIL_H

#include <ros/ros.h>

namespace fuzzy_visual_servo
{
/// Spins the global callback queue (ros::spinOnce) until done() or wall_seconds of wall time
/// have passed, polling every poll_seconds; returns done(). Wall time, because a ros::Duration
/// would run on the simulator's clock, which stands still when the pipeline does.
template <class Done>
bool spinUntil(Done done, double wall_seconds, double poll_seconds = 0.0005)
{
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::ok() && !done() && ros::WallTime::now() < deadline)
  {
    ros::spinOnce();
    ros::WallDuration(poll_seconds).sleep();
  }
  return done();
}

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_SPIN_UNTIL_H
