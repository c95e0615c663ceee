#ifndef FUZZY_VISUAL_SERVO_ESTIMATION_SQUARE_PNP_H
#define FUZZY_VISUAL_SERVO_ESTIMATION_SQUARE_PNP_H

// The square's pose from its four detected corners by OpenCV's planar-square PnP: the classic
// estimate the fuzzy one is measured beside (estimator_accuracy) and PBVS's pose (baselines).
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fuzzy_visual_servo/features/quad_features.h"

namespace fuzzy_visual_servo
{
namespace estimation
{
/// The square's corners in its own frame (x right, y down, z into the face), in the order of the
/// features' corners (1 top-left, 2 top-right, 3 bottom-left, 4 bottom-right) [m].
std::array<Eigen::Vector3d, 4> squareCorners(double side);

/// The pose of the square in the camera's optical frame from the four ordered corners and the
/// intrinsics the features carry (cv::solvePnP, SOLVEPNP_IPPE_SQUARE, undistorted image); the
/// object frame as squareCorners().
/// @throws std::invalid_argument when the features are invalid or solvePnP fails.
Eigen::Isometry3d squarePoseFromCorners(const features::QuadFeatures& f, double side);

}  // namespace estimation
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ESTIMATION_SQUARE_PNP_H
