#ifndef FUZZY_VISUAL_SERVO_SIM_CAMERA_RENDERER_H
#define FUZZY_VISUAL_SERVO_SIM_CAMERA_RENDERER_H

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/common/lens_distortion.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// How the synthetic B/W camera turns the scene into grey levels.
struct RenderSettings
{
  double background = 20.0;   ///< [grey level]
  double foreground = 235.0;  ///< [grey level]
  double noise_sigma = 2.0;   ///< additive Gaussian noise std dev (read noise) [grey level]
  double blur_sigma = 0.0;    ///< optional Gaussian blur [px], 0 = off
  /// Vignetting: the light falls off toward the image corners as gain 1 - vignetting (r / r_c)^2,
  /// r the distance from the principal point, r_c that of the farthest image corner [1]; in
  /// [0, 1), 0 = off.
  double vignetting = 0.0;
  /// Shot noise: the electrons a pixel at grey level 255 collected; a pixel at level I then has
  /// a photon noise of std dev sqrt(I * 255 / full_well) [grey level], besides noise_sigma.
  /// 0 = off, else in [1, 1e9].
  double full_well = 0.0;
  /// Exposure time: the square moves during it, and the image is the mean of the views over it
  /// (ScaraSimulator renders kExposureSubframes of them) [s]; 0 = an instant. In [0, 1].
  double exposure_time = 0.0;
};

/// Camera that images one planar convex polygon (the white square) on a uniform background;
/// pixel (u, v) covers [u-0.5, u+0.5] x [v-0.5, v+0.5]. A pinhole by default; with a
/// LensDistortion, each pixel shows what the pinhole would have shown where the lens's model
/// sends it back (Lens::undistort() into K), sampled bilinearly from the pinhole's exact coverage, so
/// that straight edges bow as the lens bows them.
///
/// Noise is cheap by construction: a buffer of Gaussian samples is drawn once from the seed and
/// every frame adds a window of it that starts at a pseudo-random offset, so a frame costs one
/// copy of a pre-noised background plus work proportional to the polygon's bounding box (with
/// blur, vignetting and shot noise off, and no lens). Not thread-safe: one renderer per thread.
class CameraRenderer
{
public:
  /// Polygons are clipped at this depth in front of the optical centre [m].
  static constexpr double kNearPlane = 1e-3;

  /// @throws std::invalid_argument for a non-positive image size or focal length, bad settings,
  ///         or a lens checkLensDistortion() refuses.
  CameraRenderer(const CameraIntrinsics& intrinsics, const RenderSettings& settings, std::uint64_t seed,
                 const LensDistortion& lens = LensDistortion());

  /// Renders a planar convex polygon whose corners are given in the camera optical frame [m]
  /// (REP 103: z forward, x right, y down) into a mono8 image of intrinsics.width x height. The
  /// polygon is clipped at the near plane (nothing drawn when it is wholly behind the camera),
  /// anti-aliased with exact coverage, then blurred, then noised. The same seed and the same
  /// sequence of calls give identical images.
  /// @throws std::invalid_argument if a corner is not finite.
  cv::Mat render(const std::vector<Eigen::Vector3d>& corners_in_camera);

  /// The same for an exposure during which the polygon moves: the mean of the coverage of each
  /// view (equal weights), then blurred, vignetted and noised once. One view is render().
  /// @throws std::invalid_argument if there is no view or a corner is not finite.
  cv::Mat renderExposure(const std::vector<std::vector<Eigen::Vector3d>>& views_in_camera);

  /// @throws std::invalid_argument for non-finite values or negative sigmas.
  void setSettings(const RenderSettings& settings);
  const RenderSettings& settings() const { return settings_; }

  /// Restarts the noise sequence as if the renderer had just been built with this seed.
  void reseed(std::uint64_t seed);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const LensDistortion& lens() const { return lens_; }

  /// The polygon clipped at the near plane and projected to pixels [px]; empty when nothing of it
  /// is in front of the camera.
  std::vector<Eigen::Vector2d> projectClipped(const std::vector<Eigen::Vector3d>& corners_in_camera) const;

private:
  void generateUnitNoise();
  /// For a lens: where each pixel's content lies on the pinhole canvas (lens_source_x_/y_).
  void buildLensMaps();
  /// The pinhole coverage of `polygon` (pinhole pixels) seen through the lens, background and
  /// contrast applied, then blurred and noised.
  cv::Mat renderThroughLens(const std::vector<std::vector<Eigen::Vector2d>>& polygons, std::size_t offset) const;
  /// The frame of one or more views' polygons (pinhole pixels), each with an equal share of the
  /// contrast, on the full-frame float path (through the lens where there is one).
  cv::Mat renderCoverage(const std::vector<std::vector<Eigen::Vector2d>>& polygons, std::size_t offset) const;
  /// A frame in float grey levels, as the optics deliver it, to mono8: blurred, vignetted, shot
  /// noise and read noise added (the noise windows at `offset`).
  cv::Mat finishFrame(cv::Mat grey, std::size_t offset) const;
  void rebuildVignette();
  void rebuildNoisyBackground();
  std::size_t nextOffset();

  CameraIntrinsics intrinsics_;
  RenderSettings settings_;
  std::uint64_t seed_;
  std::uint64_t offset_state_;
  std::vector<float> unit_noise_;         ///< N(0, 1) samples, the frame size plus a slack
  std::vector<float> noise_;              ///< unit_noise_ * noise_sigma [grey level]
  std::vector<std::uint8_t> noisy_background_;  ///< saturate(background + noise_)
  cv::Mat coverage_;                      ///< CV_32FC1 scratch, all zero between calls
  LensDistortion lens_;
  /// For a lens: the pinhole canvas's position in pinhole pixels and size, and for each pixel of
  /// the image the canvas coordinates of the point the lens images there (CV_32FC1 each).
  Eigen::Vector2i canvas_origin_ = Eigen::Vector2i::Zero();
  cv::Size canvas_size_;
  cv::Mat lens_source_x_, lens_source_y_;
  cv::Mat vignette_;  ///< CV_32FC1 gain per pixel, empty when vignetting is off
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_CAMERA_RENDERER_H
