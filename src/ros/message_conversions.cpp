#include "fuzzy_visual_servo/ros/message_conversions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <stdexcept>

#include <Eigen/Geometry>

#include "fuzzy_visual_servo/learning/retraining.h"

namespace fuzzy_visual_servo
{
ImageFeatures toMsg(const features::QuadFeatures& f, const std_msgs::Header& header)
{
  ImageFeatures msg;
  msg.header = header;
  msg.valid = f.valid;
  msg.reason = f.reason;
  msg.fx = f.fx;
  msg.fy = f.fy;
  msg.cx = f.cx;
  msg.cy = f.cy;
  if (!f.valid)
    return msg;
  for (std::size_t i = 0; i < 4; ++i)
  {
    msg.corners_x[i] = f.corners[i].x();
    msg.corners_y[i] = f.corners[i].y();
  }
  msg.f1 = f.f1;
  msg.f2 = f.f2;
  msg.f3 = f.f3;
  msg.f4 = f.f4;
  msg.f5 = f.f5;
  msg.f6 = f.f6;
  msg.f4_inverse = f.f4_inverse;
  msg.f5_inverse = f.f5_inverse;
  for (int i = 0; i < 3; ++i)
  {
    msg.vanishing_point_12_34[i] = f.vanishing_point_12_34[i];
    msg.vanishing_point_13_24[i] = f.vanishing_point_13_24[i];
  }
  return msg;
}

features::QuadFeatures fromMsg(const ImageFeatures& msg)
{
  features::QuadFeatures f;
  f.valid = msg.valid;
  f.reason = msg.reason;
  f.fx = msg.fx;
  f.fy = msg.fy;
  f.cx = msg.cx;
  f.cy = msg.cy;
  for (std::size_t i = 0; i < 4; ++i)
    f.corners[i] = Eigen::Vector2d(msg.corners_x[i], msg.corners_y[i]);
  f.f1 = msg.f1;
  f.f2 = msg.f2;
  f.f3 = msg.f3;
  f.f4 = msg.f4;
  f.f5 = msg.f5;
  f.f6 = msg.f6;
  f.f4_inverse = msg.f4_inverse;
  f.f5_inverse = msg.f5_inverse;
  for (int i = 0; i < 3; ++i)
  {
    f.vanishing_point_12_34[i] = msg.vanishing_point_12_34[i];
    f.vanishing_point_13_24[i] = msg.vanishing_point_13_24[i];
  }
  return f;
}

PoseEstimate toMsg(const estimation::FuzzyEstimate& e, const std_msgs::Header& header)
{
  PoseEstimate msg;
  msg.header = header;
  msg.valid = e.valid;
  msg.reason = e.reason;
  msg.alpha = e.alpha;
  msg.beta = e.beta;
  msg.gamma = e.gamma;
  msg.z = e.z;
  msg.f3_hat = e.f3_hat;
  msg.g_alpha = e.g_alpha;
  msg.g_beta = e.g_beta;
  return msg;
}

estimation::FuzzyEstimate fromMsg(const PoseEstimate& msg)
{
  estimation::FuzzyEstimate e;
  e.valid = msg.valid;
  e.reason = msg.reason;
  e.alpha = msg.alpha;
  e.beta = msg.beta;
  e.gamma = msg.gamma;
  e.z = msg.z;
  e.f3_hat = msg.f3_hat;
  e.g_alpha = msg.g_alpha;
  e.g_beta = msg.g_beta;
  return e;
}

CameraMotion toMsg(const CameraIncrement& c, const std_msgs::Header& header)
{
  CameraMotion msg;
  msg.header = header;
  msg.translation.x = c.translation.x();
  msg.translation.y = c.translation.y();
  msg.translation.z = c.translation.z();
  msg.rotation.x = c.rotation.x();
  msg.rotation.y = c.rotation.y();
  msg.rotation.z = c.rotation.z();
  return msg;
}

geometry_msgs::TwistStamped toTwistMsg(const CameraIncrement& c, const std_msgs::Header& header, double period)
{
  geometry_msgs::TwistStamped m;
  m.header = header;
  m.twist.linear.x = c.translation.x() / period;
  m.twist.linear.y = c.translation.y() / period;
  m.twist.linear.z = c.translation.z() / period;
  m.twist.angular.x = c.rotation.x() / period;
  m.twist.angular.y = c.rotation.y() / period;
  m.twist.angular.z = c.rotation.z() / period;
  return m;
}

CameraIncrement fromTwistMsg(const geometry_msgs::TwistStamped& m, double period)
{
  CameraIncrement c;
  c.translation = Eigen::Vector3d(m.twist.linear.x, m.twist.linear.y, m.twist.linear.z) * period;
  c.rotation = Eigen::Vector3d(m.twist.angular.x, m.twist.angular.y, m.twist.angular.z) * period;
  return c;
}

CameraIncrement fromMsg(const CameraMotion& msg)
{
  CameraIncrement c;
  c.translation = Eigen::Vector3d(msg.translation.x, msg.translation.y, msg.translation.z);
  c.rotation = Eigen::Vector3d(msg.rotation.x, msg.rotation.y, msg.rotation.z);
  return c;
}

namespace
{
std::uint8_t phaseConstant(control::ServoPhase phase)
{
  switch (phase)
  {
    case control::ServoPhase::Idle:
      return ServoState::IDLE;
    case control::ServoPhase::AToD:
      return ServoState::A_TO_D;
    case control::ServoPhase::DToT:
      return ServoState::D_TO_T;
    case control::ServoPhase::Arrived:
      return ServoState::ARRIVED;
    case control::ServoPhase::Lost:
      return ServoState::LOST;
  }
  throw std::invalid_argument("ServoState: phase " + std::to_string(int(phase)) + " has no constant");
}
}  // namespace

ServoState toMsg(const control::ServoStatus& s, std::size_t trial, double f3_reference, const std_msgs::Header& header)
{
  ServoState msg;
  msg.header = header;
  msg.phase = phaseConstant(s.phase);
  msg.phase_name = control::phaseName(s.phase);
  msg.trial = std::uint32_t(trial);
  msg.samples_in_phase = std::uint32_t(s.samples_in_phase);
  msg.f3 = s.f3;
  msg.f3_reference = f3_reference;
  msg.f3_equivalent = s.f3_equivalent;
  msg.delta_f3 = s.delta_f3;
  msg.approach_step = s.approach_step;
  msg.position_error = s.position_error;
  msg.yaw_error = s.yaw_error;
  msg.gaze_error = s.gaze_error;
  msg.reason = s.reason;
  return msg;
}

control::ServoStatus fromMsg(const ServoState& msg)
{
  control::ServoStatus s;
  switch (msg.phase)
  {
    case ServoState::IDLE:
      s.phase = control::ServoPhase::Idle;
      break;
    case ServoState::A_TO_D:
      s.phase = control::ServoPhase::AToD;
      break;
    case ServoState::D_TO_T:
      s.phase = control::ServoPhase::DToT;
      break;
    case ServoState::ARRIVED:
      s.phase = control::ServoPhase::Arrived;
      break;
    case ServoState::LOST:
      s.phase = control::ServoPhase::Lost;
      break;
    default:
      throw std::invalid_argument("ServoState: phase " + std::to_string(int(msg.phase)) + " is none of the constants");
  }
  s.samples_in_phase = msg.samples_in_phase;
  s.f3 = msg.f3;
  s.f3_equivalent = msg.f3_equivalent;
  s.delta_f3 = msg.delta_f3;
  s.approach_step = msg.approach_step;
  s.position_error = msg.position_error;
  s.yaw_error = msg.yaw_error;
  s.gaze_error = msg.gaze_error;
  s.reason = msg.reason;
  return s;
}

FeatureTrajectorySample toMsg(const learning::TrajectorySample& s, const std_msgs::Header& header)
{
  FeatureTrajectorySample msg;
  msg.header = header;
  msg.trial = s.trial;
  msg.trajectory_class = s.trajectory_class;
  msg.t = s.t;
  msg.time_since_d = s.time_since_d;
  msg.f3 = s.f3;
  msg.f3_reference = s.f3_reference;
  msg.delta_f3 = s.delta_f3_at_d;
  msg.commanded_dx3 = s.commanded_dx3;
  return msg;
}

namespace
{
/// fx, fy, cx, cy at these indices of one of a CameraInfo's matrices, with its image size.
CameraIntrinsics intrinsicsOf(const sensor_msgs::CameraInfo& info, double fx, double fy, double cx, double cy,
                              const char* matrix)
{
  CameraIntrinsics k;
  k.fx = fx;
  k.fy = fy;
  k.cx = cx;
  k.cy = cy;
  k.width = int(std::min<std::uint32_t>(info.width, 1u << 30));
  k.height = int(std::min<std::uint32_t>(info.height, 1u << 30));
  checkIntrinsics(k, std::string("camera_info: ") + matrix);
  return k;
}
}  // namespace

CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info)
{
  return intrinsicsOf(info, info.K[0], info.K[4], info.K[2], info.K[5], "K");
}

CameraIntrinsics intrinsicsFromProjection(const sensor_msgs::CameraInfo& info)
{
  return intrinsicsOf(info, info.P[0], info.P[5], info.P[2], info.P[6], "P");
}

sim::CameraPose cameraPoseFromMsg(const geometry_msgs::Pose& pose)
{
  const Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  const Eigen::Vector3d line_of_sight = q * Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
  optical.linear() = q.normalized().toRotationMatrix();
  optical.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  // The heading as the line of sight's (exactly the SCARA's), with the pitch and roll of the frame.
  return sim::CameraPose::fromOptical(optical, std::atan2(line_of_sight.y(), line_of_sight.x()));
}

sensor_msgs::CameraInfo cameraInfoFromIntrinsics(const CameraIntrinsics& k, const LensDistortion& lens)
{
  sensor_msgs::CameraInfo info;
  info.width = std::uint32_t(k.width);
  info.height = std::uint32_t(k.height);
  info.distortion_model = "plumb_bob";
  info.D.assign(lens.coefficients.begin(), lens.coefficients.end());
  info.K = { k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0 };
  info.R = { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
  info.P = { k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0 };
  return info;
}

bool ReferenceLibrary::operator==(const ReferenceLibrary& other) const
{
  return name == other.name && source == other.source && library == other.library && starts == other.starts;
}

ReferenceTrajectories toMsg(const learning::TrajectoryLibrary& library,
                            const std::vector<std::optional<Eigen::Vector3d>>& starts, const std::string& name,
                            const std::string& source, const std_msgs::Header& header)
{
  if (!starts.empty() && starts.size() != library.size())
    throw std::invalid_argument("reference_trajectories: " + std::to_string(starts.size()) + " starts for " +
                                std::to_string(library.size()) + " trajectory classes");
  ReferenceTrajectories msg;
  msg.header = header;
  msg.name = name;
  msg.source = source;
  msg.sample_period = library.samplePeriod();
  for (std::size_t i = 0; i < library.size(); ++i)
  {
    const learning::DesiredTrajectory& t = library.trajectory(i);
    ReferenceTrajectory r;
    r.delta_f3_at_d = t.delta_f3_at_d;
    r.f3_at_d = t.f3_at_d;
    r.f3_at_t = t.f3_at_t;
    r.crossing_offset = t.crossing_offset;
    r.f3 = t.f3;
    r.distance_to_target = t.distance_to_target;
    if (!starts.empty() && starts[i])
    {
      r.start_known = true;
      r.start.x = starts[i]->x();
      r.start.y = starts[i]->y();
      r.start.z = starts[i]->z();
    }
    msg.trajectories.push_back(std::move(r));
  }
  return msg;
}

ReferenceTrajectories toMsg(const learning::TrajectoryLibraryFile& file, const std::string& path,
                            const std_msgs::Header& header)
{
  return toMsg(file.library, learning::recordedStarts(file.provenance, file.library.size(), path), file.name, path, header);
}

ReferenceLibrary fromMsg(const ReferenceTrajectories& msg, const std::string& where)
{
  std::vector<learning::DesiredTrajectory> trajectories;
  std::vector<std::optional<Eigen::Vector3d>> starts;
  for (std::size_t i = 0; i < msg.trajectories.size(); ++i)
  {
    const ReferenceTrajectory& r = msg.trajectories[i];
    learning::DesiredTrajectory t;
    t.delta_f3_at_d = r.delta_f3_at_d;
    t.f3_at_d = r.f3_at_d;
    t.f3_at_t = r.f3_at_t;
    t.crossing_offset = r.crossing_offset;
    t.f3 = r.f3;
    t.distance_to_target = r.distance_to_target;
    trajectories.push_back(std::move(t));
    if (!r.start_known)
      starts.emplace_back();
    else if (std::isfinite(r.start.x) && std::isfinite(r.start.y) && std::isfinite(r.start.z))
      starts.emplace_back(Eigen::Vector3d(r.start.x, r.start.y, r.start.z));
    else
      throw std::invalid_argument(where + ": trajectories[" + std::to_string(i) + "].start: not a finite position");
  }
  if (trajectories.empty())
    throw std::invalid_argument(where + ": trajectories: empty, a library needs at least one trajectory");
  if (!std::isfinite(msg.sample_period) || !(msg.sample_period > 0.0))
    throw std::invalid_argument(where + ": sample_period: must be a finite period > 0 [s], not " +
                                std::to_string(msg.sample_period));
  try
  {
    return ReferenceLibrary{ msg.name, msg.source, learning::TrajectoryLibrary(msg.sample_period, std::move(trajectories)),
                             std::move(starts) };
  }
  catch (const std::invalid_argument& e)
  {
    // "TrajectoryLibrary: trajectories[i].<field>: ..." names the field of the message too.
    throw std::invalid_argument(where + ": " + e.what());
  }
}

}  // namespace fuzzy_visual_servo
