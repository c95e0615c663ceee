// RosScaraSim's services: reset, linear_move, set_object_motion (on the node's queues) and
// pause_physics (on a queue of its own, see the constructor). Each answers a refusal in its
// response's message, never by failing the call.
#include "fuzzy_visual_servo/ros/ros_scara_sim.h"

#include <tf2_eigen/tf2_eigen.h>

namespace fuzzy_visual_servo
{
bool RosScaraSim::pausePhysics()
{
  const double timeout = command_timeout_ + 1.0;
  // A paused simulation waits for no answer: the image in flight stops waiting for its command
  // (which is still executed when it comes), so that a pause does not wait out the lockstep's
  // timeout when the pipeline no longer answers (a component gone).
  const bool stopped = pause_.pause(timeout, [this] { lockstep_.reset(); });
  if (!stopped)
    ROS_ERROR_NAMED(name_, "pause_physics: the simulation did not stop within %.1f s", timeout);
  return stopped;
}

bool RosScaraSim::resetCb(ResetCamera::Request& req, ResetCamera::Response& res)
{
  std::lock_guard<std::mutex> lock(sim_mutex_);
  try
  {
    sim::CameraPose start;
    start.position = Eigen::Vector3d(req.position.x, req.position.y, req.position.z);
    start.yaw = req.yaw;
    start.pitch = req.pitch;
    start.roll = req.roll;
    res.start_time = stampAt(live_->reset(start));
  }
  catch (const std::exception& e)
  {
    res.message = e.what();
    return true;
  }
  // The simulation's clock restarted at zero, the ROS clock goes on (sim::LiveSimulation).
  res.success = true;
  lockstep_.reset();
  return true;
}

bool RosScaraSim::moveCb(LinearMove::Request& req, LinearMove::Response& res)
{
  try
  {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    const Eigen::Vector3d target(req.target.x, req.target.y, req.target.z);
    const sim::LinearMoveInfo info =
        req.change_yaw ? sim().startLinearMove(target, req.yaw) : sim().startLinearMove(target);
    res.success = true;
    res.start_time = rosTime(info.start_time);
    res.acceleration_end_time = rosTime(info.acceleration_end_time);
    res.deceleration_start_time = rosTime(info.deceleration_start_time);
    res.a = tf2::toMsg(info.a);
    res.d = tf2::toMsg(info.d);
  }
  catch (const std::exception& e)
  {
    res.message = e.what();
  }
  return true;
}

bool RosScaraSim::objectCb(SetObjectMotion::Request& req, SetObjectMotion::Response& res)
{
  try
  {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    const Eigen::Vector3d start(req.start.x, req.start.y, req.start.z), end(req.end.x, req.end.y, req.end.z);
    sim().setObjectOrientation(req.yaw, req.pitch);
    if (req.speed > 0.0)
      sim().setObjectMotion(start, end, req.speed);
    else
      sim().setObjectCentre(start);
    res.success = true;
  }
  catch (const std::exception& e)
  {
    res.message = e.what();
  }
  return true;
}

}  // namespace fuzzy_visual_servo
