#include "fuzzy_visual_servo/features/feature_extractor.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace fuzzy_visual_servo
{
namespace features
{
namespace
{
std::string describe(const CameraIntrinsics& k)
{
  char text[160];
  std::snprintf(text, sizeof text, "fx %.6g, fy %.6g, cx %.6g, cy %.6g px, %d x %d", k.fx, k.fy, k.cx, k.cy, k.width,
                k.height);
  return text;
}
}  // namespace

QuadCorners toReferencePixels(const QuadCorners& corners, const CameraIntrinsics& camera,
                              const CameraIntrinsics& reference)
{
  QuadCorners out = corners;
  for (Eigen::Vector2d& c : out)
    c = Eigen::Vector2d(reference.cx + reference.fx * (c.x() - camera.cx) / camera.fx,
                        reference.cy + reference.fy * (c.y() - camera.cy) / camera.fy);
  return out;
}

FeatureExtractor::FeatureExtractor(const QuadDetectorConfig& config, const CameraIntrinsics& camera,
                                   const std::optional<CameraIntrinsics>& reference)
  : detector_(config), camera_(camera)
{
  checkIntrinsics(camera_, "FeatureExtractor: camera");
  if (reference && *reference != camera)
  {
    checkIntrinsics(*reference, "FeatureExtractor: the tables' camera");
    const double scale = std::sqrt(camera.fx * camera.fy / (reference->fx * reference->fy));
    if (!(scale >= kMinReferenceScale))
      throw std::invalid_argument("the camera (" + describe(camera) + ") images the square " + std::to_string(scale) +
                                  " times the size the tables' camera (" + describe(*reference) +
                                  ") did, below " + std::to_string(kMinReferenceScale) +
                                  ": too coarse for the tables' areas; calibrate and train for this camera");
    reference_ = reference;
  }
}

QuadFeatures FeatureExtractor::featuresOf(const QuadDetection& detection) const
{
  QuadFeatures f = featuresOf(detection.corners);
  if (f.valid && detection.overExposed())
    f.reason = kOverExposedMessage;
  return f;
}

QuadFeatures FeatureExtractor::featuresOf(const QuadCorners& found) const
{
  const QuadCorners detected = lens_ ? lens_(found) : found;
  return reference_ ? computeImageFeatures(toReferencePixels(detected, camera_, *reference_), *reference_)
                    : computeImageFeatures(detected, camera_);
}

QuadFeatures FeatureExtractor::extract(const cv::Mat& image) const
{
  try
  {
    const QuadDetection detection = detector_.detect(image);
    if (!detection.ok())
      return invalidFeatures(detection.reason, intrinsics());
    return featuresOf(detection);
  }
  catch (const cv::Exception& e)
  {
    // Nothing an image holds may end the caller: it is an image without the square.
    return invalidFeatures(std::string("detector_error: ") + e.what(), intrinsics());
  }
}

void FeatureExtractor::setLens(const std::optional<Lens>& lens)
{
  if (!lens)
  {
    detector_.setLens(std::nullopt);
    lens_ = nullptr;
    return;
  }
  if (lens->rectified() != camera_)
    throw std::invalid_argument("FeatureExtractor::setLens: the lens undistorts into " + describe(lens->rectified()) +
                                ", not into the extractor's camera " + describe(camera_));
  detector_.setLens(lens);
  lens_ = [lens](const QuadCorners& found) {
    const std::vector<Eigen::Vector2d> rectified = lens->undistort(std::vector<Eigen::Vector2d>(found.begin(), found.end()));
    QuadCorners out = found;
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = rectified[i];
    return out;
  };
}

FeatureTracker::FeatureTracker(const QuadDetectorConfig& config, const CameraIntrinsics& camera, bool enabled,
                               const std::optional<CameraIntrinsics>& reference)
  : extractor_(config, camera, reference), enabled_(enabled)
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
    QuadFeatures features = extractor_.featuresOf(detection);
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
