#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseStamped.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "fuzzy_visual_servo/CameraMotion.h"
#include "fuzzy_visual_servo/LinearMove.h"
#include "fuzzy_visual_servo/ResetCamera.h"
#include "fuzzy_visual_servo/ScaraSimConfig.h"
#include "fuzzy_visual_servo/SetObjectMotion.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/sim/scara_simulator.h"

namespace fuzzy_visual_servo
{
/// The Bullet-simulated SCARA and its camera on ROS: drives /clock (use with /use_sim_time),
/// publishes joint_states, TF world -> base_link and world -> object, camera images at the visual
/// rate and ground truth; executes camera_motion. While a controller publishes camera_motion, each
/// image waits (up to command_timeout of wall time) for the motion answering it, so a run is as
/// deterministic as the headless simulator however fast the machine is; pause_physics, reset, the
/// controller's start, unpause_physics begin a run exactly as the headless runner does. The
/// simulation restarts its clock at every reset; the ROS clock it drives does not: each reset
/// starts the new run on a whole second at least a second after the last stamp published, so
/// that /clock, TF and a recorded bag only ever go forward.
class ScaraSimNodelet : public nodelet::Nodelet
{
public:
  ~ScaraSimNodelet() override
  {
    running_ = false;
    command_cv_.notify_all();
    pause_cv_.notify_all();
    if (pause_spinner_)
      pause_spinner_->stop();
    if (thread_.joinable())
      thread_.join();
  }

private:
  void onInit() override
  {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string scenario_file = requiredParam("scenario_file"), urdf_file = requiredParam("urdf_file");
    sim_ = std::make_unique<sim::ScaraSimulator>(sim::loadScenario(scenario_file), urdf_file);
    camera_info_ = cameraInfoFromIntrinsics(sim_->intrinsics());
    camera_info_.header.frame_id = "camera_optical_frame";

    // Started paused, the simulation waits for unpause_physics before its first step (set before
    // the service is offered, so that an early unpause is not undone).
    pause_requested_ = pnh.param("start_paused", false);

    it_ = std::make_unique<image_transport::ImageTransport>(nh);
    camera_pub_ = it_->advertiseCamera("camera/image_raw", 2);
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    joint_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
    // Deep queues: a recorder or a slow subscriber must not miss the truth of an image.
    camera_truth_pub_ = nh.advertise<geometry_msgs::PoseStamped>("ground_truth/camera_pose", 100);
    object_truth_pub_ = nh.advertise<geometry_msgs::PoseStamped>("ground_truth/object_pose", 100);
    motion_sub_ = nh.subscribe<CameraMotion>("camera_motion", 10,
                                             [this](const CameraMotion::ConstPtr& m) { motionCb(*m); });
    reset_srv_ = nh.advertiseService<ResetCamera::Request, ResetCamera::Response>(
        "reset", [this](ResetCamera::Request& req, ResetCamera::Response& res) { return resetCb(req, res); });
    move_srv_ = nh.advertiseService<LinearMove::Request, LinearMove::Response>(
        "linear_move", [this](LinearMove::Request& req, LinearMove::Response& res) { return moveCb(req, res); });
    object_srv_ = nh.advertiseService<SetObjectMotion::Request, SetObjectMotion::Response>(
        "set_object_motion",
        [this](SetObjectMotion::Request& req, SetObjectMotion::Response& res) { return objectCb(req, res); });
    // On a queue and thread of their own: a pause waits for the simulation to stop, which may
    // wait for a camera_motion, whose callback the manager may have queued on the very worker
    // thread a pause on the nodelet's queues would block.
    ros::NodeHandle pause_nh(nh);
    pause_nh.setCallbackQueue(&pause_queue_);
    pause_srv_ = pause_nh.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
        "pause_physics", [this](std_srvs::Empty::Request&, std_srvs::Empty::Response&) { return pausePhysics(); });
    unpause_srv_ = pause_nh.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
        "unpause_physics", [this](std_srvs::Empty::Request&, std_srvs::Empty::Response&) { return unpausePhysics(); });
    pause_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &pause_queue_);
    pause_spinner_->start();
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<ScaraSimConfig>>(pnh);
    reconfigure_->setCallback([this](ScaraSimConfig& c, uint32_t) { configure(c); });

    geometry_msgs::TransformStamped base;
    base.header.frame_id = "world";
    base.child_frame_id = "base_link";
    base.transform.rotation.w = 1.0;
    static_tf_.sendTransform(base);

    running_ = true;
    thread_ = std::thread([this] { run(); });
  }

  std::string requiredParam(const std::string& name) const
  {
    std::string value;
    if (!getPrivateNodeHandle().getParam(name, value))
      throw std::runtime_error(getPrivateNodeHandle().resolveName(name) + ": parameter not set");
    return value;
  }

  void configure(const ScaraSimConfig& c)
  {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    sim::RenderSettings render = sim_->renderer().settings();
    render.noise_sigma = c.noise_sigma;
    render.blur_sigma = c.blur_sigma;
    sim_->renderer().setSettings(render);
    real_time_factor_ = c.real_time_factor;
    command_timeout_ = c.command_timeout;
  }

  void run()
  {
    const sim::TimingConfig timing = sim_->scenario().timing;
    const auto steps_per_control = std::uint64_t(std::llround(timing.control_period / timing.physics_step));
    const auto steps_per_visual = std::uint64_t(std::llround(timing.visual_period / timing.physics_step));
    auto wall_start = std::chrono::steady_clock::now();
    double sim_start = 0.0, paced_factor = -1.0;
    while (running_ && ros::ok())
    {
      if (holdWhilePaused())
        paced_factor = -1.0;  // the pacing starts afresh after a pause
      cv::Mat image;
      double t = 0.0;
      ros::Time stamp;
      {
        std::lock_guard<std::mutex> lock(sim_mutex_);
        for (std::uint64_t i = 0; i < steps_per_control; ++i)
          sim_->advance();
        t = sim_->time();
        stamp = rosTime(t);
        last_stamp_ = stamp;
        publishState(stamp);
        if (sim_->physicsSteps() % steps_per_visual == 0)
          image = sim_->renderImage();
      }
      if (!image.empty())
      {
        publishImage(image, stamp);
        awaitCommand(stamp);
      }
      if (real_time_factor_ > 0.0)
      {
        // Re-anchor the pacing whenever the factor changes, so that it applies from now on.
        if (paced_factor != real_time_factor_)
        {
          wall_start = std::chrono::steady_clock::now();
          sim_start = t;
          paced_factor = real_time_factor_;
        }
        std::this_thread::sleep_until(wall_start +
                                      std::chrono::duration<double>((t - sim_start) / real_time_factor_));
      }
      else
        paced_factor = -1.0;
    }
  }

  /// Parks the simulation thread between two control periods while a pause is requested, so
  /// that every image published so far has been answered (or has timed out).
  /// @return whether it was parked
  bool holdWhilePaused()
  {
    std::unique_lock<std::mutex> lock(pause_mutex_);
    if (!pause_requested_)
      return false;
    parked_ = true;
    pause_cv_.notify_all();
    pause_cv_.wait(lock, [&] { return !pause_requested_ || !running_; });
    parked_ = false;
    return true;
  }

  /// pause_physics: returns once the simulation has stopped (false, a failed call, should it not
  /// stop within command_timeout + 1 s of wall time).
  bool pausePhysics()
  {
    std::unique_lock<std::mutex> lock(pause_mutex_);
    pause_requested_ = true;
    const bool stopped = pause_cv_.wait_for(lock, std::chrono::duration<double>(command_timeout_ + 1.0),
                                            [&] { return parked_ || !running_; });
    if (!stopped)
      NODELET_ERROR("pause_physics: the simulation did not stop within %.1f s", command_timeout_ + 1.0);
    return stopped;
  }

  bool unpausePhysics()
  {
    {
      std::lock_guard<std::mutex> lock(pause_mutex_);
      pause_requested_ = false;
    }
    pause_cv_.notify_all();
    return true;
  }

  /// The ROS time of sim time t of the current run; called with sim_mutex_ held.
  ros::Time rosTime(double t) const { return epoch_ + ros::Duration(t); }

  void publishState(const ros::Time& stamp)
  {
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);

    sensor_msgs::JointState joints;
    joints.header.stamp = stamp;
    joints.name = sim_->jointNames();
    const sim::JointVector q = sim_->jointPositions(), qd = sim_->jointVelocities();
    joints.position.assign(q.data(), q.data() + q.size());
    joints.velocity.assign(qd.data(), qd.data() + qd.size());
    joint_pub_.publish(joints);

    geometry_msgs::TransformStamped object = tf2::eigenToTransform(sim_->objectPose());
    object.header.stamp = stamp;
    object.header.frame_id = "world";
    object.child_frame_id = "object";
    tf_.sendTransform(object);
    publishPose(object_truth_pub_, sim_->objectPose(), stamp);
    publishPose(camera_truth_pub_, sim_->cameraOpticalPose(), stamp);
  }

  static void publishPose(ros::Publisher& pub, const Eigen::Isometry3d& pose, const ros::Time& stamp)
  {
    geometry_msgs::PoseStamped msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = "world";
    msg.pose = tf2::toMsg(pose);
    pub.publish(msg);
  }

  void publishImage(const cv::Mat& image, const ros::Time& stamp)
  {
    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = "camera_optical_frame";
    sensor_msgs::CameraInfo info = camera_info_;
    info.header = header;
    camera_pub_.publish(*cv_bridge::CvImage(header, "mono8", image).toImageMsg(), info);
  }

  /// Lockstep with a connected controller: wait for the camera_motion stamped with this image.
  /// Until the first answer ever, the wait is short: while the pipeline's connections are still
  /// being made, an image may be lost between two nodelets and never be answered.
  void awaitCommand(const ros::Time& image_stamp)
  {
    if (motion_sub_.getNumPublishers() == 0 || command_timeout_ <= 0.0)
      return;
    std::unique_lock<std::mutex> lock(command_mutex_);
    const std::uint64_t resets = resets_;
    const double timeout = answered_once_ ? command_timeout_.load() : std::min(command_timeout_.load(), kConnectTimeout);
    const bool answered = command_cv_.wait_for(lock, std::chrono::duration<double>(timeout), [&] {
      // A reset makes the image obsolete: its answer, if it comes, is ignored.
      return !running_ || resets_ != resets || last_command_stamp_ >= image_stamp;
    });
    if (!answered && answered_once_)
      NODELET_WARN_THROTTLE(5.0, "no camera_motion answered the image of t = %.3f s within %.2f s",
                            image_stamp.toSec(), timeout);
  }

  void motionCb(const CameraMotion& m)
  {
    CameraIncrement increment;
    increment.translation = Eigen::Vector3d(m.translation.x, m.translation.y, m.translation.z);
    increment.rotation = Eigen::Vector3d(m.rotation.x, m.rotation.y, m.rotation.z);
    bool accepted;
    sim::CommandStatistics stats;
    {
      std::lock_guard<std::mutex> lock(sim_mutex_);
      // The answer to an image of before the last reset belongs to a run that is over (a zero
      // stamp, a motion not answering an image, is executed).
      if (!m.header.stamp.isZero() && m.header.stamp < epoch_)
      {
        NODELET_DEBUG("camera_motion of t = %.3f s answers an image of before the reset, ignored",
                      m.header.stamp.toSec());
        return;
      }
      accepted = sim_->command(increment);
      stats = sim_->commandStatistics();
    }
    if (!accepted)
      NODELET_WARN_THROTTLE(2.0, "camera_motion with NaN/inf refused, robot held still (%zu so far)",
                            stats.rejected_non_finite);
    if (stats.unactuated > 0)
      NODELET_WARN_ONCE("camera_motion rotation about camera x (pitch) and z (roll) cannot be executed by the "
                        "SCARA and is ignored; only translations and the rotation about y are actuable");
    {
      std::lock_guard<std::mutex> lock(command_mutex_);
      last_command_stamp_ = std::max(last_command_stamp_, m.header.stamp);
      answered_once_ = true;
    }
    command_cv_.notify_all();
  }

  bool resetCb(ResetCamera::Request& req, ResetCamera::Response& res)
  {
    std::lock_guard<std::mutex> lock(sim_mutex_);
    try
    {
      sim_->reset(Eigen::Vector3d(req.position.x, req.position.y, req.position.z), req.yaw);
    }
    catch (const std::exception& e)
    {
      res.message = e.what();
      return true;
    }
    // The simulation's clock restarted at zero; the ROS clock goes on from the first whole second
    // at least one second after the last stamp, so that no stamp of the new run repeats one of an
    // earlier run and the runs are easy to tell apart in a bag.
    epoch_ = ros::Time(std::ceil(last_stamp_.toSec()) + 1.0);
    res.success = true;
    res.start_time = epoch_;
    {
      std::lock_guard<std::mutex> command_lock(command_mutex_);
      ++resets_;
    }
    command_cv_.notify_all();
    return true;
  }

  bool moveCb(LinearMove::Request& req, LinearMove::Response& res)
  {
    try
    {
      std::lock_guard<std::mutex> lock(sim_mutex_);
      const Eigen::Vector3d target(req.target.x, req.target.y, req.target.z);
      const sim::LinearMoveInfo info =
          req.change_yaw ? sim_->startLinearMove(target, req.yaw) : sim_->startLinearMove(target);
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

  bool objectCb(SetObjectMotion::Request& req, SetObjectMotion::Response& res)
  {
    try
    {
      std::lock_guard<std::mutex> lock(sim_mutex_);
      const Eigen::Vector3d start(req.start.x, req.start.y, req.start.z), end(req.end.x, req.end.y, req.end.z);
      sim_->setObjectOrientation(req.yaw, req.pitch);
      if (req.speed > 0.0)
        sim_->setObjectMotion(start, end, req.speed);
      else
        sim_->setObjectCentre(start);
      res.success = true;
    }
    catch (const std::exception& e)
    {
      res.message = e.what();
    }
    return true;
  }

  std::unique_ptr<sim::ScaraSimulator> sim_;
  std::mutex sim_mutex_;
  sensor_msgs::CameraInfo camera_info_;
  std::atomic<double> real_time_factor_{ 0.0 };
  std::atomic<double> command_timeout_{ 5.0 };

  ros::Time epoch_;       ///< ROS time of sim time 0 of the current run (guarded by sim_mutex_)
  ros::Time last_stamp_;  ///< the last ROS time published (guarded by sim_mutex_)

  /// [s] of wall time an image waits for its answer before any answer ever came
  static constexpr double kConnectTimeout = 0.2;
  std::mutex command_mutex_;
  std::condition_variable command_cv_;
  ros::Time last_command_stamp_;  ///< the latest image stamp a camera_motion answered
  bool answered_once_ = false;    ///< a camera_motion came since start-up
  std::uint64_t resets_ = 0;      ///< resets so far, to end a wait for an image a reset made obsolete

  ros::CallbackQueue pause_queue_;  ///< pause_physics and unpause_physics
  std::unique_ptr<ros::AsyncSpinner> pause_spinner_;
  std::mutex pause_mutex_;
  std::condition_variable pause_cv_;
  bool pause_requested_ = false;  ///< between pause_physics and unpause_physics
  bool parked_ = false;           ///< the simulation thread is held

  std::atomic<bool> running_{ false };
  std::thread thread_;

  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraPublisher camera_pub_;
  ros::Publisher clock_pub_, joint_pub_, camera_truth_pub_, object_truth_pub_;
  ros::Subscriber motion_sub_;
  ros::ServiceServer reset_srv_, move_srv_, object_srv_, pause_srv_, unpause_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::unique_ptr<dynamic_reconfigure::Server<ScaraSimConfig>> reconfigure_;
};

}  // namespace fuzzy_visual_servo

PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::ScaraSimNodelet, nodelet::Nodelet)
