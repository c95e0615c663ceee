#include "fuzzy_visual_servo/ros/message_conversions.h"

#include <stdexcept>

namespace fuzzy_visual_servo
{
ImageFeatures toMsg(const features::ImageFeatures& f, const std_msgs::Header& header)
{
  ImageFeatures msg;
  msg.header = header;
  msg.valid = f.valid;
  msg.reason = f.reason;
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

features::ImageFeatures fromMsg(const ImageFeatures& msg)
{
  features::ImageFeatures f;
  f.valid = msg.valid;
  f.reason = msg.reason;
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

PoseEstimate toMsg(const estimation::PoseEstimate& e, const std_msgs::Header& header)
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

estimation::PoseEstimate fromMsg(const PoseEstimate& msg)
{
  estimation::PoseEstimate e;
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

CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info)
{
  if (!(info.K[0] > 0.0) || !(info.K[4] > 0.0))
    throw std::invalid_argument("camera_info: K has no positive focal lengths (K[0]=" + std::to_string(info.K[0]) +
                                ", K[4]=" + std::to_string(info.K[4]) + ")");
  CameraIntrinsics k;
  k.fx = info.K[0];
  k.fy = info.K[4];
  k.cx = info.K[2];
  k.cy = info.K[5];
  k.width = int(info.width);
  k.height = int(info.height);
  return k;
}

sensor_msgs::CameraInfo cameraInfoFromIntrinsics(const CameraIntrinsics& k)
{
  sensor_msgs::CameraInfo info;
  info.width = std::uint32_t(k.width);
  info.height = std::uint32_t(k.height);
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = { k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0 };
  info.R = { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
  info.P = { k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0 };
  return info;
}

}  // namespace fuzzy_visual_servo
