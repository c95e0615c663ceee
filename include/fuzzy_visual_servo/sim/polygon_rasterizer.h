#ifndef FUZZY_VISUAL_SERVO_SIM_POLYGON_RASTERIZER_H
#define FUZZY_VISUAL_SERVO_SIM_POLYGON_RASTERIZER_H

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace fuzzy_visual_servo
{
namespace sim
{
/// Adds value * (exact fraction of each pixel's area covered by the convex polygon) to a CV_32FC1
/// image. Polygon in pixel coordinates [px], either orientation; pixel (u, v) covers
/// [u-0.5, u+0.5] x [v-0.5, v+0.5]; the polygon is clipped at the image border. Fewer than three
/// vertices, or a polygon of zero area, add nothing.
/// @throws std::invalid_argument if the image is not CV_32FC1 or a vertex is not finite.
void addConvexPolygonCoverage(const std::vector<Eigen::Vector2d>& polygon, float value, cv::Mat& image);

/// Area of a simple polygon (shoelace formula), either orientation [px^2].
double polygonArea(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_POLYGON_RASTERIZER_H
