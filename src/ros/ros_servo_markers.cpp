#include "fuzzy_visual_servo/ros/ros_servo_markers.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <geometry_msgs/TransformStamped.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include "fuzzy_visual_servo/ros/camera_input.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
RosServoMarkers::RosServoMarkers(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(std::move(nh)), pnh_(std::move(pnh)), name_(pnh_.getNamespace())
{
  world_frame_ = pnh_.param<std::string>("world_frame", "world");
  object_frame_ = pnh_.param<std::string>("object_frame", "object");
  camera_frame_ = pnh_.param<std::string>("camera_frame", "camera_optical_frame");
  target_distance_ = pnh_.param("target_distance", 0.247);
  object_side_ = pnh_.param("object_side", 0.04);
  max_path_points_ = std::size_t(std::max(2, pnh_.param("max_path_points", 4000)));
  frustum_depth_ = std::max(0.0, pnh_.param("frustum_depth", 0.05));
  info_sub_ = nh_.subscribe<sensor_msgs::CameraInfo>("camera/camera_info", 1, [this](const sensor_msgs::CameraInfo::ConstPtr& m) {
    try
    {
      frustum_rays_ = imageCornerRays(*m, topicIsRectified(info_sub_.getTopic()));
      info_sub_.shutdown();  // the camera model is all it needs, once
    }
    catch (const std::invalid_argument& e)
    {
      ROS_WARN_THROTTLE_NAMED(10.0, "servo_markers", "%s: no frustum drawn: %s", info_sub_.getTopic().c_str(), e.what());
    }
  });
  listener_ = std::make_unique<tf2_ros::TransformListener>(buffer_);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("servo_markers", 2);
  states_in_ = &diagnostics_.addRate("servo_state in");
  diagnostics_.addStatus("tf", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
    s.add("frames", world_frame_ + " -> " + camera_frame_);
    if (camera_in_tf_now_)
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "the camera is in TF");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no " + world_frame_ + " -> " + camera_frame_ +
                                                             " in TF at the last servo_state: no path drawn");
  });
  state_sub_ = nh_.subscribe<ServoState>("servo_state", 10, [this](const ServoState::ConstPtr& m) { stateCb(*m); });
  // The estimated square's frame (object_estimate) is the FuzzyEstimator's TF (issue 24).
}

void RosServoMarkers::stateCb(const ServoState& state)
{
  states_in_->tick();
  std::optional<Eigen::Vector3d> camera;
  try
  {
    // Never wait for TF here: under /use_sim_time the simulator's clock may itself be waiting
    // for the pipeline this nodelet shares threads with. The state's stamp when TF has it,
    // else the latest transform.
    const ros::Time at = buffer_.canTransform(world_frame_, camera_frame_, state.header.stamp) ? state.header.stamp
                                                                                             : ros::Time();
    camera = tf2::transformToEigen(buffer_.lookupTransform(world_frame_, camera_frame_, at)).translation();
    camera_in_tf_ = true;
  }
  catch (const tf2::TransformException& e)
  {
    // At start-up the first states can come before the robot's transforms do ("two or more
    // unconnected trees"): nothing is wrong yet. A chain that was there and is gone is.
    if (camera_in_tf_)
      ROS_WARN_THROTTLE_NAMED(5.0, name_, "servo_markers: no %s -> %s at the state's stamp: %s", world_frame_.c_str(),
                              camera_frame_.c_str(), e.what());
    else
      ROS_DEBUG_THROTTLE_NAMED(5.0, name_, "servo_markers: waiting for %s -> %s in TF: %s", world_frame_.c_str(),
                               camera_frame_.c_str(), e.what());
  }
  camera_in_tf_now_ = camera.has_value();
  // A new trial starts a new path and forgets D.
  if (state.phase == ServoState::A_TO_D && last_phase_ != ServoState::A_TO_D && last_phase_ != ServoState::LOST)
  {
    path_.clear();
    d_.reset();
  }
  if (camera)
  {
    if (state.phase == ServoState::D_TO_T && !d_)
      d_ = *camera;
    if (state.phase != ServoState::IDLE && (path_.empty() || (path_.back() - *camera).norm() > 1e-5))
      path_.push_back(*camera);
    if (path_.size() > max_path_points_)
      path_.erase(path_.begin(), path_.begin() + long(path_.size() - max_path_points_));
  }
  last_phase_ = state.phase;
  publish(state);
}

visualization_msgs::Marker RosServoMarkers::marker(const std::string& ns, int type, const std::string& frame,
                                                    const ros::Time& stamp) const
{
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 0.005;
  m.color.a = 1.0;
  return m;
}

void RosServoMarkers::publish(const ServoState& state)
{
  // Frame-relative markers carry stamp 0 ("latest"), so that they show even when TF for the
  // exact stamp is still on its way; the path and D are in the world frame.
  visualization_msgs::MarkerArray array;
  auto target = marker("target", visualization_msgs::Marker::SPHERE, object_frame_, ros::Time());
  target.pose.position.z = -target_distance_;  // T lies Z_T in front of the face (object z points into it)
  target.scale.x = target.scale.y = target.scale.z = 0.008;
  target.color.g = 1.0;
  array.markers.push_back(target);

  auto face = marker("object_face", visualization_msgs::Marker::CUBE, object_frame_, ros::Time());
  face.scale.x = face.scale.y = object_side_;
  face.scale.z = 0.001;
  face.color.r = face.color.g = face.color.b = 0.95;
  array.markers.push_back(face);

  auto text = marker("phase", visualization_msgs::Marker::TEXT_VIEW_FACING, object_frame_, ros::Time());
  text.pose.position.y = -0.06;  // above the square (object y points down), clear of the robot at T
  text.scale.z = 0.02;
  text.color.r = text.color.g = 1.0;
  // The servo's own estimate of its distance to T, not the ground truth: said so on screen
  // (issue 24), since the two can differ (ARRIVED at an estimated 0.3 mm, truly 0.08 mm).
  text.text = state.phase_name + "  trial " + std::to_string(state.trial) + "  estimated e = " +
              std::to_string(int(std::lround(state.position_error * 1e4)) / 10.0).substr(0, 5) + " mm";
  array.markers.push_back(text);

  // One readable name per thing, apart from each other (rviz's TF names of object and
  // object_estimate, camera_link and camera_optical_frame draw on top of one another): the
  // truth below the square, the estimate beside it, T and the camera above their own places.
  const auto label = [&](const char* ns, const std::string& frame, double x, double y, double z, const char* what) {
    auto l = marker(ns, visualization_msgs::Marker::TEXT_VIEW_FACING, frame, ros::Time());
    l.pose.position.x = x;
    l.pose.position.y = y;
    l.pose.position.z = z;
    l.scale.z = 0.012;
    l.color.r = l.color.g = l.color.b = 0.9;
    l.text = what;
    array.markers.push_back(l);
  };
  label("label_object", object_frame_, 0.0, 0.035, 0.0, "square (truth)");
  label("label_estimate", "object_estimate", 0.0, 0.052, 0.0, "fuzzy estimate");
  label("label_target", object_frame_, 0.0, -0.015, -target_distance_, "T");
  label("label_camera", camera_frame_, 0.0, -0.03, 0.0, "camera");

  if (frustum_rays_ && frustum_depth_ > 0.0)
  {
    // The optical centre to the image's corners at frustum_depth, and the rectangle there: the
    // corners' rays through the camera model the FeatureExtractor uses (undistorted with D for
    // a raw image, unprojected with P).
    auto frustum = marker("camera_frustum", visualization_msgs::Marker::LINE_LIST, camera_frame_, ros::Time());
    frustum.scale.x = 0.001;
    frustum.color.r = 0.3;
    frustum.color.g = 0.8;
    frustum.color.b = 1.0;
    std::vector<geometry_msgs::Point> corners;
    for (const Eigen::Vector3d& ray : *frustum_rays_)
      corners.push_back(tf2::toMsg(Eigen::Vector3d(frustum_depth_ * ray)));
    for (std::size_t i = 0; i < corners.size(); ++i)
    {
      frustum.points.push_back(geometry_msgs::Point());
      frustum.points.push_back(corners[i]);
      frustum.points.push_back(corners[i]);
      frustum.points.push_back(corners[(i + 1) % corners.size()]);
    }
    array.markers.push_back(frustum);
  }

  auto path = marker("camera_path", visualization_msgs::Marker::LINE_STRIP, world_frame_, state.header.stamp);
  path.scale.x = 0.0015;
  path.color.r = 1.0;
  path.color.g = 0.5;
  for (const auto& p : path_)
    path.points.push_back(tf2::toMsg(p));
  if (path.points.size() < 2)
    path.action = visualization_msgs::Marker::DELETE;
  array.markers.push_back(path);

  auto d = marker("point_d", visualization_msgs::Marker::SPHERE, world_frame_, state.header.stamp);
  auto line = marker("desired_line", visualization_msgs::Marker::LINE_LIST, world_frame_, state.header.stamp);
  line.scale.x = 0.001;
  line.color.b = 1.0;
  line.color.g = 0.6;
  d.scale.x = d.scale.y = d.scale.z = 0.008;
  d.color.r = d.color.b = 1.0;
  std::optional<Eigen::Vector3d> t_world;
  try
  {
    t_world = tf2::transformToEigen(buffer_.lookupTransform(world_frame_, object_frame_, ros::Time()))
              * Eigen::Vector3d(0.0, 0.0, -target_distance_);
  }
  catch (const tf2::TransformException&)
  {
  }
  if (d_ && t_world)
  {
    d.pose.position = tf2::toMsg(*d_);
    line.points = { tf2::toMsg(*d_), tf2::toMsg(*t_world) };
  }
  else
    d.action = line.action = visualization_msgs::Marker::DELETE;
  array.markers.push_back(d);
  array.markers.push_back(line);
  markers_pub_.publish(array);
}

}  // namespace fuzzy_visual_servo
