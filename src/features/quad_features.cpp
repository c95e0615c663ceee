#include "fuzzy_visual_servo/features/quad_features.h"

#include <cmath>

#include <Eigen/Geometry>

namespace fuzzy_visual_servo
{
namespace features
{
namespace
{
Eigen::Vector3d homogeneous(const Eigen::Vector2d& p)
{
  return Eigen::Vector3d(p.x(), p.y(), 1.0);
}

/// Line through two points, or point where two lines meet, in homogeneous coordinates.
Eigen::Vector3d join(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  return a.cross(b).normalized();
}

/// Signed distance from `centre` to the vanishing point `v` along one image axis (F4 or F5),
/// and its continuous inverse scale / distance. The inverse is well defined through parallel
/// edges (v at infinity), where the distance itself is replaced by the paper's sentinel.
bool vanishingFeature(const Eigen::Vector3d& v, int axis, double centre, double scale, double* feature,
                      double* inverse)
{
  const double numerator = v[axis] - centre * v.z();
  if (std::abs(numerator) < 1e-12)
    return false;  // the vanishing point lies on the centre: not a view of a convex planar quad
  *inverse = scale * v.z() / numerator;
  if (std::abs(v.z()) * kParallelEdgesSentinel <= std::abs(numerator))
    *feature = v.z() == 0.0 ? kParallelEdgesSentinel : std::copysign(kParallelEdgesSentinel, numerator / v.z());
  else
    *feature = numerator / v.z();
  return true;
}
}  // namespace

QuadFeatures invalidFeatures(const std::string& reason, const CameraIntrinsics& k)
{
  QuadFeatures f;
  f.reason = reason;
  f.fx = k.fx;
  f.fy = k.fy;
  f.cx = k.cx;
  f.cy = k.cy;
  return f;
}

QuadFeatures computeImageFeatures(const QuadCorners& c, const CameraIntrinsics& k)
{
  QuadFeatures f = invalidFeatures("", k);
  f.corners = c;
  // Work relative to the principal point: better conditioned, and the frame F1, F2 live in.
  const Eigen::Vector2d pp(k.cx, k.cy);
  std::array<Eigen::Vector3d, 4> p;
  for (std::size_t i = 0; i < 4; ++i)
    p[i] = homogeneous(c[i] - pp);

  // F3: shoelace area of the outline 1-2-4-3 (the printed product is zero for a rectangle).
  const Eigen::Vector2d& a = c[0];
  const Eigen::Vector2d& b = c[1];
  const Eigen::Vector2d& d = c[3];
  const Eigen::Vector2d& e = c[2];
  f.f3 = 0.5 * std::abs((a.x() * b.y() - b.x() * a.y()) + (b.x() * d.y() - d.x() * b.y()) +
                        (d.x() * e.y() - e.x() * d.y()) + (e.x() * a.y() - a.x() * e.y()));
  if (!(f.f3 > 1e-9))
  {
    f.reason = "degenerate_quadrilateral: zero area";
    return f;
  }

  // F1, F2: the image of the square's centre, where the diagonals 1-4 and 2-3 cross; this is
  // the point Eq. (13)/(14) needs and equals the printed corner mean for fronto-parallel views.
  const Eigen::Vector3d centre = join(join(p[0], p[3]), join(p[1], p[2]));
  if (std::abs(centre.z()) < 1e-12)
  {
    f.reason = "degenerate_quadrilateral: diagonals do not cross";
    return f;
  }
  f.f1 = centre.x() / centre.z();
  f.f2 = centre.y() / centre.z();
  f.centre = Eigen::Vector2d(f.f1, f.f2) + pp;

  // F4: l12 ∩ l34 (top and bottom edges) in x; F5: l13 ∩ l24 (left and right edges) in y.
  const Eigen::Vector3d v1234 = join(join(p[0], p[1]), join(p[2], p[3]));
  const Eigen::Vector3d v1324 = join(join(p[0], p[2]), join(p[1], p[3]));
  if (!vanishingFeature(v1234, 0, f.f1, k.fx, &f.f4, &f.f4_inverse) ||
      !vanishingFeature(v1324, 1, f.f2, k.fy, &f.f5, &f.f5_inverse))
  {
    f.reason = "degenerate_quadrilateral: vanishing point on the centre";
    return f;
  }
  // Report vanishing points in absolute pixels: (x + cx w, y + cy w, w), renormalised.
  const auto absolute = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(v.x() + k.cx * v.z(), v.y() + k.cy * v.z(), v.z()).normalized();
  };
  f.vanishing_point_12_34 = absolute(v1234);
  f.vanishing_point_13_24 = absolute(v1324);

  // F6: direction from the left edge's midpoint to the right edge's midpoint (zero for an
  // upright square, positive clockwise on screen as image y points down), in normalised image
  // coordinates, so that a camera with fx != fy does not see a roll where there is none.
  f.f6 = std::atan2(((c[1].y() + c[3].y()) - (c[0].y() + c[2].y())) / k.fy,
                    ((c[1].x() + c[3].x()) - (c[0].x() + c[2].x())) / k.fx);
  for (double v : { f.f1, f.f2, f.f3, f.f4, f.f5, f.f6, f.f4_inverse, f.f5_inverse })
    if (!std::isfinite(v))
    {
      f.reason = "degenerate_quadrilateral: features not finite (corners or intrinsics not finite?)";
      return f;
    }
  f.valid = true;
  return f;
}

}  // namespace features
}  // namespace fuzzy_visual_servo
