#include "fuzzy_visual_servo/ros/camera_input.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include <image_geometry/pinhole_camera_model.h>

#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
namespace
{
bool distorted(const sensor_msgs::CameraInfo& info)
{
  return std::any_of(info.D.begin(), info.D.end(), [](double d) { return d != 0.0; });
}

/// `info` with P = [K | 0] where it has none (all zeros, as some drivers send it).
sensor_msgs::CameraInfo withProjection(sensor_msgs::CameraInfo info)
{
  if (info.P[0] == 0.0 && info.P[5] == 0.0)
    info.P = { info.K[0], info.K[1], info.K[2], 0.0, info.K[3], info.K[4], info.K[5], 0.0, info.K[6], info.K[7], info.K[8], 0.0 };
  return info;
}
}  // namespace

std::array<Eigen::Vector3d, 4> imageCornerRays(const sensor_msgs::CameraInfo& given, bool rectified)
{
  const CameraInput in = cameraInput(given, rectified);  // validates, as the extractor would
  const sensor_msgs::CameraInfo info = withProjection(given);
  image_geometry::PinholeCameraModel model;
  model.fromCameraInfo(info);
  const double w = info.width, h = info.height;
  std::array<Eigen::Vector3d, 4> rays;
  const bool raw_distorted = !rectified && (in.lens || in.edge_lens);
  const std::array<cv::Point2d, 4> corners = { cv::Point2d(-0.5, -0.5), cv::Point2d(w - 0.5, -0.5),
                                               cv::Point2d(w - 0.5, h - 0.5), cv::Point2d(-0.5, h - 0.5) };
  for (std::size_t i = 0; i < corners.size(); ++i)
  {
    const cv::Point2d p = raw_distorted ? model.rectifyPoint(corners[i]) : corners[i];
    rays[i] = Eigen::Vector3d((p.x - in.intrinsics.cx) / in.intrinsics.fx, (p.y - in.intrinsics.cy) / in.intrinsics.fy, 1.0);
  }
  return rays;
}

bool topicIsRectified(const std::string& resolved_topic)
{
  const std::string last = resolved_topic.substr(resolved_topic.find_last_of('/') + 1);
  return last.rfind("image_rect", 0) == 0;
}

CameraInput cameraInput(const sensor_msgs::CameraInfo& given, bool rectified)
{
  // A camera_info without P (all zeros, as some drivers send it) projects with K.
  const sensor_msgs::CameraInfo info = withProjection(given);
  CameraInput in;
  if (rectified)
  {
    in.intrinsics = intrinsicsFromProjection(info);
    in.mode = "rectified image: the features with P";
    return in;
  }
  if (!distorted(info))
  {
    in.intrinsics = intrinsicsFromCameraInfo(info);
    in.mode = "raw image without distortion (D zero): the features with K";
    return in;
  }
  auto model = std::make_shared<image_geometry::PinholeCameraModel>();
  try
  {
    if (!model->fromCameraInfo(info))
      throw std::invalid_argument("camera_info: not a calibrated camera");
  }
  catch (const image_geometry::Exception& e)
  {
    throw std::invalid_argument(std::string("camera_info: D (") + info.distortion_model + "): " + e.what());
  }
  intrinsicsFromCameraInfo(info);  // K must be a camera too
  in.intrinsics = intrinsicsFromProjection(info);
  in.lens = [model](const features::QuadCorners& raw) {
    features::QuadCorners out = raw;
    for (Eigen::Vector2d& c : out)
    {
      const cv::Point2d rectified = model->rectifyPoint(cv::Point2d(c.x(), c.y()));
      c = Eigen::Vector2d(rectified.x, rectified.y);
    }
    return out;
  };
  in.mode = "raw image with distortion (" + info.distortion_model +
            "): its four corners undistorted with K and D into P, the features with P";
  const bool identity_r = info.R == sensor_msgs::CameraInfo::_R_type{ 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
  if (info.distortion_model == "plumb_bob" && info.D.size() == 5 && identity_r)
  {
    LensDistortion d;
    std::copy(info.D.begin(), info.D.end(), d.coefficients.begin());
    try
    {
      in.edge_lens = Lens(intrinsicsFromCameraInfo(info), d, in.intrinsics, "camera_info");
      in.mode = "raw image with distortion (plumb_bob): its edge points undistorted with K and D into P, the "
                "edges fitted straight there, the features with P";
    }
    catch (const std::invalid_argument& e)
    {
      in.mode += std::string(" (not its edges: ") + e.what() + ")";
    }
  }
  return in;
}

bool sameCamera(const sensor_msgs::CameraInfo& a, const sensor_msgs::CameraInfo& b)
{
  return a.K == b.K && a.D == b.D && a.P == b.P && a.distortion_model == b.distortion_model && a.width == b.width &&
         a.height == b.height;
}

}  // namespace fuzzy_visual_servo
