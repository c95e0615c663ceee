#ifndef FUZZY_VISUAL_SERVO_ROS_MESSAGE_CONVERSIONS_H
#define FUZZY_VISUAL_SERVO_ROS_MESSAGE_CONVERSIONS_H

#include <sensor_msgs/CameraInfo.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/features/image_features.h"

/// Translations between the ROS-free core types and this package's messages; the only place
/// where both kinds meet.
namespace fuzzy_visual_servo
{
ImageFeatures toMsg(const features::ImageFeatures& features, const std_msgs::Header& header);
features::ImageFeatures fromMsg(const ImageFeatures& msg);

PoseEstimate toMsg(const estimation::PoseEstimate& estimate, const std_msgs::Header& header);
estimation::PoseEstimate fromMsg(const PoseEstimate& msg);

/// Intrinsics from the K matrix and size of a CameraInfo; throws std::invalid_argument when K
/// has no positive focal lengths.
CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info);

/// CameraInfo of an undistorted pinhole camera (plumb_bob with zero distortion).
sensor_msgs::CameraInfo cameraInfoFromIntrinsics(const CameraIntrinsics& intrinsics);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_MESSAGE_CONVERSIONS_H
