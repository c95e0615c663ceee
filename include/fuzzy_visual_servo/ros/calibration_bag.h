#ifndef FUZZY_VISUAL_SERVO_ROS_CALIBRATION_BAG_H
#define FUZZY_VISUAL_SERVO_ROS_CALIBRATION_BAG_H

#include <string>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/estimation/sweep_views.h"
#include "fuzzy_visual_servo/features/quad_detector.h"
#include "fuzzy_visual_servo/learning/plant_identification.h"

namespace fuzzy_visual_servo
{
/// The topics and frames of a calibration sweep's recording (launch/record_sweep.launch).
struct CalibrationBagTopics
{
  std::string image = "sweep/image_raw";
  std::string camera_info = "sweep/camera_info";
  std::string views = "sweep_view";
  std::string object_frame = "object";  ///< TF frame of the square, as the image's frame sees it
  double target_distance = 0.247;       ///< [m] camera to the square's centre at the angle sweeps' views
  /// Largest difference between a view's setting and the relative pose TF gives at its image
  /// [rad] for angles, [m] for distances.
  double angle_tolerance = 0.002;
  double distance_tolerance = 0.0005;
};

/// A recorded sweep: each view's image (by stamp), its camera_info (D through camera_input.h,
/// as the FeatureExtractor reads one) and the square's pose in the image's frame from the bag's
/// TF at that stamp, which must match the view's setting. The features are measured in the
/// camera's own pixels, with `detector`.
struct CalibrationRecording
{
  estimation::RecordedViews views;
  CameraIntrinsics camera;  ///< the pinhole the features are in (the tables' camera)
  double worst_angle_error = 0.0;     ///< [rad], over the views checked against TF
  double worst_distance_error = 0.0;  ///< [m]
};

/// @throws std::runtime_error naming the bag, the topic or frame and the stamp: a view without
///         its image, camera_info or TF, a view whose pose TF contradicts, an invalid view, two
///         cameras in one recording, no view at all.
CalibrationRecording readCalibrationBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                        const CalibrationBagTopics& topics = CalibrationBagTopics());

/// The topics of the identification moves' recording (launch/record_sweep.launch, sweep_driver's
/// ~identification_moves).
struct IdentificationBagTopics
{
  std::string image = "sweep/image_raw";
  std::string camera_info = "sweep/camera_info";
  std::string commands = "identification_command";  ///< fuzzy_visual_servo/IdentificationCommand
  double object_side = 0.04;  ///< [m] the square's side, for the distance from its corners
};

/// The identification moves of a recording, as learning::identifyPlant() takes them: for each
/// image of a move, the distance to the square measured from the image alone (its four corners,
/// estimation::squarePoseFromCorners(), with the camera_info's intrinsics and lens as the
/// FeatureExtractor reads them; nothing of TF or the simulator's truth) and the command
/// answered to it.
struct IdentificationRecording
{
  std::vector<learning::IdentificationRun> runs;
  double visual_period = 0.0;  ///< [s] the median time between consecutive images of a move
  std::size_t images = 0;      ///< images measured
  std::size_t lost = 0;        ///< of them without the square (their distance is NaN)
};

/// Whether the bag holds identification moves (a message on topics.commands).
/// @throws std::runtime_error naming the bag when it cannot be read
bool holdsIdentificationMoves(const std::string& path,
                              const IdentificationBagTopics& topics = IdentificationBagTopics());

/// @throws std::runtime_error naming the bag, the topic and the stamp: no identification
///         command, a command without its image or camera_info, a move whose samples are not
///         numbered 0, 1, 2, ... or whose images are not evenly spaced (within 10 % of the median
///         period), two cameras in one recording.
IdentificationRecording readIdentificationBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                              const IdentificationBagTopics& topics = IdentificationBagTopics());

/// The topics of the linear moves' recording (launch/record_sweep.launch, sweep_driver's
/// ~linear_move_starts).
struct LinearMoveBagTopics
{
  std::string image = "sweep/image_raw";
  std::string camera_info = "sweep/camera_info";
  std::string moves = "linear_move_image";  ///< fuzzy_visual_servo/LinearMoveImage
};

/// One recorded linear move to T: for each image, on the plan's clock, the area F3 measured as
/// the FeatureExtractor measures it (the camera_info's intrinsics and lens) and the camera's
/// distance to the plan's T from the bag's TF (world frame -> the image's frame at its stamp).
struct RecordedLinearMove
{
  std::uint32_t run = 0;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();   ///< L_i [m], world frame
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< T [m]
  double deceleration_start_time = 0.0;  ///< the plan's t_D [s], its clock 0 at the first image
  std::vector<double> time, f3, distance_to_target;  ///< [s], [px^2], [m]
  bool complete = false;  ///< ends with the image at rest at T (LinearMoveImage::last)
};

struct LinearMoveBagRecording
{
  std::vector<RecordedLinearMove> moves;  ///< in the order recorded
  CameraIntrinsics camera;                ///< the pinhole the areas are in
  double visual_period = 0.0;             ///< [s] the median time between consecutive images of a move
  std::size_t images = 0;
};

/// @throws std::runtime_error naming the bag, the topic and the stamp: no linear move, a move
///         whose samples are not numbered 0, 1, 2, ... or whose images are not evenly spaced
///         (within 10 % of the median period), an image or camera_info missing, an image
///         without the square, no TF for the camera at an image's stamp, two cameras in one
///         recording.
LinearMoveBagRecording readLinearMoveBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                      const LinearMoveBagTopics& topics = LinearMoveBagTopics());

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_CALIBRATION_BAG_H
