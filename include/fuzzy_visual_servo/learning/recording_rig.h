#ifndef FUZZY_VISUAL_SERVO_LEARNING_RECORDING_RIG_H
#define FUZZY_VISUAL_SERVO_LEARNING_RECORDING_RIG_H

#include <optional>
#include <string>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/io/provenance.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// What learned approach steps hold for besides the plant (issue 26, item 6): the robot that
/// carried the camera, the square whose area F3 is, and the camera whose pixels F3 is measured
/// in (the pipeline's reference camera, features::FeatureExtractor). Retraining adapts tables
/// to another plant (delay, lag, limits: what it is for); a recording made with another robot
/// kind, another square or in another camera's pixels is other data, and is refused.
struct RecordingRig
{
  std::string robot = "scara";  ///< "scara" or "free_camera", as scenario files name them
  double object_side = 0.04;    ///< side of the white square [m]
  CameraIntrinsics camera;      ///< the camera F3 is measured in [px]
};

/// The paper's rig: the SCARA, the 4 cm square, io::paperCamera().
RecordingRig paperRig();

/// The rig a table of learned steps records in its provenance: parameters robot, object_side
/// [m] and camera_* (io::recordedCamera()); each the paper's when the table does not record it
/// (tables made before tables recorded their rig were made on the paper's).
/// @throws std::invalid_argument "<source>: provenance.parameters.<key>: ..." for an invalid one.
RecordingRig recordedRig(const io::Provenance& provenance, const std::string& source);

/// Writes `rig` into a provenance as recordedRig() reads it.
void recordRig(const RecordingRig& rig, io::Provenance* provenance);

/// What a recording says of its rig; a part it does not hold is not checked.
struct RecordedRig
{
  std::string source;                     ///< the recording, for messages (a bag)
  std::optional<std::string> robot;       ///< where it records one
  std::optional<double> object_side;      ///< [m]
  std::string rig_field;                  ///< where robot and object_side were read, e.g. "topic rig_description"
  std::optional<CameraIntrinsics> camera; ///< fx, fy, cx, cy of its features (width, height not compared)
  std::string camera_field;               ///< where, e.g. "topic features"
};

/// @throws std::runtime_error, naming the recording, its field, the table and both values, when
///         the recording was made on another robot kind, with another square (relative difference
///         over 1e-6) or in another camera's pixels (fx, fy, cx, cy, the same) than the table.
void requireSameRig(const RecordedRig& recording, const RecordingRig& table, const std::string& table_source);

/// One line saying what requireSameRig() checked and what it could not, for a tool's output.
std::string describeRigCheck(const RecordedRig& recording);

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_RECORDING_RIG_H
