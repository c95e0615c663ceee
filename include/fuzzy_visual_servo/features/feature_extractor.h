#ifndef FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H
#define FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H

#include <functional>
#include <optional>
#include <utility>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/common/lens_distortion.h"
#include "fuzzy_visual_servo/features/quad_detector.h"
#include "fuzzy_visual_servo/features/quad_features.h"

namespace fuzzy_visual_servo
{
namespace features
{
/// The smallest ratio sqrt(fx fy) / sqrt(fx_ref fy_ref) of a camera to the tables' reference
/// camera that FeatureExtractor serves: below it the square covers less than a quarter of the
/// pixels it covered when the tables were calibrated, coarser than their area resolution.
constexpr double kMinReferenceScale = 0.5;

/// The corners of `camera`'s image as `reference` would have imaged the same rays (the same
/// normalised image coordinates (u - cx) / fx, (v - cy) / fy), in its pixels.
QuadCorners toReferencePixels(const QuadCorners& corners, const CameraIntrinsics& camera,
                              const CameraIntrinsics& reference);

/// Detection followed by computeImageFeatures(); invalid detections carry the detector's reason.
///
/// With a reference camera (the one the rule tables and learned trajectories were made with,
/// estimation::calibratedCamera()), the features are measured in its pixels: the corners found
/// in this camera's image are mapped to the reference camera's pixels through the normalised
/// image plane (toReferencePixels()) before Eq. (1), and the features record the reference
/// intrinsics. Everything downstream (the estimator's F3 -> Z rules, the trajectories F3^R, the
/// FMFNN keys) then sees the camera the tables were made for (docs/paper_notes.md, "Tables that
/// travel between cameras").
class FeatureExtractor
{
public:
  /// @param reference the tables' camera; none (or the camera itself): the camera's own pixels
  /// @throws std::invalid_argument for intrinsics that are not finite with fx, fy > 0, and for
  ///         a camera coarser than kMinReferenceScale of the reference, naming both.
  FeatureExtractor(const QuadDetectorConfig& config, const CameraIntrinsics& camera,
                   const std::optional<CameraIntrinsics>& reference = std::nullopt);
  /// Never throws for any image: what is no view of the square is valid == false with a reason.
  QuadFeatures extract(const cv::Mat& image) const;
  /// Eq. (1) of corners detected in this camera's image, in the features' pixels.
  QuadFeatures featuresOf(const QuadCorners& detected) const;
  /// The same of a detection, with kOverExposedMessage as the reason of an over-exposed square.
  QuadFeatures featuresOf(const QuadDetection& detection) const;
  const QuadDetector& detector() const { return detector_; }
  /// The intrinsics the features are measured in: the reference camera's where one is set.
  const CameraIntrinsics& intrinsics() const { return reference_ ? *reference_ : camera_; }
  /// A lens that is no pinhole: maps the corners found in the image to the pixels of the pinhole
  /// `camera` given to the constructor (e.g. image_geometry's rectifyPoint: cv::undistortPoints
  /// with K and D into P), before anything else; none (the default) for an undistorted image.
  using CornerMap = std::function<QuadCorners(const QuadCorners&)>;
  void setLens(CornerMap lens) { lens_ = std::move(lens); }
  /// A lens the package models (plumb_bob): the detector fits the edges straight in the pinhole's
  /// pixels (QuadDetector::setLens()) and the corners are undistorted into `camera`, which must
  /// be the lens's rectified camera; none (nullopt) for a pinhole.
  /// @throws std::invalid_argument when the lens's rectified camera is not `camera`.
  void setLens(const std::optional<Lens>& lens);

private:
  QuadDetector detector_;
  CameraIntrinsics camera_;
  std::optional<CameraIntrinsics> reference_;  ///< none when it is the camera itself
  CornerMap lens_;
};

/// FeatureExtractor with the square's region of interest tracked from frame to frame: after a
/// detection, the next image is searched only near it (QuadDetector::detectNear, with that
/// detection's threshold); the whole frame is searched when that fails, when nothing was found
/// before, and after reset(). The same features as extract() up to the threshold's frame-to-frame
/// noise (test_features: within 0.02 px over a servo).
class FeatureTracker
{
public:
  /// @param enabled false: every image is searched whole (FeatureExtractor::extract)
  /// @throws std::invalid_argument as FeatureExtractor.
  FeatureTracker(const QuadDetectorConfig& config, const CameraIntrinsics& camera, bool enabled = true,
                 const std::optional<CameraIntrinsics>& reference = std::nullopt);

  /// Never throws for any image (as FeatureExtractor::extract). With the image's time [s], the
  /// track is dropped first when the images are not consecutive: the time went back (or stood
  /// still), or the gap is more than 2.5 times the one before (more than one image missed, a reset) — so that a
  /// pipeline and the headless rig track the same images the same way.
  QuadFeatures extract(const cv::Mat& image, std::optional<double> time = std::nullopt);
  /// Forgets the track: the next image is searched whole.
  void reset()
  {
    track_.reset();
    last_time_.reset();
    last_interval_.reset();
  }

  /// How the images were searched since construction.
  struct Counts
  {
    std::size_t tracked = 0;     ///< found in the tracked window
    std::size_t full_frame = 0;  ///< searched whole (first image, track lost, or tracking off)
  };
  const Counts& counts() const { return counts_; }
  bool enabled() const { return enabled_; }
  void setEnabled(bool enabled);
  const FeatureExtractor& extractor() const { return extractor_; }
  /// FeatureExtractor::setLens(); the track is kept in the image's own (distorted) pixels.
  void setLens(FeatureExtractor::CornerMap lens) { extractor_.setLens(std::move(lens)); }
  void setLens(const std::optional<Lens>& lens) { extractor_.setLens(lens); }

private:
  struct Track
  {
    QuadCorners corners;
    double threshold;
  };

  FeatureExtractor extractor_;
  bool enabled_;
  std::optional<Track> track_;
  std::optional<double> last_time_, last_interval_;
  Counts counts_;
};

}  // namespace features
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H
