#ifndef FUZZY_VISUAL_SERVO_ROS_MESSAGE_CONVERSIONS_H
#define FUZZY_VISUAL_SERVO_ROS_MESSAGE_CONVERSIONS_H

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TwistStamped.h>
#include <sensor_msgs/CameraInfo.h>

#include "fuzzy_visual_servo/CameraMotion.h"
#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/ReferenceTrajectories.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/common/camera_increment.h"
#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/common/lens_distortion.h"
#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/sim/scara_model.h"

/// Translations between the ROS-free core types and this package's messages; the only place
/// where both kinds meet.
namespace fuzzy_visual_servo
{
ImageFeatures toMsg(const features::QuadFeatures& features, const std_msgs::Header& header);
features::QuadFeatures fromMsg(const ImageFeatures& msg);

PoseEstimate toMsg(const estimation::FuzzyEstimate& estimate, const std_msgs::Header& header);
estimation::FuzzyEstimate fromMsg(const PoseEstimate& msg);

CameraMotion toMsg(const CameraIncrement& increment, const std_msgs::Header& header);
CameraIncrement fromMsg(const CameraMotion& msg);

/// The increment of one visual sample as the standard velocity command of MoveIt Servo and the
/// robot drivers' twist controllers: the velocity that covers it over `sample_period` [s], in the
/// camera optical frame, stamped with the image it answers (to be executed from the sample the
/// command delay gives, as camera_motion is).
geometry_msgs::TwistStamped toTwistMsg(const CameraIncrement& increment, const std_msgs::Header& header,
                                       double sample_period);
/// The increment a twist holds over `sample_period` [s].
CameraIncrement fromTwistMsg(const geometry_msgs::TwistStamped& msg, double sample_period);

/// ServoState of a controller status; trial and f3_reference are what the nodelet adds to it.
ServoState toMsg(const control::ServoStatus& status, std::size_t trial, double f3_reference,
                 const std_msgs::Header& header);
/// The controller status a ServoState carries (target_motion is not in the message: zero).
/// @throws std::invalid_argument for a phase that is none of the constants.
control::ServoStatus fromMsg(const ServoState& msg);

/// Field for field and lossless both ways, so that a bag of these messages replays to the same
/// weights as the online trial that recorded it.
FeatureTrajectorySample toMsg(const learning::TrajectorySample& sample, const std_msgs::Header& header);
/// For any allocator of the message's containers (bag_io decodes bags with one of its own).
template <class Allocator>
learning::TrajectorySample fromMsg(const FeatureTrajectorySample_<Allocator>& msg)
{
  learning::TrajectorySample s;
  s.trial = msg.trial;
  s.trajectory_class = msg.trajectory_class;
  s.t = msg.t;
  s.time_since_d = msg.time_since_d;
  s.f3 = msg.f3;
  s.f3_reference = msg.f3_reference;
  s.delta_f3_at_d = msg.delta_f3;
  s.commanded_dx3 = msg.commanded_dx3;
  return s;
}

/// Intrinsics from the K matrix and size of a CameraInfo.
/// @throws std::invalid_argument "camera_info: K: <field> ..." (checkIntrinsics()).
CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info);
/// The same from its projection matrix P (the rectified image's pinhole).
/// @throws std::invalid_argument "camera_info: P: <field> ..." (checkIntrinsics()).
CameraIntrinsics intrinsicsFromProjection(const sensor_msgs::CameraInfo& info);

/// The camera pose (optical centre, heading and pitch of the line of sight, roll about it) of a
/// ground_truth/camera_pose message, whose orientation is that of camera_optical_frame (z along
/// the line of sight).
sim::CameraPose cameraPoseFromMsg(const geometry_msgs::Pose& pose);

/// CameraInfo of a raw camera: K, plumb_bob D = the lens's coefficients (zero for a pinhole),
/// and P = K (its rectified image is the pinhole of K, as the headless rig undistorts to).
sensor_msgs::CameraInfo cameraInfoFromIntrinsics(const CameraIntrinsics& intrinsics,
                                                 const LensDistortion& lens = LensDistortion());

/// A trajectory library as the reference_trajectories message carries it: the library, its
/// name, the file it came from and the start L_i of each class where known.
struct ReferenceLibrary
{
  std::string name;
  std::string source;
  learning::TrajectoryLibrary library;
  std::vector<std::optional<Eigen::Vector3d>> starts;  ///< one per class

  bool operator==(const ReferenceLibrary& other) const;
  bool operator!=(const ReferenceLibrary& other) const { return !(*this == other); }
};

/// Field for field and lossless: fromMsg(toMsg(x)) == x.
/// @param starts one per class of the library, or empty when none is known.
/// @throws std::invalid_argument when starts is neither empty nor one per class.
ReferenceTrajectories toMsg(const learning::TrajectoryLibrary& library,
                            const std::vector<std::optional<Eigen::Vector3d>>& starts, const std::string& name,
                            const std::string& source, const std_msgs::Header& header);

/// The message for a library file, with the starts its provenance records
/// (learning::recordedStarts()): what the ServoController publishes on reference_trajectories.
/// @param path the file it was loaded from. @throws std::invalid_argument for malformed starts.
ReferenceTrajectories toMsg(const learning::TrajectoryLibraryFile& file, const std::string& path,
                            const std_msgs::Header& header);

/// Validates and converts a message.
/// @param where names the message in errors, e.g. "run.bag, topic reference_trajectories".
/// @throws std::invalid_argument "<where>: trajectories[i].<field>: ..." (or sample_period).
ReferenceLibrary fromMsg(const ReferenceTrajectories& msg, const std::string& where);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_MESSAGE_CONVERSIONS_H
