#include "fuzzy_visual_servo/control/law_file.h"

#include <stdexcept>

#include "fuzzy_visual_servo/io/yaml_io.h"

namespace fuzzy_visual_servo
{
namespace control
{
namespace
{
bool asBool(const io::YamlField& field)
{
  const std::string text = field.asString();
  if (text == "true")
    return true;
  if (text == "false")
    return false;
  field.fail("'" + text + "' is neither true nor false");
}
}  // namespace

ServoParameters applyLawFile(const std::string& path, ServoParameters p)
{
  const io::YamlField root = io::YamlField::loadFile(path);
  root.allowOnlyKeys({ "law", "kp", "predict_target_motion", "target_position_gain", "target_velocity_gain" });
  try
  {
    p.law = parseControlLaw(root.child("law").asString());
  }
  catch (const std::invalid_argument& e)
  {
    root.child("law").fail(e.what());
  }
  if (root.has("kp"))
    p.kp = root.child("kp").asDouble();
  if (root.has("predict_target_motion"))
    p.predict_target_motion = asBool(root.child("predict_target_motion"));
  if (root.has("target_position_gain"))
    p.target_position_gain = root.child("target_position_gain").asDouble();
  if (root.has("target_velocity_gain"))
    p.target_velocity_gain = root.child("target_velocity_gain").asDouble();
  return p;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
