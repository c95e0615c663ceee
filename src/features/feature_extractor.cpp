#include "fuzzy_visual_servo/features/feature_extractor.h"

namespace fuzzy_visual_servo
{
namespace features
{
QuadFeatures FeatureExtractor::extract(const cv::Mat& image) const
{
  const QuadDetection detection = detector_.detect(image);
  if (!detection.ok())
    return invalidFeatures(detection.reason, intrinsics_);
  return computeImageFeatures(detection.corners, intrinsics_);
}

}  // namespace features
}  // namespace fuzzy_visual_servo
