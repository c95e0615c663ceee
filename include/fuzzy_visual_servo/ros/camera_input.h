#ifndef FUZZY_VISUAL_SERVO_ROS_CAMERA_INPUT_H
#define FUZZY_VISUAL_SERVO_ROS_CAMERA_INPUT_H

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include <sensor_msgs/CameraInfo.h>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/common/lens_distortion.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"

namespace fuzzy_visual_servo
{
/// How the FeatureExtractor reads an image with its camera_info (issue 23, "conventional camera
/// input"), through image_geometry::PinholeCameraModel, the camera model image_proc uses:
/// - a rectified image (image_proc's image_rect): its pixels are P's, the features are computed
///   with P's fx, fy, cx, cy;
/// - a raw image whose D is not zero: with plumb_bob (five coefficients, R the identity, a lens
///   checkLensDistortion() accepts) the detector's edge points are undistorted with K and D into
///   P, the edges fitted straight there and the corners undistorted alike (Lens,
///   FeatureExtractor::setLens()); with another model the four corners found are undistorted
///   (PinholeCameraModel::rectifyPoint: cv::undistortPoints with K, D, R into P), which leaves the
///   bias of fitting bowed edges straight (0.1-0.5 px at k1 = -0.3). Either is cheaper than
///   rectifying the whole image; the features are computed with P;
/// - a raw image without distortion: K.
struct CameraInput
{
  CameraIntrinsics intrinsics;                  ///< the pinhole the features' corners are in
  features::FeatureExtractor::CornerMap lens;  ///< the raw corners to it; empty when none is needed
  std::optional<Lens> edge_lens;                ///< the plumb_bob lens, when it is one; then `lens` is unused
  std::string mode;                             ///< which of the three, for the log
};

/// @param rectified the image is declared rectified (the nodelet's ~image_is_rectified, or an
///        image topic named image_rect*)
/// @throws std::invalid_argument naming the field (camera_info: K, P, D) for intrinsics that are
///         not a camera, or a distortion model image_geometry does not know
CameraInput cameraInput(const sensor_msgs::CameraInfo& info, bool rectified);

/// The same camera: K, D, P, the distortion model and the size unchanged.
bool sameCamera(const sensor_msgs::CameraInfo& a, const sensor_msgs::CameraInfo& b);

/// The rays through the four outer corners of the image that `info` describes (top-left,
/// top-right, bottom-right, bottom-left), in its optical frame, scaled to z = 1: through
/// image_geometry::PinholeCameraModel, the model the FeatureExtractor reads the camera with, so a
/// raw image's corners are undistorted (rectifyPoint) and unprojected with P; a rectified image's
/// (`rectified`) unprojected with P as they are. For ServoMarkers' frustum.
/// @throws std::invalid_argument as cameraInput().
std::array<Eigen::Vector3d, 4> imageCornerRays(const sensor_msgs::CameraInfo& info, bool rectified);

/// Whether the last name of a resolved image topic says the image is rectified (image_rect,
/// image_rect_color, as image_proc names them).
bool topicIsRectified(const std::string& resolved_topic);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_CAMERA_INPUT_H
