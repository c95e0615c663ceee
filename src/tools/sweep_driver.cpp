// sweep_driver: drives a robot through the calibration sweeps' views by the standard velocity
// interface and marks the images taken at rest at each view (issue 24, item 3; the paper's
// calibration, §2 and §4, done on the robot instead of in the simulator). launch/record_sweep.launch
// runs it beside a recorder, and `calibrate --bag` builds the rule tables from the recording.
//
// For every image (camera/image_raw + camera/camera_info) it answers one
// geometry_msgs/TwistStamped on camera_twist (camera optical frame, stamped with the image, so that
// a lockstep simulator advances): a move toward the current view's camera pose, measured in TF
// (world -> camera and world -> the square), in equal steps within the robot's per-sample limits,
// then still until the camera has come to rest, then measured again (move and wait, whatever the
// robot's delay and lag); once the camera is within the tolerances and has been at rest for
// ~settle_images images, the next ~*_frames images are republished on sweep/image_raw +
// sweep/camera_info, each with a fuzzy_visual_servo/SweepView on sweep_view. The views are estimation::sweepViews() and
// placeView(): a camera held level (the SCARA) goes around the square for yaw and along its
// normal for range; the pitch views turn the square through ~pitch_service
// (fuzzy_visual_servo/SetObjectMotion, ScaraSim's), and are left out without one. At the end it
// publishes true on the latched sweep_done and, with ~end_launch, ends its roslaunch.
//
// With ~identification_samples N > 0 it then drives the identification moves for `retrain
// --identify` (issue 22, "the plant identified from the recording"): for each distance of
// ~identification_distances, from rest on the square's normal there, N images each answered by a
// seeded step along the line of sight (+-~identification_speed about ~identification_drift, over the
// visual period), each image republished on sweep/image_raw with a
// fuzzy_visual_servo/IdentificationCommand on identification_command. ~sweeps false drives the
// moves alone.
//
// With ~linear_move_starts [[x, y, z], ...] (world frame [m]) it then drives the linear moves of §5
// for `retrain --linear-moves` (issue 24, item 3: the desired trajectories F3^R learnt on the
// robot): for each start L_i in turn, from rest there with the camera facing the square squarely,
// the straight line to T (~target_distance in front of the square) with a trapezoidal speed profile
// (top speed ~max_translation per visual period, ~linear_move_acceleration), commanded image by image
// as the profile's increment over the next period, open loop; after the plan's end the camera is
// held until it has come to rest at T. Each image of a move is republished on sweep/image_raw with a
// fuzzy_visual_servo/LinearMoveImage on linear_move_image (the plan's clock, its t_D, L_i and T).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <geometry_msgs/TwistStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "fuzzy_visual_servo/IdentificationCommand.h"
#include "fuzzy_visual_servo/LinearMoveImage.h"
#include "fuzzy_visual_servo/SetObjectMotion.h"
#include "fuzzy_visual_servo/SweepView.h"
#include "fuzzy_visual_servo/estimation/sweep_views.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/sim/linear_move.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;
namespace est = fuzzy_visual_servo::estimation;

namespace
{
/// The horizontal heading [rad] of an optical frame's z axis: a camera's line of sight, or the
/// square's yaw (its frame's z points away from a viewer in front; estimation::relativeYaw()).
double heading(const Eigen::Isometry3d& camera)
{
  const Eigen::Vector3d z = camera.linear().col(2);
  return std::atan2(z.y(), z.x());
}

/// ~name as a list of points [[x, y, z], ...] [m].
std::vector<Eigen::Vector3d> pointList(const ros::NodeHandle& nh, const std::string& name)
{
  XmlRpc::XmlRpcValue list;
  std::vector<Eigen::Vector3d> points;
  if (!nh.getParam(name, list))
    return points;
  const std::string field = nh.resolveName(name);
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
    throw std::invalid_argument(field + ": must be a list of points [[x, y, z], ...] [m]");
  for (int i = 0; i < list.size(); ++i)
  {
    XmlRpc::XmlRpcValue& p = list[i];
    if (p.getType() != XmlRpc::XmlRpcValue::TypeArray || p.size() != 3)
      throw std::invalid_argument(field + "[" + std::to_string(i) + "]: must be a point [x, y, z] [m]");
    Eigen::Vector3d point;
    for (int j = 0; j < 3; ++j)
    {
      XmlRpc::XmlRpcValue& c = p[j];
      if (c.getType() == XmlRpc::XmlRpcValue::TypeDouble)
        point[j] = static_cast<double>(c);
      else if (c.getType() == XmlRpc::XmlRpcValue::TypeInt)
        point[j] = static_cast<int>(c);
      else
        throw std::invalid_argument(field + "[" + std::to_string(i) + "][" + std::to_string(j) + "]: must be a number [m]");
    }
    if (!point.allFinite())
      throw std::invalid_argument(field + "[" + std::to_string(i) + "]: must be finite");
    points.push_back(point);
  }
  return points;
}

class SweepDriver
{
public:
  SweepDriver() : pnh_("~"), it_(nh_), listener_(tf_)
  {
    est::AngleSweep yaw, pitch;
    est::RangeSweep range;
    yaw.max_angle = pitch.max_angle = pnh_.param("beta_max", yaw.max_angle);
    yaw.step = pitch.step = pnh_.param("beta_step", yaw.step);
    yaw.frames = pitch.frames = pnh_.param("angle_frames", yaw.frames);
    range.near_distance = pnh_.param("range_near", range.near_distance);
    range.far_distance = pnh_.param("range_far", range.far_distance);
    range.sample_step = pnh_.param("range_step", range.sample_step);
    range.frames = pnh_.param("range_frames", range.frames);
    if (!(yaw.step > 0.0 && yaw.max_angle > 0.0 && range.sample_step > 0.0 && range.near_distance > 0.0 &&
          range.far_distance > range.near_distance && yaw.frames > 0 && range.frames > 0))
      throw std::invalid_argument(pnh_.getNamespace() + ": the sweep parameters need positive beta_max, beta_step, "
                                  "range_step, frames and 0 < range_near < range_far");
    angle_frames_ = yaw.frames;
    range_frames_ = range.frames;
    pitch_service_ = pnh_.param<std::string>("pitch_service", "");
    if (pnh_.param("sweeps", true))
      for (const est::SweepView& v : est::sweepViews(yaw, pitch, range))
        if (v.kind != est::SweepKind::Pitch || !pitch_service_.empty())
          views_.push_back(v);
    identification_samples_ = pnh_.param("identification_samples", 0);
    identification_distances_ = pnh_.param("identification_distances", std::vector<double>{ 0.37, 0.33 });
    identification_speed_ = pnh_.param("identification_speed", 0.025);
    identification_drift_ = pnh_.param("identification_drift", 0.00625);
    random_.seed(static_cast<unsigned>(pnh_.param("identification_seed", 7)));
    if (identification_samples_ < 0 ||
        (identification_samples_ > 0 &&
         (identification_distances_.empty() || !(identification_speed_ > 0.0) || !std::isfinite(identification_drift_) ||
          std::any_of(identification_distances_.begin(), identification_distances_.end(),
                      [](double d) { return !(d > 0.0); }))))
      throw std::invalid_argument(pnh_.getNamespace() + ": identification_samples must be >= 0, and with moves "
                                  "identification_distances positive, identification_speed > 0 and "
                                  "identification_drift finite");
    if (identification_samples_ == 0)
      identification_distances_.clear();
    linear_starts_ = pointList(pnh_, "linear_move_starts");
    linear_acceleration_ = pnh_.param("linear_move_acceleration", 0.06);
    linear_max_images_ = pnh_.param("linear_move_max_images", 400);
    if (!(linear_acceleration_ > 0.0) || !std::isfinite(linear_acceleration_) || linear_max_images_ < 2)
      throw std::invalid_argument(pnh_.getNamespace() + ": linear_move_acceleration must be > 0 [m/s^2] and "
                                  "linear_move_max_images at least 2");
    if (views_.empty() && identification_distances_.empty() && linear_starts_.empty())
      throw std::invalid_argument(pnh_.getNamespace() + ": nothing to drive: ~sweeps is false, "
                                  "~identification_samples 0 and ~linear_move_starts empty");
    target_distance_ = pnh_.param("target_distance", 0.247);
    world_frame_ = pnh_.param<std::string>("world_frame", "world");
    object_frame_ = pnh_.param<std::string>("object_frame", "object");
    object_pitch_ = pnh_.param("object_pitch", 0.0);
    period_ = pnh_.param("sample_period", 0.16);
    max_step_ = pnh_.param("max_translation", 0.011);
    max_turn_ = pnh_.param("max_rotation", 0.0872664625997165);
    position_tolerance_ = pnh_.param("position_tolerance", 2e-5);
    heading_tolerance_ = pnh_.param("heading_tolerance", 5e-5);
    settle_images_ = pnh_.param("settle_images", 4);
    wait_images_ = pnh_.param("wait_images", 6);
    end_launch_ = pnh_.param("end_launch", false);

    twist_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("camera_twist", 10);
    view_pub_ = nh_.advertise<fvs::SweepView>("sweep_view", 100);
    command_pub_ = nh_.advertise<fvs::IdentificationCommand>("identification_command", 100);
    line_pub_ = nh_.advertise<fvs::LinearMoveImage>("linear_move_image", 100);
    done_pub_ = nh_.advertise<std_msgs::Bool>("sweep_done", 1, true);
    sweep_pub_ = it_.advertiseCamera("sweep/image_raw", 100);
    camera_sub_ = it_.subscribeCamera("camera/image_raw", 10, &SweepDriver::imageCb, this);
    ROS_INFO("sweep_driver: %zu views (%s), %d frames per angle, %d per distance; %zu identification moves of %d "
             "images; %zu linear moves to T", views_.size(),
             pitch_service_.empty() ? "yaw and range; no ~pitch_service" : "yaw, pitch and range", angle_frames_,
             range_frames_, identification_distances_.size(), identification_samples_, linear_starts_.size());
  }

private:
  /// The latest pose of `frame` in the world, waiting in wall time (the simulated clock may stand
  /// still until this image is answered) for TF to have it at `stamp`.
  std::optional<Eigen::Isometry3d> pose(const std::string& frame, const ros::Time& stamp)
  {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(1.0);
    while (!tf_.canTransform(world_frame_, frame, stamp) && ros::WallTime::now() < until && ros::ok())
      ros::WallDuration(0.002).sleep();
    try
    {
      return tf2::transformToEigen(tf_.lookupTransform(world_frame_, frame, stamp));
    }
    catch (const tf2::TransformException& e)
    {
      ROS_WARN_THROTTLE(5.0, "sweep_driver: %s", e.what());
      return std::nullopt;
    }
  }

  void answer(const std_msgs::Header& header, const fvs::CameraIncrement& increment)
  {
    twist_pub_.publish(fvs::toTwistMsg(increment, header, period_));
  }

  void imageCb(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info)
  {
    const std_msgs::Header& header = image->header;
    const bool sweeping = next_ < views_.size();
    const bool identifying = !sweeping && move_ < identification_distances_.size();
    const bool lining = !sweeping && !identifying && line_ < linear_starts_.size();
    if (!(sweeping || identifying || lining) || !recorderConnected())
    {
      answer(header, fvs::CameraIncrement());  // done, or no recorder yet: the robot stays
      return;
    }
    if (identifying && sample_ > 0)
    {
      const double gap = (header.stamp - last_stamp_).toSec();
      if (std::abs(gap - period_) <= 0.1 * period_)
      {
        moveOn(*image, *info);  // under way: open loop, no placement
        return;
      }
      // An image lost (or a camera slower than ~sample_period): the commands of the missed
      // images are unknown to the recording, so the move ends here and starts again from rest;
      // what was recorded of it is a shorter move of its own.
      ROS_WARN("sweep_driver: identification move %zu: an image %.3f s after the last where %.3f s was due; the "
               "move starts again from rest",
               move_, gap, period_);
      sample_ = 0;
      ++run_;
    }
    if (lining && line_sample_ > 0 && std::abs((header.stamp - last_stamp_).toSec() - period_) > 0.1 * period_)
    {
      // As for an identification move: what the recording missed is unknown, so the move starts
      // again from rest at its start, as a new run.
      ROS_WARN("sweep_driver: linear move %zu: an image %.3f s after the last where %.3f s was due; the move starts "
               "again from rest at its start",
               line_, (header.stamp - last_stamp_).toSec(), period_);
      line_sample_ = 0;
      ++run_;
      steps_left_ = hold_ = rest_ = 0;
    }
    const auto camera = pose(header.frame_id, header.stamp);
    if (!object_)
      object_ = pose(object_frame_, header.stamp);
    if (!camera || !object_)
    {
      answer(header, fvs::CameraIncrement());
      return;
    }
    if (lining && line_sample_ > 0)
    {
      lineOn(*image, *info, *camera);  // under way: open loop along the plan
      return;
    }
    // An identification move starts at rest on the square's normal, as a range view is taken; a
    // linear move at rest at its start, facing the square squarely.
    const est::SweepView view =
        sweeping      ? views_[next_]
        : identifying ? est::SweepView{ est::SweepKind::Range, identification_distances_[move_] }
                      : est::SweepView{ est::SweepKind::Range, target_distance_ };
    est::ViewPlacement where = est::placeView(view, object_->translation(), heading(*object_), target_distance_);
    if (lining)
    {
      line_target_ = where.camera_position;  // T: the range view at T's distance
      where.camera_position = linear_starts_[line_];
    }
    if (!pitch_service_.empty() && where.object_pitch_offset != pitched_)
    {
      // The square turned for a pitch view, and back for the others (the simulator's service; a
      // level camera cannot pitch).
      turnSquare(where.object_pitch_offset);
      rest_ = 0;
    }
    // Move and wait: the error measured at rest is driven in equal steps within the per-sample
    // limits, then the robot is held still until it has come to rest (its pose changing by less
    // than a quarter of the tolerances from image to image for ~settle_images images) and the
    // error is measured again. A proportional loop rings, or never settles, on a robot with a few
    // samples of command delay and a slow lag; this waits out whatever delay and lag it has.
    const bool resting = restingSinceLastImage(*camera);
    last_camera_ = camera;
    if (steps_left_ > 0)
    {
      if (--steps_left_ == 0)
        hold_ = wait_images_;
      rest_ = 0;
      answer(header, planned_step_);
      return;
    }
    // A robot that has not started on its commands yet stands as still as one that is done.
    if (hold_ > 0)
      --hold_;
    rest_ = resting && hold_ == 0 ? rest_ + 1 : 0;
    if (rest_ < settle_images_)
    {
      answer(header, fvs::CameraIncrement());
      return;
    }
    const Eigen::Vector3d error = camera->linear().transpose() * (where.camera_position - camera->translation());
    const double turn = std::remainder(where.camera_heading - heading(*camera), 2.0 * M_PI);
    if (error.norm() > position_tolerance_ || std::abs(turn) > heading_tolerance_)
    {
      const double steps = std::ceil(std::max(error.cwiseAbs().maxCoeff() / max_step_, std::abs(turn) / max_turn_));
      planned_step_ = fvs::CameraIncrement();
      planned_step_.translation = error / std::max(steps, 1.0);
      planned_step_.rotation.y() = -turn / std::max(steps, 1.0);  // δX5 > 0 turns the heading down
      steps_left_ = static_cast<int>(std::max(steps, 1.0)) - 1;
      hold_ = steps_left_ == 0 ? wait_images_ : 0;
      rest_ = 0;
      answer(header, planned_step_);
      return;
    }
    if (identifying)
    {
      moveOn(*image, *info);  // at rest: the move's first image
      return;
    }
    if (lining)
    {
      lineOn(*image, *info, *camera);  // at rest at L_i: the move's first image
      return;
    }
    answer(header, fvs::CameraIncrement());
    // At rest at the view: this image is one of its frames.
    fvs::SweepView label;
    label.header = header;
    label.sweep = est::toString(view.kind);
    label.setting = view.setting;
    label.index = std::uint32_t(next_);
    sweep_pub_.publish(*image, *info);
    view_pub_.publish(label);
    const int frames = view.kind == est::SweepKind::Range ? range_frames_ : angle_frames_;
    if (++frame_ >= frames)
    {
      frame_ = 0;
      ++next_;
      if (next_ == views_.size() && identification_distances_.empty() && linear_starts_.empty())
        finish();
    }
  }

  /// Whether the camera has moved by less than a quarter of the tolerances since the last image
  /// placed from (its pose changing by less than that for ~settle_images images is rest).
  bool restingSinceLastImage(const Eigen::Isometry3d& camera) const
  {
    return last_camera_ &&
           (camera.translation() - last_camera_->translation()).norm() <= 0.25 * position_tolerance_ &&
           std::abs(std::remainder(heading(camera) - heading(*last_camera_), 2.0 * M_PI)) <= 0.25 * heading_tolerance_;
  }

  /// One image of an identification move: its seeded step along the line of sight, the image
  /// republished with the command.
  void moveOn(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info)
  {
    fvs::CameraIncrement step;
    step.translation.z() =
        period_ * (identification_drift_ + ((random_() & 1u) ? identification_speed_ : -identification_speed_));
    answer(image.header, step);
    fvs::IdentificationCommand record;
    record.header = image.header;
    record.run = std::uint32_t(run_);
    record.sample = std::uint32_t(sample_);
    record.command = step.translation.z();
    sweep_pub_.publish(image, info);
    command_pub_.publish(record);
    last_stamp_ = image.header.stamp;
    if (++sample_ < identification_samples_)
      return;
    sample_ = 0;
    ++move_;
    ++run_;
    if (move_ == identification_distances_.size() && linear_starts_.empty())
      finish();
  }

  /// One image of a linear move: the plan's increment over the next visual period (nothing once
  /// the plan has ended), the image republished with the plan's clock; the move ends once the
  /// camera has rested ~settle_images images after the plan's end.
  void lineOn(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info, const Eigen::Isometry3d& camera)
  {
    if (line_sample_ == 0)
    {
      // At rest at L_i: the plan from here to T, at the robot's top speed.
      fvs::sim::CameraPose from, to;
      from.position = camera.translation();
      to.position = line_target_;
      plan_.emplace(from, to, 0.0, max_step_ / period_, linear_acceleration_, max_turn_ / period_);
      line_rotation_ = camera.linear();
      line_rest_ = 0;
    }
    const double t = static_cast<double>(line_sample_) * period_;
    fvs::CameraIncrement step;
    bool last = false;
    if (t < plan_->endTime())
      step.translation =
          line_rotation_.transpose() * (plan_->reference(t + period_).position - plan_->reference(t).position);
    else
    {
      line_rest_ = restingSinceLastImage(camera) ? line_rest_ + 1 : 0;
      last = line_rest_ >= settle_images_;
    }
    last_camera_ = camera;
    answer(image.header, step);
    fvs::LinearMoveImage record;
    record.header = image.header;
    record.run = std::uint32_t(run_);
    record.sample = std::uint32_t(line_sample_);
    record.plan_time = t;
    record.deceleration_start_time = plan_->decelerationStartTime();
    record.plan_end_time = plan_->endTime();
    record.world_frame = world_frame_;
    record.start = tf2::toMsg(plan_->start().position);
    record.target = tf2::toMsg(line_target_);
    record.last = last;
    sweep_pub_.publish(image, info);
    line_pub_.publish(record);
    last_stamp_ = image.header.stamp;
    ++line_sample_;
    if (!last && line_sample_ < linear_max_images_)
      return;
    if (!last)
      ROS_ERROR("sweep_driver: linear move %zu from (%.4f, %.4f, %.4f) m: the camera has not come to rest at T "
                "after %d images; the move is recorded without its last image, and retrain --linear-moves will not "
                "use it",
                line_, linear_starts_[line_].x(), linear_starts_[line_].y(), linear_starts_[line_].z(), line_sample_);
    line_sample_ = 0;
    ++line_;
    ++run_;
    if (line_ == linear_starts_.size())
      finish();
  }

  /// The square at rest where it was, pitched by `offset` on top of its own pitch.
  void turnSquare(double offset)
  {
    fvs::SetObjectMotion place;
    place.request.start.x = place.request.end.x = object_->translation().x();
    place.request.start.y = place.request.end.y = object_->translation().y();
    place.request.start.z = place.request.end.z = object_->translation().z();
    place.request.speed = 0.0;
    place.request.yaw = heading(*object_);
    place.request.pitch = object_pitch_ + offset;
    if (ros::service::call(pitch_service_, place) && place.response.success)
      pitched_ = offset;
    else
      ROS_ERROR_THROTTLE(5.0, "sweep_driver: %s refused the pitch %.4f rad: %s", pitch_service_.c_str(),
                         place.request.pitch, place.response.message.c_str());
  }

  /// Whether the recorder takes everything published: the images and the views or commands.
  bool recorderConnected() const
  {
    return sweep_pub_.getNumSubscribers() > 0 && (views_.empty() || view_pub_.getNumSubscribers() > 0) &&
           (identification_distances_.empty() || command_pub_.getNumSubscribers() > 0) &&
           (linear_starts_.empty() || line_pub_.getNumSubscribers() > 0);
  }

  void finish()
  {
    ROS_INFO("sweep_driver: all %zu views, %zu identification moves and %zu linear moves recorded", views_.size(),
             identification_distances_.size(), linear_starts_.size());
    if (!pitch_service_.empty() && pitched_ != 0.0)
      turnSquare(0.0);
    std_msgs::Bool done;
    done.data = true;
    done_pub_.publish(done);
    if (end_launch_)
    {
      // The recorder writes what it has received before the launch ends it.
      ros::WallDuration(2.0).sleep();
      fvs::tools::endParentLaunch("sweep_driver");
    }
  }

  ros::NodeHandle nh_, pnh_;
  image_transport::ImageTransport it_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Publisher twist_pub_, view_pub_, command_pub_, line_pub_, done_pub_;
  image_transport::CameraPublisher sweep_pub_;
  image_transport::CameraSubscriber camera_sub_;
  std::vector<est::SweepView> views_;
  std::size_t next_ = 0;
  std::vector<double> identification_distances_;  ///< [m] where each identification move starts
  std::size_t move_ = 0;                          ///< the identification move under way (its distance)
  std::size_t run_ = 0;                           ///< its number in the recording (a restarted move's is new)
  ros::Time last_stamp_;                          ///< of the move's last image
  int sample_ = 0, identification_samples_ = 0;   ///< its image, and its images
  double identification_speed_ = 0.025, identification_drift_ = 0.00625;  ///< [m/s]
  std::mt19937 random_;                           ///< the moves' steps' signs
  std::vector<Eigen::Vector3d> linear_starts_;  ///< L_i [m], world frame
  std::size_t line_ = 0;                        ///< the linear move under way (its start)
  int line_sample_ = 0;                         ///< its image
  int line_rest_ = 0;                           ///< images at rest after its plan's end
  int linear_max_images_ = 400;                 ///< a move not at rest at T by then ends unfinished
  double linear_acceleration_ = 0.06;           ///< [m/s^2] of the trapezoidal profile
  Eigen::Vector3d line_target_ = Eigen::Vector3d::Zero();  ///< T [m], world frame
  Eigen::Matrix3d line_rotation_ = Eigen::Matrix3d::Identity();  ///< the camera's orientation on the move
  std::optional<fvs::sim::LinearMoveProfile> plan_;  ///< the move's plan, its clock 0 at its first image
  double pitched_ = 0.0;  ///< the square's pitch offset now [rad]
  int rest_ = 0, frame_ = 0, angle_frames_ = 1, range_frames_ = 1, settle_images_ = 4;
  std::optional<Eigen::Isometry3d> last_camera_;  ///< the camera's pose at the last image placed from
  fvs::CameraIncrement planned_step_;             ///< the step of the placement under way
  int steps_left_ = 0;                            ///< its steps still to command
  int hold_ = 0;  ///< images still to wait after a placement's last step before rest can be seen
  int wait_images_ = 6;  ///< those images: longer than the robot's command delay [visual samples]
  std::optional<Eigen::Isometry3d> object_;  ///< the square's pose, read once at the start
  std::string pitch_service_, world_frame_, object_frame_;
  double target_distance_ = 0.247, object_pitch_ = 0.0, period_ = 0.16, max_step_ = 0.011,
         max_turn_ = 0.0873, position_tolerance_ = 2e-5, heading_tolerance_ = 5e-5;
  bool end_launch_ = false;
};
}  // namespace

int main(int argc, char** argv)
{
  const char* const usage =
      "usage: sweep_driver [name:=value ...]\n"
      "A ROS node (launch/record_sweep.launch starts it): drives the camera through the calibration sweeps'\n"
      "views by camera_twist, measured in TF, and republishes the images taken at rest at each view on\n"
      "sweep/image_raw with a SweepView on sweep_view, for calibrate --bag; with identification_samples:=N\n"
      "also the identification moves, each image with an IdentificationCommand on identification_command, for\n"
      "retrain --identify; with linear_move_starts:=[[x,y,z],...] the linear moves from each start to T, each\n"
      "image with a LinearMoveImage on linear_move_image, for retrain --linear-moves; sweep_done when all are\n"
      "taken.\n";
  return fvs::tools::runNode(argc, argv, "sweep_driver", usage, [] {
    SweepDriver driver;
    ros::spin();
    return 0;
  });
}
