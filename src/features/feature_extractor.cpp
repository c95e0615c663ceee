#include "fuzzy_visual_servo/features/feature_extractor.h"

#include <string>

namespace fuzzy_visual_servo
{
namespace features
{
FeatureExtractor::FeatureExtractor(const QuadDetectorConfig& config, const CameraIntrinsics& intrinsics)
  : detector_(config), intrinsics_(intrinsics)
{
  checkIntrinsics(intrinsics_, "FeatureExtractor");
}

QuadFeatures FeatureExtractor::extract(const cv::Mat& image) const
{
  try
  {
    const QuadDetection detection = detector_.detect(image);
    if (!detection.ok())
      return invalidFeatures(detection.reason, intrinsics_);
    return computeImageFeatures(detection.corners, intrinsics_);
  }
  catch (const cv::Exception& e)
  {
    // Nothing an image holds may end the caller: it is an image without the square.
    return invalidFeatures(std::string("detector_error: ") + e.what(), intrinsics_);
  }
}

}  // namespace features
}  // namespace fuzzy_visual_servo
