#include "fuzzy_visual_servo/io/camera_record.h"

#include <cmath>
#include <cstddef>
#include <map>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace io
{
namespace
{
const char* const kCameraKeys[] = { "camera_fx", "camera_fy", "camera_cx", "camera_cy", "camera_width", "camera_height" };
}  // namespace

CameraIntrinsics recordedCamera(const Provenance& provenance, const std::string& source, const CameraIntrinsics& fallback)
{
  const std::map<std::string, std::string>& p = provenance.parameters;
  std::size_t present = 0;
  for (const char* key : kCameraKeys)
    present += p.count(key);
  if (present == 0)
    return fallback;
  double values[6] = {};
  for (std::size_t i = 0; i < 6; ++i)
  {
    const std::optional<double> value = numberParameter(provenance, kCameraKeys[i], source);
    if (!value)
      throw std::invalid_argument(parameterField(source, kCameraKeys[i]) +
                                  ": missing (a file records all of camera_fx, camera_fy, camera_cx, "
                                  "camera_cy, camera_width, camera_height, or none)");
    values[i] = *value;
  }
  CameraIntrinsics k;
  k.fx = values[0];
  k.fy = values[1];
  k.cx = values[2];
  k.cy = values[3];
  if (values[4] != std::floor(values[4]) || values[5] != std::floor(values[5]) || values[4] > 1e6 || values[5] > 1e6)
    throw std::invalid_argument(source + ": provenance.parameters.camera_width, camera_height: not a size in pixels");
  k.width = static_cast<int>(values[4]);
  k.height = static_cast<int>(values[5]);
  checkIntrinsics(k, source + ": provenance.parameters (the camera the file was made with)");
  return k;
}

void recordCamera(const CameraIntrinsics& k, Provenance* provenance)
{
  provenance->setParameter("camera_fx", k.fx);
  provenance->setParameter("camera_fy", k.fy);
  provenance->setParameter("camera_cx", k.cx);
  provenance->setParameter("camera_cy", k.cy);
  provenance->setParameter("camera_width", k.width);
  provenance->setParameter("camera_height", k.height);
}

}  // namespace io
}  // namespace fuzzy_visual_servo
