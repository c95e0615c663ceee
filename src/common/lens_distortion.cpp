#include "fuzzy_visual_servo/common/lens_distortion.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>


namespace fuzzy_visual_servo
{
namespace
{
/// The Brown–Conrady model's terms at a point (x, y) of the normalised plane: the point is
/// imaged at radial * (x, y) + tangential.
struct ModelTerms
{
  double radial = 1.0;
  Eigen::Vector2d tangential = Eigen::Vector2d::Zero();
};

ModelTerms termsAt(const LensDistortion& lens, double x, double y)
{
  const auto& [k1, k2, p1, p2, k3] = lens.coefficients;
  const double r2 = x * x + y * y;
  return { 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3)),
           Eigen::Vector2d(2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x), p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y) };
}
}  // namespace

bool LensDistortion::isPinhole() const
{
  return std::all_of(coefficients.begin(), coefficients.end(), [](double c) { return c == 0.0; });
}

Eigen::Vector2d LensDistortion::distort(const Eigen::Vector2d& p) const
{
  const ModelTerms t = termsAt(*this, p.x(), p.y());
  return t.radial * p + t.tangential;
}

std::string describeDistortion(const LensDistortion& lens)
{
  static const char* const kNames[] = { "k1", "k2", "p1", "p2", "k3" };
  std::ostringstream s;
  for (std::size_t i = 0; i < lens.coefficients.size(); ++i)
    s << (i ? ", " : "") << kNames[i] << " " << lens.coefficients[i];
  return s.str();
}

void checkLensDistortion(const LensDistortion& lens, const CameraIntrinsics& camera, const std::string& what)
{
  for (double c : lens.coefficients)
    if (!std::isfinite(c))
      throw std::invalid_argument(what + ": " + describeDistortion(lens) + ": every coefficient must be finite");
  const auto& [k1, k2, p1, p2, k3] = lens.coefficients;
  if (std::abs(p1) > 0.05 || std::abs(p2) > 0.05)
    throw std::invalid_argument(what + ": " + describeDistortion(lens) +
                                ": tangential p1, p2 beyond +-0.05 are no lens this package models");
  // The farthest image corner from the principal point, in the normalised plane.
  const double dx = std::max(camera.cx + 0.5, camera.width - 0.5 - camera.cx) / camera.fx;
  const double dy = std::max(camera.cy + 0.5, camera.height - 0.5 - camera.cy) / camera.fy;
  const double r_max = 1.5 * std::hypot(dx, dy);
  constexpr int kSteps = 400;
  for (int i = 0; i <= kSteps; ++i)
  {
    const double r = r_max * i / kSteps;
    const double r2 = r * r;
    const double slope = 1.0 + r2 * (3.0 * k1 + r2 * (5.0 * k2 + r2 * 7.0 * k3));
    if (!(slope > 0.2))
    {
      std::ostringstream s;
      s << what << ": " << describeDistortion(lens) << ": the lens folds the image over itself at " << r
        << " of the normalised plane (the " << camera.width << " x " << camera.height
        << " px camera's corners are at " << r_max / 1.5 << "): no single undistortion";
      throw std::invalid_argument(s.str());
    }
  }
}

Lens::Lens(const CameraIntrinsics& raw, const LensDistortion& distortion, const CameraIntrinsics& rectified,
           const std::string& what)
  : raw_(raw), distortion_(distortion), rectified_(rectified)
{
  checkIntrinsics(raw, what + ": K");
  checkIntrinsics(rectified, what + ": P");
  checkLensDistortion(distortion, raw, what + ": D");
}

std::vector<Eigen::Vector2d> Lens::undistort(const std::vector<Eigen::Vector2d>& image) const
{
  // The point of the normalised plane the model images at (xd, yd), by Newton's method on the
  // model with its Jacobian: from the image point, 3-4 steps to 1e-14 where cv::undistortPoints'
  // fixed point (each step shrinking the error by ~3 |k1| r^2, to 0.3 at the image's corners)
  // needs all kUndistortIterations; written out, as OpenCV costs about 14 ns per point and
  // iteration. The detector undistorts some 36 points a frame (bench_features).
  // LensUndistortion.IsOpenCvsUndistortPoints checks it against OpenCV's, iterated to 1e-15.
  const auto& [k1, k2, p1, p2, k3] = distortion_.coefficients;
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(image.size());
  for (const Eigen::Vector2d& q : image)
  {
    const double xd = (q.x() - raw_.cx) / raw_.fx, yd = (q.y() - raw_.cy) / raw_.fy;
    double x = xd, y = yd;
    for (int i = 0; i < kUndistortIterations; ++i)
    {
      const ModelTerms t = termsAt(distortion_, x, y);
      const double r2 = x * x + y * y;
      // d(radial)/d(r^2) * 2: the radial factor's derivative is this times (x, y).
      const double slope = 2.0 * k1 + r2 * (4.0 * k2 + r2 * 6.0 * k3);
      const double jxx = t.radial + slope * x * x + 2.0 * p1 * y + 6.0 * p2 * x;
      const double jyy = t.radial + slope * y * y + 6.0 * p1 * y + 2.0 * p2 * x;
      const double jxy = slope * x * y + 2.0 * p1 * x + 2.0 * p2 * y;  // both off-diagonal terms
      const double ex = t.radial * x + t.tangential.x() - xd, ey = t.radial * y + t.tangential.y() - yd;
      const double det = jxx * jyy - jxy * jxy;
      // checkLensDistortion() keeps the model one to one over the image, so det > 0 there.
      const double dx = (jyy * ex - jxy * ey) / det, dy = (jxx * ey - jxy * ex) / det;
      x -= dx;
      y -= dy;
      if (std::abs(dx) + std::abs(dy) < 1e-14)
        break;
    }
    pixels.emplace_back(rectified_.cx + rectified_.fx * x, rectified_.cy + rectified_.fy * y);
  }
  return pixels;
}

std::optional<Lens> lensOf(const CameraIntrinsics& camera, const LensDistortion& distortion)
{
  if (distortion.isPinhole())
    return std::nullopt;
  return Lens(camera, distortion, camera);
}

Eigen::Vector2d Lens::distort(const Eigen::Vector2d& rectified) const
{
  const Eigen::Vector2d normalised((rectified.x() - rectified_.cx) / rectified_.fx,
                                   (rectified.y() - rectified_.cy) / rectified_.fy);
  const Eigen::Vector2d d = distortion_.distort(normalised);
  return { raw_.cx + raw_.fx * d.x(), raw_.cy + raw_.fy * d.y() };
}

}  // namespace fuzzy_visual_servo
