#ifndef FUZZY_VISUAL_SERVO_IO_CAMERA_RECORD_H
#define FUZZY_VISUAL_SERVO_IO_CAMERA_RECORD_H

#include <string>

#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/io/provenance.h"

namespace fuzzy_visual_servo
{
namespace io
{
/// The paper's camera, as config/scenario_paper.yaml computes it: f = 7.5 mm on a 6.4 x 4.8 mm
/// sensor imaged at 640 x 480 (750 px). What a file made before files recorded their camera was
/// made with.
inline CameraIntrinsics paperCamera() { return CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480); }

/// The camera a file records in its provenance: parameters camera_fx, camera_fy, camera_cx,
/// camera_cy [px], camera_width, camera_height [px], all of them (recordCamera()); `fallback` when
/// it records none.
/// @throws std::invalid_argument "<source>: provenance.parameters.camera_fx: ..." for a partial or
///         invalid record.
CameraIntrinsics recordedCamera(const Provenance& provenance, const std::string& source, const CameraIntrinsics& fallback);

/// Writes `camera` into a provenance as recordedCamera() reads it.
void recordCamera(const CameraIntrinsics& camera, Provenance* provenance);

}  // namespace io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_IO_CAMERA_RECORD_H
