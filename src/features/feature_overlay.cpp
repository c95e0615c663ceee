#include "fuzzy_visual_servo/features/feature_overlay.h"

#include <string>

#include <opencv2/imgproc.hpp>

namespace fuzzy_visual_servo
{
namespace features
{
namespace
{
cv::Point2d toCv(const Eigen::Vector2d& p)
{
  return cv::Point2d(p.x(), p.y());
}

/// Line through a and b, clipped to the image; drawn with 4 bits of sub-pixel precision.
void drawExtendedLine(cv::Mat& canvas, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const cv::Scalar& colour)
{
  const Eigen::Vector2d d = (b - a).normalized() * double(canvas.cols + canvas.rows);
  cv::Point p0 = toCv((a - d) * 16.0), p1 = toCv((b + d) * 16.0);
  if (cv::clipLine(cv::Size(canvas.cols * 16, canvas.rows * 16), p0, p1))
    cv::line(canvas, p0, p1, colour, 1, cv::LINE_AA, 4);
}

void drawVanishingDirection(cv::Mat& canvas, const Eigen::Vector2d& centre, const Eigen::Vector3d& v,
                            const cv::Scalar& colour)
{
  // Toward a finite point, or along the common direction of parallel edges.
  Eigen::Vector2d direction = v.head<2>();
  if (v.z() != 0.0)
    direction = direction / v.z() - centre;
  if (direction.norm() < 1e-9)
    return;
  direction = direction.normalized() * 40.0;
  cv::arrowedLine(canvas, toCv(centre), toCv(centre + direction), colour, 1, cv::LINE_AA, 0, 0.2);
}
}  // namespace

cv::Mat drawFeatureOverlay(const cv::Mat& image, const QuadFeatures& f)
{
  cv::Mat canvas;
  if (image.channels() == 1)
    cv::cvtColor(image, canvas, cv::COLOR_GRAY2BGR);
  else
    canvas = image.clone();
  if (!f.valid)
  {
    cv::putText(canvas, f.reason, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 255), 1,
                cv::LINE_AA);
    return canvas;
  }
  const auto& c = f.corners;
  const cv::Scalar edge_colour(0, 200, 255), vp_colour(255, 128, 0), corner_colour(0, 255, 0);
  drawExtendedLine(canvas, c[0], c[1], edge_colour);
  drawExtendedLine(canvas, c[2], c[3], edge_colour);
  drawExtendedLine(canvas, c[0], c[2], edge_colour);
  drawExtendedLine(canvas, c[1], c[3], edge_colour);
  for (std::size_t i = 0; i < 4; ++i)
  {
    cv::circle(canvas, toCv(c[i] * 16.0), 3 * 16, corner_colour, 1, cv::LINE_AA, 4);
    cv::putText(canvas, std::to_string(i + 1), toCv(c[i]) + cv::Point2d(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                corner_colour, 1, cv::LINE_AA);
  }
  const Eigen::Vector2d& centre = f.centre;
  cv::drawMarker(canvas, toCv(centre), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 10, 1, cv::LINE_AA);
  drawVanishingDirection(canvas, centre, f.vanishing_point_12_34, vp_colour);
  drawVanishingDirection(canvas, centre, f.vanishing_point_13_24, vp_colour);
  return canvas;
}

}  // namespace features
}  // namespace fuzzy_visual_servo
