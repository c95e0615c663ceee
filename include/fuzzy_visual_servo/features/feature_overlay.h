#ifndef FUZZY_VISUAL_SERVO_FEATURES_FEATURE_OVERLAY_H
#define FUZZY_VISUAL_SERVO_FEATURES_FEATURE_OVERLAY_H

#include <opencv2/core.hpp>

#include "fuzzy_visual_servo/features/feature_extractor.h"

namespace fuzzy_visual_servo
{
namespace features
{
/// A bgr8 copy of `image` with the features drawn on it: the four edge lines extended across
/// the image, numbered corners, the centre, arrows from the centre toward both vanishing
/// points, and the reason in red when the features are not valid.
cv::Mat drawFeatureOverlay(const cv::Mat& image, const QuadFeatures& features);

}  // namespace features
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_FEATURES_FEATURE_OVERLAY_H
