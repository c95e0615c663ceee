#ifndef FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H
#define FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H

#include <optional>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/features/quad_detector.h"
#include "fuzzy_visual_servo/features/quad_features.h"

namespace fuzzy_visual_servo
{
namespace features
{
/// Detection followed by computeImageFeatures(); invalid detections carry the detector's reason.
class FeatureExtractor
{
public:
  /// @throws std::invalid_argument for intrinsics that are not finite with fx, fy > 0.
  FeatureExtractor(const QuadDetectorConfig& config, const CameraIntrinsics& intrinsics);

  /// Never throws for any image: what is no view of the square is valid == false with a reason.
  QuadFeatures extract(const cv::Mat& image) const;

  const QuadDetector& detector() const { return detector_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

private:
  QuadDetector detector_;
  CameraIntrinsics intrinsics_;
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
  FeatureTracker(const QuadDetectorConfig& config, const CameraIntrinsics& intrinsics, bool enabled = true);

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
