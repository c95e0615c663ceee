#include "fuzzy_visual_servo/ros/ros_scara_sim.h"

#include <chrono>
#include <utility>

#include <cv_bridge/cv_bridge.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Empty.h>

#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/parameters.h"

namespace fuzzy_visual_servo
{
RosScaraSim::RosScaraSim(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(std::move(nh))
  , pnh_(std::move(pnh))
  , name_(pnh_.getNamespace())
  // Started paused, the simulation waits for unpause_physics before its first step (set before
  // the service is offered, so that an early unpause is not undone).
  , pause_(pnh_.param("start_paused", false))
{
  const std::string scenario_file = ros_parameters::requiredPath(pnh_, "scenario_file");
  const std::string urdf_file = ros_parameters::requiredPath(pnh_, "urdf_file");
  live_ = std::make_unique<sim::LiveSimulation>(sim::loadScenario(scenario_file), urdf_file);
  camera_info_ = cameraInfoFromIntrinsics(sim().intrinsics(), sim().lens());
  camera_info_.header.frame_id = "camera_optical_frame";

  images_out_ = &diagnostics_.addRate("images out");
  commands_in_ = &diagnostics_.addRate("commands in");
  diagnostics_.addStatus("lockstep", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { lockstepStatus(s); });

  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  camera_pub_ = it_->advertiseCamera("camera/image_raw", 2);
  state_ = std::make_unique<SimStatePublisher>(nh_, sim());
  latency_pub_ = pnh_.advertise<std_msgs::Float64>("image_to_motion_latency", 1000);
  // The robot driver's command, CameraMotion increments or a TwistStamped (~command_interface).
  commands_ = std::make_unique<CommandInput>(
      nh_, pnh_, sim().scenario().timing.visual_period, camera_info_.header.frame_id,
      [this](const CameraIncrement& increment, const std_msgs::Header& header) { command(increment, header); });
  // The services under the simulator's own name (scara_sim/reset, ...), as Gazebo's are under
  // /gazebo: a robot beside it, or two simulators in namespaces, keep theirs apart.
  reset_srv_ = pnh_.advertiseService<ResetCamera::Request, ResetCamera::Response>(
      "reset", [this](ResetCamera::Request& req, ResetCamera::Response& res) { return resetCb(req, res); });
  move_srv_ = pnh_.advertiseService<LinearMove::Request, LinearMove::Response>(
      "linear_move", [this](LinearMove::Request& req, LinearMove::Response& res) { return moveCb(req, res); });
  object_srv_ = pnh_.advertiseService<SetObjectMotion::Request, SetObjectMotion::Response>(
      "set_object_motion",
      [this](SetObjectMotion::Request& req, SetObjectMotion::Response& res) { return objectCb(req, res); });
  // On a queue and thread of their own: a pause waits for the simulation to stop, which may wait
  // for a camera_motion, whose callback the manager may have queued on the very worker thread a
  // pause on the node's queues would block.
  ros::NodeHandle pause_nh(pnh_);
  pause_nh.setCallbackQueue(&pause_queue_);
  pause_srv_ = pause_nh.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
      "pause_physics", [this](std_srvs::Empty::Request&, std_srvs::Empty::Response&) { return pausePhysics(); });
  unpause_srv_ = pause_nh.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
      "unpause_physics", [this](std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
        pause_.unpause();
        return true;
      });
  pause_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &pause_queue_);
  pause_spinner_->start();
  reconfigure_ = std::make_unique<ReconfigureServer<ScaraSimConfig>>(
      pnh_, [this](ScaraSimConfig& c, uint32_t) { in_effect_(c, [this](const ScaraSimConfig& x) { configure(x); }); });

  running_ = true;
  thread_ = std::thread([this] { run(); });
}

RosScaraSim::~RosScaraSim()
{
  running_ = false;
  lockstep_.shutdown();
  pause_.shutdown();
  if (pause_spinner_)
    pause_spinner_->stop();
  if (thread_.joinable())
    thread_.join();
}

ros::Time RosScaraSim::stampAt(std::int64_t clock)
{
  ros::Time stamp;
  stamp.fromNSec(static_cast<std::uint64_t>(clock));
  return stamp;
}

ros::Time RosScaraSim::rosTime(double t) const
{
  return stampAt(live_->clockAt(t));
}

void RosScaraSim::configure(const ScaraSimConfig& c)
{
  std::lock_guard<std::mutex> lock(sim_mutex_);
  sim::FaultSettings faults;
  faults.drop_probability = c.drop_probability;
  faults.delay_samples = c.delay_samples;
  faults.jitter_ms = c.jitter_ms;
  faults.repeat_probability = c.repeat_probability;
  faults.occlusion_start = c.occlusion_start;
  faults.occlusion_samples = c.occlusion_samples;
  faults.exposure_start = c.exposure_start;
  faults.exposure_ev = c.exposure_ev;
  faults.seed = static_cast<std::uint64_t>(c.fault_seed);
  live_->faults().setSettings(faults);  // first: it refuses (throws) before anything has changed
  sim::RenderSettings render = sim().renderer().settings();
  render.noise_sigma = c.noise_sigma;
  render.blur_sigma = c.blur_sigma;
  sim().renderer().setSettings(render);
  if (faults.any())
    ROS_WARN_NAMED(name_,
                   "camera faults on: drop %.2f, delay %d, jitter %.1f ms, repeat %.2f, occlusion %d from image %d, "
                   "exposure %+.2f EV from image %d",
                   faults.drop_probability, faults.delay_samples, faults.jitter_ms, faults.repeat_probability,
                   faults.occlusion_samples, faults.occlusion_start, faults.exposure_ev, faults.exposure_start);
  real_time_factor_ = c.real_time_factor;
  command_timeout_ = c.command_timeout;
}

void RosScaraSim::run()
{
  while (running_ && ros::ok())
  {
    if (pause_.holdWhilePaused())
      live_->restartPacing();  // the pacing starts afresh after a pause
    sim::LiveSimulation::Step step;
    std::optional<sim::VisualSample> image;
    ros::Time image_stamp;
    {
      std::lock_guard<std::mutex> lock(sim_mutex_);
      step = live_->step();
      state_->publish(stampAt(step.clock));
      if (step.image && step.image->delivered)
      {
        // The camera faults decided what, if anything, is published for this exposure.
        image = std::move(step.image->delivered);
        image_stamp = rosTime(image->time);
      }
    }
    if (image)
    {
      const auto published = std::chrono::steady_clock::now();
      publishImage(image->image, image_stamp);
      if (awaitCommand(image_stamp) && latency_pub_.getNumSubscribers() > 0)
      {
        std_msgs::Float64 latency;
        latency.data = std::chrono::duration<double>(std::chrono::steady_clock::now() - published).count();
        latency_pub_.publish(latency);
      }
    }
    live_->pace(step, real_time_factor_);
  }
}

void RosScaraSim::publishImage(const cv::Mat& image, const ros::Time& stamp)
{
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = "camera_optical_frame";
  sensor_msgs::CameraInfo info = camera_info_;
  info.header = header;
  camera_pub_.publish(*cv_bridge::CvImage(header, "mono8", image).toImageMsg(), info);
  images_out_->tick();
}

bool RosScaraSim::awaitCommand(const ros::Time& image_stamp)
{
  // Lockstep only with a connected controller.
  if (commands_->publishers() == 0 || command_timeout_ <= 0.0)
    return false;
  return lockstep_.await(image_stamp, command_timeout_);
}

void RosScaraSim::lockstepStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  sim::CommandStatistics stats;
  {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    stats = sim().commandStatistics();
  }
  lockstep_.status(status, stats, command_timeout_, real_time_factor_);
}

void RosScaraSim::command(const CameraIncrement& increment, const std_msgs::Header& header)
{
  commands_in_->tick();
  bool accepted;
  sim::CommandStatistics stats;
  {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    // The answer to an image of before the last reset belongs to a run that is over (a zero
    // stamp, a motion not answering an image, is executed).
    if (!header.stamp.isZero() && header.stamp < stampAt(live_->epoch()))
    {
      ROS_DEBUG_NAMED(name_, "command of t = %.3f s answers an image of before the reset, ignored",
                      header.stamp.toSec());
      return;
    }
    accepted = sim().command(increment);
    stats = sim().commandStatistics();
  }
  if (!accepted)
    ROS_WARN_THROTTLE_NAMED(2.0, name_, "a command with NaN/inf refused, robot held still (%zu so far)",
                            stats.rejected_non_finite);
  if (stats.unactuated > 0)
    ROS_WARN_ONCE_NAMED(name_, "camera_motion rotation about camera x (pitch) and z (roll) cannot be executed by the "
                               "SCARA and is ignored; only translations and the rotation about y are actuable");
  lockstep_.answered(header.stamp);
}

}  // namespace fuzzy_visual_servo
