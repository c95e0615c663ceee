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

FeatureTracker::FeatureTracker(const QuadDetectorConfig& config, const CameraIntrinsics& intrinsics, bool enabled)
  : extractor_(config, intrinsics), enabled_(enabled)
{
}

void FeatureTracker::setEnabled(bool enabled)
{
  enabled_ = enabled;
  if (!enabled)
    track_.reset();
}

QuadFeatures FeatureTracker::extract(const cv::Mat& image, std::optional<double> time)
{
  if (time)
  {
    if (last_time_)
    {
      const double interval = *time - *last_time_;
      if (!(interval > 0.0) || (last_interval_ && interval > 2.5 * *last_interval_))
      {
        track_.reset();
        last_interval_.reset();
      }
      else
        last_interval_ = interval;
    }
    last_time_ = time;
  }
  if (!enabled_)
  {
    ++counts_.full_frame;
    return extractor_.extract(image);
  }
  try
  {
    QuadDetection detection;
    if (track_)
      detection = extractor_.detector().detectNear(image, track_->corners, track_->threshold);
    if (detection.ok())
      ++counts_.tracked;
    else
    {
      ++counts_.full_frame;
      detection = extractor_.detector().detect(image);
    }
    if (!detection.ok())
    {
      track_.reset();
      return invalidFeatures(detection.reason, extractor_.intrinsics());
    }
    QuadFeatures features = computeImageFeatures(detection.corners, extractor_.intrinsics());
    if (features.valid)
      track_ = Track{ detection.corners, detection.threshold };
    else
      track_.reset();
    return features;
  }
  catch (const cv::Exception& e)
  {
    track_.reset();
    return invalidFeatures(std::string("detector_error: ") + e.what(), extractor_.intrinsics());
  }
}

}  // namespace features
}  // namespace fuzzy_visual_servo
