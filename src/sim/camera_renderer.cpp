#include "fuzzy_visual_servo/sim/camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "fuzzy_visual_servo/sim/polygon_rasterizer.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
/// Extra noise samples beyond one frame: the range of the per-frame window offset.
constexpr std::size_t kNoiseSlack = 1u << 16;

void validate(const RenderSettings& s)
{
  const auto finite = [](double v, const char* name) {
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string("RenderSettings.") + name + " must be finite");
  };
  finite(s.background, "background");
  finite(s.foreground, "foreground");
  finite(s.noise_sigma, "noise_sigma");
  finite(s.blur_sigma, "blur_sigma");
  finite(s.vignetting, "vignetting");
  finite(s.full_well, "full_well");
  finite(s.exposure_time, "exposure_time");
  if (!(s.exposure_time >= 0.0 && s.exposure_time <= 1.0))
    throw std::invalid_argument("RenderSettings.exposure_time must be in [0, 1] s");
  if (s.noise_sigma < 0.0)
    throw std::invalid_argument("RenderSettings.noise_sigma must be >= 0");
  if (s.blur_sigma < 0.0)
    throw std::invalid_argument("RenderSettings.blur_sigma must be >= 0");
  if (!(s.vignetting >= 0.0 && s.vignetting < 1.0))
    throw std::invalid_argument("RenderSettings.vignetting must be in [0, 1)");
  if (!(s.full_well == 0.0 || (s.full_well >= 1.0 && s.full_well <= 1e9)))
    throw std::invalid_argument("RenderSettings.full_well must be 0 (no shot noise) or in [1, 1e9] electrons");
}

/// splitmix64: a tiny, well-mixed generator whose sequence is fixed by the standard, unlike the
/// distributions of <random>.
std::uint64_t splitMix64(std::uint64_t* state)
{
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

CameraRenderer::CameraRenderer(const CameraIntrinsics& intrinsics, const RenderSettings& settings,
                               std::uint64_t seed, const LensDistortion& lens)
  : intrinsics_(intrinsics), settings_(settings), seed_(seed), offset_state_(seed), lens_(lens)
{
  if (intrinsics.width <= 0 || intrinsics.height <= 0)
    throw std::invalid_argument("CameraRenderer: CameraIntrinsics width and height must be positive");
  if (!(intrinsics.fx > 0.0) || !(intrinsics.fy > 0.0) || !std::isfinite(intrinsics.fx) ||
      !std::isfinite(intrinsics.fy) || !std::isfinite(intrinsics.cx) || !std::isfinite(intrinsics.cy))
    throw std::invalid_argument("CameraRenderer: CameraIntrinsics fx, fy must be positive and cx, cy finite");
  validate(settings);
  checkLensDistortion(lens, intrinsics, "CameraRenderer: lens");
  coverage_ = cv::Mat::zeros(intrinsics.height, intrinsics.width, CV_32FC1);
  generateUnitNoise();
  rebuildNoisyBackground();
  rebuildVignette();
  if (!lens_.isPinhole())
    buildLensMaps();
}

void CameraRenderer::rebuildVignette()
{
  if (settings_.vignetting == 0.0)
  {
    vignette_.release();
    return;
  }
  const double cx = intrinsics_.cx, cy = intrinsics_.cy;
  const double w = intrinsics_.width - 1.0, h = intrinsics_.height - 1.0;
  const double corner2 = std::max(std::max(cx * cx + cy * cy, (w - cx) * (w - cx) + cy * cy),
                                  std::max(cx * cx + (h - cy) * (h - cy), (w - cx) * (w - cx) + (h - cy) * (h - cy)));
  vignette_.create(intrinsics_.height, intrinsics_.width, CV_32FC1);
  for (int v = 0; v < intrinsics_.height; ++v)
  {
    float* gain = vignette_.ptr<float>(v);
    for (int u = 0; u < intrinsics_.width; ++u)
    {
      const double r2 = (u - cx) * (u - cx) + (v - cy) * (v - cy);
      gain[u] = static_cast<float>(1.0 - settings_.vignetting * r2 / std::max(corner2, 1.0));
    }
  }
}

cv::Mat CameraRenderer::finishFrame(cv::Mat grey, std::size_t offset) const
{
  const int width = intrinsics_.width;
  const int height = intrinsics_.height;
  if (settings_.blur_sigma > 0.0)
    cv::GaussianBlur(grey, grey, cv::Size(), settings_.blur_sigma, settings_.blur_sigma, cv::BORDER_REPLICATE);
  if (!vignette_.empty())
    grey = grey.mul(vignette_);
  if (settings_.full_well > 0.0)
  {
    // Photon noise, std dev sqrt(I * 255 / full_well), from a window of the unit noise apart from
    // the read noise's (another part of the buffer: independent samples).
    const std::size_t shot_offset = (offset + kNoiseSlack / 2) % (kNoiseSlack + 1);
    const cv::Mat unit(height, width, CV_32FC1, const_cast<float*>(unit_noise_.data() + shot_offset));
    cv::Mat level = cv::max(grey, 0.0) * (255.0 / settings_.full_well);
    cv::sqrt(level, level);
    grey += level.mul(unit);
  }
  grey += cv::Mat(height, width, CV_32FC1, const_cast<float*>(noise_.data() + offset));
  cv::Mat image;
  grey.convertTo(image, CV_8UC1);
  return image;
}

void CameraRenderer::buildLensMaps()
{
  const int width = intrinsics_.width;
  const int height = intrinsics_.height;
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(static_cast<std::size_t>(width) * height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      pixels.emplace_back(u, v);
  const std::vector<Eigen::Vector2d> pinhole = Lens(intrinsics_, lens_, intrinsics_, "CameraRenderer").undistort(pixels);
  Eigen::Vector2d low = pinhole.front(), high = pinhole.front();
  for (const Eigen::Vector2d& p : pinhole)
  {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  // Two pixels of margin around what any pixel samples, for the bilinear neighbours.
  canvas_origin_ = Eigen::Vector2i(static_cast<int>(std::floor(low.x())) - 2, static_cast<int>(std::floor(low.y())) - 2);
  canvas_size_ = cv::Size(static_cast<int>(std::ceil(high.x())) + 3 - canvas_origin_.x(),
                          static_cast<int>(std::ceil(high.y())) + 3 - canvas_origin_.y());
  lens_source_x_.create(height, width, CV_32FC1);
  lens_source_y_.create(height, width, CV_32FC1);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
    {
      const Eigen::Vector2d& p = pinhole[static_cast<std::size_t>(v) * width + u];
      lens_source_x_.at<float>(v, u) = static_cast<float>(p.x() - canvas_origin_.x());
      lens_source_y_.at<float>(v, u) = static_cast<float>(p.y() - canvas_origin_.y());
    }
}

cv::Mat CameraRenderer::renderThroughLens(const std::vector<std::vector<Eigen::Vector2d>>& polygons,
                                          std::size_t offset) const
{
  cv::Mat canvas = cv::Mat::zeros(canvas_size_, CV_32FC1);
  const float weight = 1.0f / static_cast<float>(polygons.size());
  for (const std::vector<Eigen::Vector2d>& polygon : polygons)
  {
    if (polygon.empty())
      continue;
    std::vector<Eigen::Vector2d> local;
    local.reserve(polygon.size());
    for (const Eigen::Vector2d& p : polygon)
      local.push_back(p - canvas_origin_.cast<double>());
    addConvexPolygonCoverage(local, weight, canvas);
  }
  cv::Mat coverage;
  cv::remap(canvas, coverage, lens_source_x_, lens_source_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0.0));
  cv::Mat grey = coverage * (settings_.foreground - settings_.background) + settings_.background;
  return finishFrame(grey, offset);
}

void CameraRenderer::setSettings(const RenderSettings& settings)
{
  validate(settings);
  const bool noise_changed =
      settings.noise_sigma != settings_.noise_sigma || settings.background != settings_.background;
  const bool vignette_changed = settings.vignetting != settings_.vignetting;
  settings_ = settings;
  if (noise_changed)
    rebuildNoisyBackground();
  if (vignette_changed)
    rebuildVignette();
}

void CameraRenderer::reseed(std::uint64_t seed)
{
  offset_state_ = seed;
  if (seed == seed_)
    return;
  seed_ = seed;
  generateUnitNoise();
  rebuildNoisyBackground();
}

void CameraRenderer::generateUnitNoise()
{
  const std::size_t frame = static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height;
  unit_noise_.resize(frame + kNoiseSlack);
  cv::Mat view(1, static_cast<int>(unit_noise_.size()), CV_32FC1, unit_noise_.data());
  cv::RNG rng(seed_);
  rng.fill(view, cv::RNG::NORMAL, 0.0, 1.0);
}

void CameraRenderer::rebuildNoisyBackground()
{
  const float sigma = static_cast<float>(settings_.noise_sigma);
  const float background = static_cast<float>(settings_.background);
  noise_.resize(unit_noise_.size());
  noisy_background_.resize(unit_noise_.size());
  for (std::size_t i = 0; i < unit_noise_.size(); ++i)
  {
    noise_[i] = sigma * unit_noise_[i];
    // Same float expression as the polygon loop in render(), with zero coverage, so that a pixel
    // the polygon does not touch gets the same grey level on either path.
    noisy_background_[i] = cv::saturate_cast<std::uint8_t>(background + noise_[i]);
  }
}

std::size_t CameraRenderer::nextOffset()
{
  return static_cast<std::size_t>(splitMix64(&offset_state_) % (kNoiseSlack + 1));
}

std::vector<Eigen::Vector2d> CameraRenderer::projectClipped(const std::vector<Eigen::Vector3d>& corners) const
{
  for (const auto& c : corners)
    if (!c.allFinite())
      throw std::invalid_argument("CameraRenderer::render: corner is not finite");
  // Sutherland–Hodgman against z >= kNearPlane: the part behind the camera has no image.
  std::vector<Eigen::Vector3d> front;
  front.reserve(corners.size() + 1);
  const std::size_t n = corners.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector3d& a = corners[i];
    const Eigen::Vector3d& b = corners[(i + 1) % n];
    const double da = a.z() - kNearPlane;
    const double db = b.z() - kNearPlane;
    if (da >= 0.0)
      front.push_back(a);
    if ((da >= 0.0) != (db >= 0.0))
    {
      Eigen::Vector3d p = a + (da / (da - db)) * (b - a);
      p.z() = kNearPlane;
      front.push_back(p);
    }
  }
  std::vector<Eigen::Vector2d> pixels;
  if (front.size() < 3)
    return pixels;
  pixels.reserve(front.size());
  for (const auto& p : front)
    pixels.emplace_back(intrinsics_.cx + intrinsics_.fx * p.x() / p.z(),
                        intrinsics_.cy + intrinsics_.fy * p.y() / p.z());
  return pixels;
}

cv::Mat CameraRenderer::renderExposure(const std::vector<std::vector<Eigen::Vector3d>>& views_in_camera)
{
  if (views_in_camera.empty())
    throw std::invalid_argument("CameraRenderer::renderExposure: no view");
  if (views_in_camera.size() == 1)
    return render(views_in_camera.front());
  std::vector<std::vector<Eigen::Vector2d>> polygons;
  polygons.reserve(views_in_camera.size());
  for (const std::vector<Eigen::Vector3d>& view : views_in_camera)
    polygons.push_back(projectClipped(view));
  return renderCoverage(polygons, nextOffset());
}

cv::Mat CameraRenderer::renderCoverage(const std::vector<std::vector<Eigen::Vector2d>>& polygons,
                                       std::size_t offset) const
{
  if (!lens_.isPinhole())
    return renderThroughLens(polygons, offset);
  const float background = static_cast<float>(settings_.background);
  const float share = static_cast<float>((settings_.foreground - settings_.background) / double(polygons.size()));
  cv::Mat canvas(intrinsics_.height, intrinsics_.width, CV_32FC1, cv::Scalar(background));
  for (const std::vector<Eigen::Vector2d>& polygon : polygons)
    if (!polygon.empty())
      addConvexPolygonCoverage(polygon, share, canvas);
  return finishFrame(canvas, offset);
}

cv::Mat CameraRenderer::render(const std::vector<Eigen::Vector3d>& corners_in_camera)
{
  const std::vector<Eigen::Vector2d> polygon = projectClipped(corners_in_camera);
  const std::size_t offset = nextOffset();
  const int width = intrinsics_.width;
  const int height = intrinsics_.height;
  float* noise = noise_.data() + offset;
  // A lens, blur (which mixes every pixel with its neighbours), vignetting and shot noise (which
  // change the background too): the cheap bounding-box path below does not apply.
  if (!lens_.isPinhole() || settings_.blur_sigma > 0.0 || !vignette_.empty() || settings_.full_well > 0.0)
    return renderCoverage({ polygon }, offset);
  const float background = static_cast<float>(settings_.background);
  const float contrast = static_cast<float>(settings_.foreground - settings_.background);
  cv::Mat image(height, width, CV_8UC1);

  std::memcpy(image.data, noisy_background_.data() + offset, static_cast<std::size_t>(width) * height);
  if (polygon.empty())
    return image;

  double x_min = polygon[0].x(), x_max = x_min, y_min = polygon[0].y(), y_max = y_min;
  for (const auto& p : polygon)
  {
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    y_min = std::min(y_min, p.y());
    y_max = std::max(y_max, p.y());
  }
  const int u0 = static_cast<int>(std::max(0.0, std::floor(x_min + 0.5)));
  const int v0 = static_cast<int>(std::max(0.0, std::floor(y_min + 0.5)));
  const int u1 = static_cast<int>(std::min(width - 1.0, std::floor(x_max + 0.5)));
  const int v1 = static_cast<int>(std::min(height - 1.0, std::floor(y_max + 0.5)));
  if (u1 < u0 || v1 < v0)
    return image;

  cv::Mat box = coverage_(cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1));
  std::vector<Eigen::Vector2d> local;
  local.reserve(polygon.size());
  for (const auto& p : polygon)
    local.emplace_back(p.x() - u0, p.y() - v0);
  addConvexPolygonCoverage(local, 1.0f, box);

  for (int v = v0; v <= v1; ++v)
  {
    float* cover = box.ptr<float>(v - v0);
    std::uint8_t* out = image.ptr<std::uint8_t>(v);
    const float* n = noise + static_cast<std::size_t>(v) * width;
    for (int u = u0; u <= u1; ++u)
    {
      float& c = cover[u - u0];
      if (c != 0.0f)
      {
        out[u] = cv::saturate_cast<std::uint8_t>(background + c * contrast + n[u]);
        c = 0.0f;
      }
    }
  }
  return image;
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
