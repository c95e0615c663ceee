#ifndef FUZZY_VISUAL_SERVO_ESTIMATION_FUZZY_ESTIMATE_H
#define FUZZY_VISUAL_SERVO_ESTIMATION_FUZZY_ESTIMATE_H

// The fuzzy estimate as a value, for the controller (Eigen only).
#include <string>

#include <Eigen/Geometry>

namespace fuzzy_visual_servo
{
namespace estimation
{
/// What the fuzzy rules of paper §2 and §4 estimate from one set of features.
struct FuzzyEstimate
{
  bool valid = false;
  std::string reason;    ///< why not valid; empty when valid
  double alpha = 0.0;    ///< relative pitch, Eq. (2) with F5 [rad]
  double beta = 0.0;     ///< relative yaw, Eq. (2) with F4 [rad]
  double gamma = 0.0;    ///< relative roll from F6 and its scale factor [rad]
  double z = 0.0;        ///< estimated camera-object distance Z_c*, Eq. (18) [m]
  double f3_hat = 0.0;   ///< area corrected for the relative angles, Eq. (17) [px^2]
  double g_alpha = 0.0;  ///< gaze pitch angle, Eq. (15) [rad]
  double g_beta = 0.0;   ///< gaze yaw angle, Eq. (14) [rad]
};

/// The square's pose in the camera's optical frame that an estimate describes: its centre at
/// depth z along the gaze angles, P = z (tan g_beta, tan g_alpha, 1), turned by the relative yaw
/// (about the camera's -y, the upward vertical), pitch and roll. The object frame is the one the
/// simulator and the calibration use: x right, y down, z into the face.
Eigen::Isometry3d objectPoseInCamera(const FuzzyEstimate& estimate);

/// The inverse of objectPoseInCamera(): the estimate that describes `pose` (a square in front of
/// the camera, pose.translation().z() > 0; relative pitch within +-pi/2). `like`'s f3_hat is
/// scaled to the new depth as a pinhole's area is (by (like.z / z)^2); validity and reason are
/// `like`'s. objectPoseInCamera(estimateOfPose(objectPoseInCamera(e), e)) is the pose of e.
/// @throws std::invalid_argument for a square not in front of the camera
FuzzyEstimate estimateOfPose(const Eigen::Isometry3d& pose, const FuzzyEstimate& like);

}  // namespace estimation
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ESTIMATION_FUZZY_ESTIMATE_H
