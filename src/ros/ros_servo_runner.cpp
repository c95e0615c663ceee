#include "fuzzy_visual_servo/ros/ros_servo_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <geometry_msgs/PoseStamped.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/ResetCamera.h"
#include "fuzzy_visual_servo/control/settled_arrival.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "fuzzy_visual_servo/sim/target_object.h"

namespace fuzzy_visual_servo
{
namespace
{
std::string runnerSeconds(double seconds)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", seconds);
  return text;
}
}  // namespace

RosServoRunner::RosServoRunner(ros::NodeHandle nh, const sim::Scenario& scenario, RosServoOptions options)
  : nh_(std::move(nh)), scenario_(scenario), options_(std::move(options))
{
  // No Nagle delay: the sooner the end of a run is seen, the fewer idle images follow it.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  state_sub_ = nh_.subscribe<ServoState>(
      "servo_state", 1000, [this](const ServoState::ConstPtr& m) { states_.push_back(m); }, ros::VoidConstPtr(), hints);
  truth_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
      "ground_truth/camera_pose", 4000,
      [this](const geometry_msgs::PoseStamped::ConstPtr& m) { truth_[m->header.stamp] = cameraPoseFromMsg(m->pose); },
      ros::VoidConstPtr(), hints);
}

sim::CameraPose RosServoRunner::desiredPose(const sim::Scenario& scenario)
{
  const Eigen::Vector3d to_object = scenario.object.centre - scenario.points.target;
  if (scenario.robot.kind == sim::RobotKind::FreeCamera)
  {
    // Facing the resting square squarely (experiments::ExperimentRig::desiredCameraPose).
    const sim::TargetObject square(scenario.object.side, scenario.object.centre, scenario.object.yaw,
                                   scenario.object.pitch);
    return sim::CameraPose::facing(square.pose(0.0), to_object.norm(), std::atan2(to_object.y(), to_object.x()));
  }
  sim::CameraPose desired;
  desired.position = scenario.points.target;
  desired.yaw = std::atan2(to_object.y(), to_object.x());
  return desired;
}

std::string RosServoRunner::waitForPipeline()
{
  for (const std::string& s : { simulatorService("pause_physics"), simulatorService("unpause_physics"),
                                simulatorService("reset"), options_.controller + "/start" })
    if (!spinUntil([&] { return ros::service::exists(nh_.resolveName(s), false); }, options_.wall_timeout))
      return "service " + nh_.resolveName(s) + " did not appear";
  // A simulator started paused waits for this. Then answers to a few images: the chain from the
  // camera to the controller, and this node's subscriptions, are connected; before that, an
  // image may be lost on the way.
  spinUntil([] { return false; }, options_.start_delay);
  if (!unpause())
    return "unpause_physics failed";
  if (!spinUntil([&] { return states_.size() >= 3 && !truth_.empty(); }, options_.wall_timeout))
    return "no servo_state or ground_truth/camera_pose arrived: is the pipeline running?";
  states_.clear();
  return "";
}

bool RosServoRunner::pause()
{
  std_srvs::Empty call;
  return ros::service::call(nh_.resolveName(simulatorService("pause_physics")), call);
}

bool RosServoRunner::unpause()
{
  std_srvs::Empty call;
  return ros::service::call(nh_.resolveName(simulatorService("unpause_physics")), call);
}

RosServoRun RosServoRunner::servoFrom(const Eigen::Vector3d& start, double yaw)
{
  return servoFrom(sim::CameraPose::heading(start, yaw));
}

RosServoRun RosServoRunner::servoFrom(const sim::CameraPose& start_pose)
{
  const Eigen::Vector3d& start = start_pose.position;
  RosServoRun r;
  // Paused, the simulator publishes nothing, and every image it published has been answered:
  // nothing of before the reset is still on its way to the controller. Started while paused,
  // the trial's first image is the new run's first, as in the headless runner.
  if (!pause())
  {
    r.failure = "pause_physics failed: the simulator did not stop";
    return r;
  }
  ResetCamera reset;
  reset.request.position.x = start.x();
  reset.request.position.y = start.y();
  reset.request.position.z = start.z();
  reset.request.yaw = start_pose.yaw;
  reset.request.pitch = start_pose.pitch;
  reset.request.roll = start_pose.roll;
  std_srvs::Trigger trigger;
  const bool was_reset = ros::service::call(nh_.resolveName(simulatorService("reset")), reset) && reset.response.success;
  const bool started = was_reset && ros::service::call(nh_.resolveName(options_.controller + "/start"), trigger) &&
                       trigger.response.success;
  if (!unpause())
    r.failure = "unpause_physics failed";
  if (!was_reset)
    r.failure = "reset refused: " + reset.response.message;
  else if (!started)
    r.failure = "start refused: " + trigger.response.message;
  if (!r.failure.empty())
    return r;
  // Every image of the new run is stamped after its start_time, every earlier one before it.
  const ros::Time run_start = reset.response.start_time;
  truth_.erase(truth_.begin(), truth_.lower_bound(run_start));

  // Until ARRIVED plus settle_samples, max_samples, or the controller's stop (IDLE: a learning
  // trial ends so).
  std::vector<ServoState::ConstPtr> run;
  control::SettledArrival settled(options_.settle_samples);
  bool stopped = false, stalled = false;
  std::size_t stale_run = 0;  ///< consecutive LOST states of a stale input
  ros::WallTime last_progress = ros::WallTime::now();
  const auto finished = [&] {
    const std::size_t before = run.size();
    for (const ServoState::ConstPtr& m : states_)
      if (m->header.stamp > run_start && run.size() < options_.max_samples && !settled.settled() && !stopped)
      {
        run.push_back(m);
        settled.add(m->phase == ServoState::ARRIVED);
        stopped = m->phase == ServoState::IDLE;
        stale_run = m->phase == ServoState::LOST && m->reason.rfind("stale", 0) == 0 ? stale_run + 1 : 0;
      }
    states_.clear();
    const ros::WallTime now = ros::WallTime::now();
    if (run.size() > before)
      last_progress = now;
    stalled = !run.empty() && (now - last_progress).toSec() > options_.stall_timeout;
    return run.size() >= options_.max_samples || settled.settled() || stopped || stalled ||
           stale_run >= options_.stale_samples;
  };
  const bool complete = spinUntil(finished, options_.wall_timeout);
  // Nothing idle after the run: the robot rests where it ended, and a recording ends with it.
  if (!pause())
    r.failure = "pause_physics failed after the run";
  // Which part went, where the master can tell: a node's services go with it.
  const auto gone = [this](const std::string& service) { return !ros::service::exists(nh_.resolveName(service), false); };
  const auto whatIsGone = [&]() -> std::string {
    if (gone(options_.simulator + "/reset"))
      return "the simulator " + options_.simulator + " is gone: its reset service no longer exists";
    if (gone(options_.controller + "/start"))
      return "the controller " + options_.controller + " is gone: its start service no longer exists";
    return "";
  };
  if (stalled)
  {
    const std::string which = whatIsGone();
    r.failure = "the pipeline stalled: no servo_state for " + runnerSeconds(options_.stall_timeout) +
                " s of wall time after " + std::to_string(run.size()) + " samples of the trial (" +
                (which.empty() ? std::string("is the camera, or a component of the pipeline, still running?") : which) +
                ")";
    r.pipeline_lost = true;
    return r;
  }
  if (stale_run >= options_.stale_samples)
  {
    const std::string which = whatIsGone();
    const std::string& reason = run.back()->reason;
    r.failure = "an input of the ServoController went stale: " + std::to_string(stale_run) +
                " servo_states LOST with '" + reason + "' after " + std::to_string(run.size()) +
                " samples of the trial (" +
                (!which.empty()                                   ? which
                 : reason.find("estimate") != std::string::npos ? std::string("the FuzzyEstimator stopped answering "
                                                                              "the features: is it still running?")
                                                                : std::string("the features stopped coming: is the "
                                                                              "camera, and the FeatureExtractor, still "
                                                                              "running?")) +
                ")";
    r.pipeline_lost = true;
  }
  if (!complete && run.empty())
  {
    r.failure = "no servo_state of the trial within " + std::to_string(options_.wall_timeout) + " s of wall time";
    return r;
  }
  // Ground truth is published before each image, but on its own connection.
  const ros::Time last = run.back()->header.stamp;
  spinUntil([&] { return !truth_.empty() && truth_.rbegin()->first >= last; }, 10.0);
  const sim::CameraPose desired = desiredPose(scenario_);
  for (const ServoState::ConstPtr& m : run)
  {
    const auto truth = truth_.find(m->header.stamp);
    if (truth == truth_.end())
    {
      r.failure = "no ground_truth/camera_pose at t = " + std::to_string(m->header.stamp.toSec()) +
                  " s, the image of sample " + std::to_string(r.samples.size() + 1);
      r.samples.clear();
      return r;
    }
    experiments::ServoSample s;
    s.index = r.samples.size() + 1;
    s.time = (m->header.stamp - run_start).toSec();
    s.features_valid = m->phase != ServoState::LOST;
    s.status = fromMsg(*m);
    s.camera = truth->second;
    s.object_centre = scenario_.object.centre;
    s.desired = desired;
    r.samples.push_back(s);
  }
  return r;
}

}  // namespace fuzzy_visual_servo
