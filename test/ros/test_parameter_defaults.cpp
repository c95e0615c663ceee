// One default per parameter: the core struct the parameter sets (ServoParameters,
// QuadDetectorConfig, EstimatorParameters, RenderSettings, OnlineLearning::Options), the
// dynamic_reconfigure .cfg, the nodelet's config/*.yaml and the parameter table of
// docs/nodelets.md (the reference the README links) say the same, for every parameter the .cfg
// declares and for the start-up parameters that have a default in the core.
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <boost/any.hpp>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/FeatureExtractorConfig.h"
#include "fuzzy_visual_servo/FuzzyEstimatorConfig.h"
#include "fuzzy_visual_servo/ScaraSimConfig.h"
#include "fuzzy_visual_servo/ServoControllerConfig.h"
#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/features/quad_detector.h"
#include "fuzzy_visual_servo/learning/online_learning.h"
#include "fuzzy_visual_servo/sim/camera_faults.h"
#include "fuzzy_visual_servo/sim/camera_renderer.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
const std::string kSource = FVS_SOURCE_DIR;

/// Parameter name -> default, as numbers (bools as 0 and 1).
using Defaults = std::map<std::string, double>;

/// The defaults a .cfg gives, from the generated Config class.
template <class Config>
Defaults cfgDefaults()
{
  Defaults d;
  for (const auto& p : Config::__getParamDescriptions__())
  {
    boost::any value;
    p->getValue(Config::__getDefault__(), value);
    if (const double* v = boost::any_cast<double>(&value))
      d[p->name] = *v;
    else if (const int* i = boost::any_cast<int>(&value))
      d[p->name] = *i;
    else if (const bool* b = boost::any_cast<bool>(&value))
      d[p->name] = *b ? 1.0 : 0.0;
  }
  return d;
}

std::optional<double> yamlValue(const std::string& file, const std::string& name)
{
  const YAML::Node node = YAML::LoadFile(kSource + "/config/" + file)[name];
  if (!node)
    return std::nullopt;
  if (node.as<std::string>() == "true" || node.as<std::string>() == "false")
    return node.as<bool>() ? 1.0 : 0.0;
  return node.as<double>();
}

/// The default column of `name`'s row in the parameter table of `section` in the nodelet
/// reference the README links (docs/nodelets.md; the text from "### <section>" to the next
/// heading); nullopt when there is none or it is no number.
std::optional<double> readmeValue(const std::string& section, const std::string& name)
{
  std::ifstream file(kSource + "/docs/nodelets.md");
  std::string line;
  bool inside = false;
  while (std::getline(file, line))
  {
    if (line.rfind("#", 0) == 0)
      inside = line == "### " + section;
    if (!inside || line.rfind("| `" + name + "` |", 0) != 0)
      continue;
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, '|');)
      cells.push_back(cell);
    if (cells.size() < 5)
      return std::nullopt;
    std::string text = cells[4];  // "", name, type, unit, default, meaning
    for (const std::string& from : { std::string("`"), std::string(" ") })
      for (std::size_t at; (at = text.find(from)) != std::string::npos && at == 0;)
        text.erase(0, from.size());
    if (text.rfind("\xe2\x88\x92", 0) == 0)  // a typographic minus
      text.replace(0, 3, "-");
    if (text.rfind("true", 0) == 0)
      return 1.0;
    if (text.rfind("false", 0) == 0)
      return 0.0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    return end == text.c_str() ? std::nullopt : std::optional<double>(v);
  }
  return std::nullopt;
}

/// Where the parameters of `cfg` (and of `startup`) disagree with the core's default in `core`
/// (where it has one), the YAML file or the README's table (which shows numbers rounded to 3
/// digits), one line each; empty when all agree.
std::vector<std::string> disagreements(const std::string& section, const std::string& yaml, const Defaults& cfg,
                                       const Defaults& core, const Defaults& startup = {})
{
  std::vector<std::string> found;
  const auto say = [&](const std::string& name, const std::string& where, std::optional<double> seen, double wanted) {
    std::ostringstream s;
    s << section << " " << name << ": " << where << " "
      << (seen ? std::to_string(*seen) : std::string("missing")) << ", not " << wanted;
    found.push_back(s.str());
  };
  const auto check = [&](const std::string& name, double value, const char* against) {
    const std::optional<double> in_yaml = yamlValue(yaml, name);
    if (!in_yaml || *in_yaml != value)
      say(name, "config/" + yaml + " (vs " + against + ")", in_yaml, value);
    const std::optional<double> in_readme = readmeValue(section, name);
    if (!in_readme || !(std::abs(*in_readme - value) <= 5e-4 * std::abs(value)))
      say(name, std::string("docs/nodelets.md (vs ") + against + ")", in_readme, value);
  };
  for (const auto& [name, value] : cfg)
  {
    if (core.count(name) && core.at(name) != value)
      say(name, "core default (vs .cfg)", core.at(name), value);
    check(name, value, ".cfg");
  }
  for (const auto& [name, value] : startup)
    check(name, value, "the core");
  return found;
}

/// The disagreements, one per line, for a failure message.
std::string lines(const std::vector<std::string>& items)
{
  std::string text;
  for (const std::string& item : items)
    text += item + "\n";
  return text;
}

#define EXPECT_AGREEMENT(...)                                                                                \
  do                                                                                                         \
  {                                                                                                          \
    const std::vector<std::string> found = disagreements(__VA_ARGS__);                                       \
    EXPECT_TRUE(found.empty()) << lines(found);                                                              \
  } while (false)

TEST(ParameterDefaults, ServoControllerAgreesEverywhere)
{
  const fvs::control::ServoParameters p;
  const fvs::learning::OnlineLearning::Options learning;
  const Defaults cfg = cfgDefaults<fvs::ServoControllerConfig>();
  EXPECT_EQ(cfg.size(), 11u);
  EXPECT_AGREEMENT("fuzzy_visual_servo/ServoController", "servo_controller.yaml", cfg,
                  { { "kp", p.kp },
                    { "position_tolerance", p.position_tolerance },
                    { "angle_tolerance", p.angle_tolerance },
                    { "approach_step", p.approach_step },
                    { "max_translation", p.max_translation },
                    { "max_rotation", p.max_rotation },
                    { "roll_gain", p.roll_gain },
                    { "track", p.track },
                    { "predict_target_motion", p.predict_target_motion },
                    { "target_position_gain", p.target_position_gain },
                    { "target_velocity_gain", p.target_velocity_gain } },
                  { { "target_distance", p.target_distance },
                    { "image_age_from_stamp", 1.0 },
                    { "stale_timeout", 2.0 },
                    { "pitch_and_roll_actuated", p.pitch_and_roll_actuated },
                    { "learn_class", learning.trajectory_class },
                    { "learning_hold_samples", double(learning.hold_samples) } });
}

TEST(ParameterDefaults, FeatureExtractorAgreesEverywhere)
{
  const fvs::features::QuadDetectorConfig d;
  EXPECT_AGREEMENT("fuzzy_visual_servo/FeatureExtractor", "feature_extractor.yaml",
                  cfgDefaults<fvs::FeatureExtractorConfig>(),
                  { { "threshold_mode", d.threshold_mode == fvs::features::ThresholdMode::Otsu ? 0.0 : 1.0 },
                    { "threshold_value", d.fixed_threshold },
                    { "min_area", d.min_area },
                    { "subpixel_window", d.subpixel_window },
                    { "ambiguity_ratio", d.ambiguity_ratio },
                    { "decimation", d.decimation } });
}

TEST(ParameterDefaults, FuzzyEstimatorAgreesEverywhere)
{
  const fvs::estimation::EstimatorParameters e;
  EXPECT_AGREEMENT("fuzzy_visual_servo/FuzzyEstimator", "fuzzy_estimator.yaml", cfgDefaults<fvs::FuzzyEstimatorConfig>(),
                  { { "roll_scale", e.roll_scale }, { "perspective_size_correction", e.perspective_size_correction } });
}

TEST(ParameterDefaults, ScaraSimAgreesEverywhere)
{
  // The render settings and every camera fault (issue 25: occlusion_samples was 0 in the core
  // struct and 1 in the cfg, unnoticed while only noise and blur were compared).
  const fvs::sim::RenderSettings r;
  const fvs::sim::FaultSettings f;
  EXPECT_AGREEMENT("fuzzy_visual_servo/ScaraSim", "scara_sim.yaml", cfgDefaults<fvs::ScaraSimConfig>(),
                  { { "noise_sigma", r.noise_sigma },
                    { "blur_sigma", r.blur_sigma },
                    { "drop_probability", f.drop_probability },
                    { "delay_samples", static_cast<double>(f.delay_samples) },
                    { "jitter_ms", f.jitter_ms },
                    { "repeat_probability", f.repeat_probability },
                    { "occlusion_start", static_cast<double>(f.occlusion_start) },
                    { "occlusion_samples", static_cast<double>(f.occlusion_samples) },
                    { "exposure_start", static_cast<double>(f.exposure_start) },
                    { "exposure_ev", f.exposure_ev },
                    { "fault_seed", static_cast<double>(f.seed) } },
                  { { "start_paused", 0.0 } });
}

TEST(ParameterDefaults, TheCheckSeesADisagreement)
{
  // A core default, or a .cfg default, that differs from the rest is reported, where it differs.
  const Defaults cfg = cfgDefaults<fvs::ServoControllerConfig>();
  const std::string section = "fuzzy_visual_servo/ServoController";
  const std::vector<std::string> core = disagreements(section, "servo_controller.yaml", cfg, { { "kp", 0.71 } });
  ASSERT_EQ(core.size(), 1u) << lines(core);
  EXPECT_NE(core[0].find("kp: core default"), std::string::npos) << core[0];
  Defaults other = cfg;
  other["kp"] = 0.71;
  const std::vector<std::string> everywhere = disagreements(section, "servo_controller.yaml", other, {});
  ASSERT_EQ(everywhere.size(), 2u) << lines(everywhere);
  EXPECT_NE(everywhere[0].find("servo_controller.yaml"), std::string::npos) << everywhere[0];
  EXPECT_NE(everywhere[1].find("docs/nodelets.md"), std::string::npos) << everywhere[1];
  EXPECT_FALSE(readmeValue(section, "no_such_parameter"));
  EXPECT_FALSE(readmeValue("fuzzy_visual_servo/NoSuchNodelet", "kp"));
}

}  // namespace
