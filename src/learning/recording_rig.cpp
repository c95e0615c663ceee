#include "fuzzy_visual_servo/learning/recording_rig.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fuzzy_visual_servo/io/camera_record.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
constexpr double kRigTolerance = 1e-6;

std::string rigText(double value)
{
  std::ostringstream s;
  s.precision(10);
  s << value;
  return s.str();
}

bool sameWithinRigTolerance(double a, double b)
{
  return std::abs(a - b) <= kRigTolerance * std::max(std::abs(a), std::abs(b));
}

std::string describeRigCamera(const CameraIntrinsics& k)
{
  return "fx " + rigText(k.fx) + ", fy " + rigText(k.fy) + ", cx " + rigText(k.cx) + ", cy " + rigText(k.cy) + " px";
}
}  // namespace

RecordingRig paperRig()
{
  RecordingRig rig;
  rig.camera = io::paperCamera();
  return rig;
}

RecordingRig recordedRig(const io::Provenance& provenance, const std::string& source)
{
  RecordingRig rig = paperRig();
  const auto& p = provenance.parameters;
  if (const auto robot = p.find("robot"); robot != p.end())
  {
    if (robot->second != "scara" && robot->second != "free_camera")
      throw std::invalid_argument(source + ": provenance.parameters.robot: '" + robot->second +
                                  "' is neither scara nor free_camera");
    rig.robot = robot->second;
  }
  if (const std::optional<double> side = io::numberParameter(provenance, "object_side", source))
  {
    if (!(*side > 0.0))
      throw std::invalid_argument(io::parameterField(source, "object_side") + ": '" + p.at("object_side") +
                                  "' is not a side > 0 [m]");
    rig.object_side = *side;
  }
  rig.camera = io::recordedCamera(provenance, source, rig.camera);
  return rig;
}

void recordRig(const RecordingRig& rig, io::Provenance* provenance)
{
  provenance->parameters["robot"] = rig.robot;
  provenance->setParameter("object_side", rig.object_side);
  io::recordCamera(rig.camera, provenance);
}

void requireSameRig(const RecordedRig& recording, const RecordingRig& table, const std::string& table_source)
{
  const std::string made = recording.source + " was recorded ";
  const std::string refused = "; retraining adapts tables to another plant, not to other data: retrain tables made "
                              "on the recording's rig, or record on the tables' rig";
  if (recording.robot && *recording.robot != table.robot)
    throw std::runtime_error(made + "on the " + *recording.robot + " (" + recording.rig_field + ", field robot), but " +
                             table_source + " was learnt on the " + table.robot + refused);
  if (recording.object_side && !sameWithinRigTolerance(*recording.object_side, table.object_side))
    throw std::runtime_error(made + "with a square of side " + rigText(*recording.object_side) + " m (" +
                             recording.rig_field + ", field object_side), but " + table_source + " was learnt with " +
                             rigText(table.object_side) + " m" + refused);
  if (recording.camera)
  {
    const CameraIntrinsics& k = *recording.camera;
    const CameraIntrinsics& t = table.camera;
    if (!(sameWithinRigTolerance(k.fx, t.fx) && sameWithinRigTolerance(k.fy, t.fy) && sameWithinRigTolerance(k.cx, t.cx) && sameWithinRigTolerance(k.cy, t.cy)))
      throw std::runtime_error(made + "with features in the pixels of a camera of " + describeRigCamera(k) + " (" +
                               recording.camera_field + ", fields fx, fy, cx, cy), but " + table_source +
                               " was learnt in those of " + describeRigCamera(t) +
                               " (its F3 are in other pixels); set the FeatureExtractor's ~range_table to the "
                               "tables' range table when recording");
  }
}

std::string describeRigCheck(const RecordedRig& recording)
{
  std::string checked, unchecked;
  const auto add = [](std::string* list, const std::string& item) { *list += (list->empty() ? "" : ", ") + item; };
  if (recording.robot)
    add(&checked, "robot " + *recording.robot);
  else
    add(&unchecked, "robot");
  if (recording.object_side)
    add(&checked, "square " + rigText(*recording.object_side) + " m");
  else
    add(&unchecked, "square");
  if (recording.camera)
    add(&checked, "features' camera " + describeRigCamera(*recording.camera));
  else
    add(&unchecked, "camera");
  std::string line = recording.source + ": rig ";
  line += checked.empty() ? "not checked" : "checked against the table (" + checked + ")";
  if (!unchecked.empty())
    line += "; not recorded, so not checked: " + unchecked;
  return line;
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
