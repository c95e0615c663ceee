#include "render_support.h"

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "fuzzy_visual_servo/sim/polygon_rasterizer.h"

namespace fuzzy_visual_servo
{
namespace test
{
namespace
{
std::vector<cv::Point2d> project(const SquarePose& pose, const CameraIntrinsics& k,
                                 const std::vector<cv::Point3d>& object_points)
{
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(-pose.yaw, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(pose.pitch, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(pose.roll, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  cv::Mat r_cv, rvec;
  cv::eigen2cv(r, r_cv);
  cv::Rodrigues(r_cv, rvec);
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << pose.centre.x(), pose.centre.y(), pose.centre.z());
  const cv::Mat camera = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<cv::Point2d> image_points;
  cv::projectPoints(object_points, rvec, tvec, camera, cv::noArray(), image_points);
  return image_points;
}
}  // namespace

std::array<Eigen::Vector2d, 4> projectCorners(const SquarePose& pose, const CameraIntrinsics& k)
{
  const double h = 0.5 * pose.side;
  const auto p = project(pose, k, { { -h, -h, 0 }, { h, -h, 0 }, { -h, h, 0 }, { h, h, 0 } });
  std::array<Eigen::Vector2d, 4> corners;
  for (std::size_t i = 0; i < 4; ++i)
    corners[i] = Eigen::Vector2d(p[i].x, p[i].y);
  return corners;
}

Eigen::Vector2d projectCentre(const SquarePose& pose, const CameraIntrinsics& k)
{
  const auto p = project(pose, k, { { 0, 0, 0 } });
  return Eigen::Vector2d(p[0].x, p[0].y);
}

cv::Mat renderSquare(const SquarePose& pose, const CameraIntrinsics& k, const RenderOptions& options)
{
  const auto c = projectCorners(pose, k);
  cv::Mat canvas(k.height, k.width, CV_32FC1, cv::Scalar(options.background));
  sim::addConvexPolygonCoverage({ c[0], c[1], c[3], c[2] }, float(options.foreground - options.background), canvas);
  if (options.noise_sigma > 0.0)
  {
    cv::Mat noise(canvas.size(), CV_32FC1);
    cv::RNG rng(options.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    canvas += noise;
  }
  cv::Mat image;
  canvas.convertTo(image, CV_8UC1);
  return image;
}

}  // namespace test
}  // namespace fuzzy_visual_servo
