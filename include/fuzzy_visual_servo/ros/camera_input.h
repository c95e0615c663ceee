#ifndef FUZZY_VISUAL_SERVO_ROS_CAMERA_INPUT_H
#define FUZZY_VISUAL_SERVO_ROS_CAMERA_INPUT_H

#include <string>

#include <sensor_msgs/CameraInfo.h>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"

namespace fuzzy_visual_servo
{
/// How the FeatureExtractor reads an image with its camera_info (issue 23, "conventional camera
/// input"), through image_geometry::PinholeCameraModel, the camera model image_proc uses:
/// - a rectified image (image_proc's image_rect): its pixels are P's, the features are computed
///   with P's fx, fy, cx, cy;
/// - a raw image whose D is not zero: the four corners found in it are undistorted
///   (PinholeCameraModel::rectifyPoint: cv::undistortPoints with K, D, R into P), cheaper than
///   rectifying the whole image, and the features computed with P;
/// - a raw image without distortion: K.
struct CameraInput
{
  CameraIntrinsics intrinsics;                  ///< the pinhole the features' corners are in
  features::FeatureExtractor::CornerMap lens;  ///< the raw corners to it; empty when none is needed
  std::string mode;                             ///< which of the three, for the log
};

/// @param rectified the image is declared rectified (the nodelet's ~image_is_rectified, or an
///        image topic named image_rect*)
/// @throws std::invalid_argument naming the field (camera_info: K, P, D) for intrinsics that are
///         not a camera, or a distortion model image_geometry does not know
CameraInput cameraInput(const sensor_msgs::CameraInfo& info, bool rectified);

/// Whether the last name of a resolved image topic says the image is rectified (image_rect,
/// image_rect_color, as image_proc names them).
bool topicIsRectified(const std::string& resolved_topic);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_CAMERA_INPUT_H
