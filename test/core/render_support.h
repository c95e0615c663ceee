#ifndef FUZZY_VISUAL_SERVO_TEST_RENDER_SUPPORT_H
#define FUZZY_VISUAL_SERVO_TEST_RENDER_SUPPORT_H

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"

namespace fuzzy_visual_servo
{
namespace test
{
/// Pose of the square in the camera optical frame. The square lies in its own x-y plane, corners
/// in the Fig. 2 order (top-left, top-right, bottom-left, bottom-right) when upright; it faces
/// the camera along its -z axis.
struct SquarePose
{
  Eigen::Vector3d centre{ 0.0, 0.0, 0.25 };  ///< [m], camera optical frame
  double yaw = 0.0;    ///< about the upward vertical (camera -y), counter-clockwise from above [rad]
  double pitch = 0.0;  ///< about the camera x axis [rad]
  double roll = 0.0;   ///< about the optical axis, clockwise on screen [rad]
  double side = 0.04;  ///< edge length [m]
};

struct RenderOptions
{
  double background = 20.0;   ///< [grey level]
  double foreground = 235.0;  ///< [grey level]
  double noise_sigma = 0.0;   ///< [grey level]
  std::uint64_t seed = 1;
};

/// The four corners projected with cv::projectPoints, Fig. 2 order [px].
std::array<Eigen::Vector2d, 4> projectCorners(const SquarePose& pose, const CameraIntrinsics& k);

/// The square's centre projected with cv::projectPoints [px].
Eigen::Vector2d projectCentre(const SquarePose& pose, const CameraIntrinsics& k);

/// mono8 image of the square: exact-coverage fill of the projected outline, then noise.
cv::Mat renderSquare(const SquarePose& pose, const CameraIntrinsics& k, const RenderOptions& options = {});

}  // namespace test
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TEST_RENDER_SUPPORT_H
