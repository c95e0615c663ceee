#ifndef FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H
#define FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H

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

}  // namespace features
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_FEATURES_FEATURE_EXTRACTOR_H
