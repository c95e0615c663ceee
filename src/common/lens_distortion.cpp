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
  // cv::undistortPoints' own fixed point (its cvUndistortPointsInternal, R the identity),
  // written out: through OpenCV it costs about 14 ns per point and iteration, which made the
  // detector's edge points 2.5 times the cost of the whole extraction (bench_features).
  // LensUndistortion.IsOpenCvsUndistortPoints checks the two agree.
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(image.size());
  for (const Eigen::Vector2d& q : image)
  {
    const double xd = (q.x() - raw_.cx) / raw_.fx, yd = (q.y() - raw_.cy) / raw_.fy;
    double x = xd, y = yd;
    for (int i = 0; i < kUndistortIterations; ++i)
    {
      // The model's terms at the estimate, solved for the point they image at (xd, yd).
      const ModelTerms t = termsAt(distortion_, x, y);
      const double inverse_radial = 1.0 / t.radial;
      const double next_x = (xd - t.tangential.x()) * inverse_radial, next_y = (yd - t.tangential.y()) * inverse_radial;
      const bool settled = std::abs(next_x - x) + std::abs(next_y - y) < 1e-14;
      x = next_x;
      y = next_y;
      if (settled)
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
