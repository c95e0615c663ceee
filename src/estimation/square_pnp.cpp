#include "fuzzy_visual_servo/estimation/square_pnp.h"

#include <stdexcept>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace fuzzy_visual_servo
{
namespace estimation
{
std::array<Eigen::Vector3d, 4> squareCorners(double side)
{
  const double h = 0.5 * side;
  return { Eigen::Vector3d(-h, -h, 0.0), Eigen::Vector3d(h, -h, 0.0), Eigen::Vector3d(-h, h, 0.0),
           Eigen::Vector3d(h, h, 0.0) };
}

Eigen::Isometry3d squarePoseFromCorners(const features::QuadFeatures& f, double side)
{
  if (!f.valid || !(f.fx > 0.0) || !(f.fy > 0.0))
    throw std::invalid_argument("squarePoseFromCorners: no valid corners with intrinsics");
  // SOLVEPNP_IPPE_SQUARE wants the model points (-h, h), (h, h), (h, -h), (-h, -h), z = 0. In our
  // object frame (y down) these are bottom-left, bottom-right, top-right, top-left: the features'
  // corners 3, 4, 2, 1, and the pose comes out in our frame. (The same model in a y-up frame,
  // corners 1, 2, 4, 3, then flipped, is the same problem on paper, but IPPE then picks the wrong
  // one of the two planar solutions on some pitched views: 12.3 deg of pitch error at worst over
  // estimator_accuracy's views, against 0.86 deg this way.)
  const double h = 0.5 * side;
  const std::vector<cv::Point3d> model = { { -h, h, 0.0 }, { h, h, 0.0 }, { h, -h, 0.0 }, { -h, -h, 0.0 } };
  std::vector<cv::Point2d> image;
  for (std::size_t i : { 2, 3, 1, 0 })
    image.emplace_back(f.corners[i].x(), f.corners[i].y());
  const cv::Matx33d k(f.fx, 0.0, f.cx, 0.0, f.fy, f.cy, 0.0, 0.0, 1.0);
  cv::Vec3d rvec, tvec;
  if (!cv::solvePnP(model, image, k, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE))
    throw std::invalid_argument("squarePoseFromCorners: solvePnP found no pose");
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      pose.linear()(i, j) = r(i, j);
  pose.translation() = Eigen::Vector3d(tvec[0], tvec[1], tvec[2]);
  return pose;
}

}  // namespace estimation
}  // namespace fuzzy_visual_servo
