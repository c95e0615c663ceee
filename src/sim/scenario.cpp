#include "fuzzy_visual_servo/sim/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/common/plant.h"
#include "fuzzy_visual_servo/io/yaml_io.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
/// Reads dotted field paths ("timing.physics_step") and names the file and field in every error.
class FieldReader
{
public:
  FieldReader(const YAML::Node& root, const std::string& source) : root_(root), source_(source) {}

  double number(const std::string& field) const
  {
    const YAML::Node node = find(field);
    try
    {
      const double value = node.as<double>();
      if (!std::isfinite(value))
        fail(field, "must be a finite number");
      return value;
    }
    catch (const YAML::Exception&)
    {
      fail(field, "must be a number");
    }
  }

  /// Whether an optional field is given.
  bool has(const std::string& field) const
  {
    try
    {
      find(field);
      return true;
    }
    catch (const std::invalid_argument&)
    {
      return false;
    }
  }

  std::string text(const std::string& field) const
  {
    const YAML::Node node = find(field);
    if (!node.IsScalar())
      fail(field, "must be a string");
    return node.as<std::string>();
  }

  long long integer(const std::string& field) const
  {
    const YAML::Node node = find(field);
    try
    {
      return node.as<long long>();
    }
    catch (const YAML::Exception&)
    {
      fail(field, "must be an integer");
    }
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const std::string& field) const
  {
    return vectorOf<N>(find(field), field);
  }

  std::vector<Eigen::Vector3d> points(const std::string& field, std::size_t count) const
  {
    const YAML::Node node = find(field);
    if (!node.IsSequence() || node.size() != count)
      fail(field, "must be a list of " + std::to_string(count) + " [x, y, z] points");
    std::vector<Eigen::Vector3d> out;
    for (std::size_t i = 0; i < count; ++i)
      out.push_back(vectorOf<3>(node[i], field + "[" + std::to_string(i) + "]"));
    return out;
  }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const
  {
    throw std::invalid_argument(source_ + ": field '" + field + "' " + what);
  }

  /// Refuses a key of the file (after `extends`) that no read above asked for: a typo such as
  /// `focal_lenght`, or a field this build does not have, would otherwise be ignored without a
  /// word and the run made with the default.
  void refuseUnknownFields() const { refuseUnknown(root_, ""); }

private:
  void refuseUnknown(const YAML::Node& node, const std::string& prefix) const
  {
    for (const auto& item : node)
    {
      const std::string field = (prefix.empty() ? "" : prefix + ".") + item.first.as<std::string>();
      if (asked_.count(field) == 0)
        fail(field, "is not a scenario field (a typo? docs/file_formats.md lists them)");
      if (item.second.IsMap() && prefixes_.count(field) > 0)
        refuseUnknown(item.second, field);
    }
  }

  YAML::Node find(const std::string& field) const
  {
    // Every field asked for, and each mapping on its way, is known (refuseUnknownFields()).
    asked_.insert(field);
    for (std::size_t dot = field.find('.'); dot != std::string::npos; dot = field.find('.', dot + 1))
    {
      asked_.insert(field.substr(0, dot));
      prefixes_.insert(field.substr(0, dot));
    }
    // Copies, never assignments: assigning a yaml-cpp node writes through to the tree.
    std::vector<YAML::Node> chain{ root_ };
    std::stringstream path(field);
    std::string key;
    while (std::getline(path, key, '.'))
    {
      const YAML::Node& parent = chain.back();
      if (!parent.IsMap())
        fail(field, "is missing");
      const YAML::Node child = parent[key];
      if (!child.IsDefined() || child.IsNull())
        fail(field, "is missing");
      chain.push_back(child);
    }
    return chain.back();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vectorOf(const YAML::Node& node, const std::string& field) const
  {
    if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N))
      fail(field, "must be a list of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i)
    {
      try
      {
        v[i] = node[i].as<double>();
      }
      catch (const YAML::Exception&)
      {
        fail(field, "must be a list of " + std::to_string(N) + " numbers");
      }
      if (!std::isfinite(v[i]))
        fail(field, "must hold finite numbers");
    }
    return v;
  }

  YAML::Node root_;
  std::string source_;
  mutable std::set<std::string> asked_, prefixes_;
};

constexpr int kMaxExtends = 8;

YAML::Node loadTree(const std::string& yaml_text, const std::string& source, int depth);

/// `over` laid over `base`: mappings merged key by key, anything else replaced.
YAML::Node overlay(const YAML::Node& base, const YAML::Node& over)
{
  if (!base.IsMap() || !over.IsMap())
    return YAML::Clone(over);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& item : over)
  {
    const std::string key = item.first.as<std::string>();
    merged[key] = merged[key] ? overlay(merged[key], item.second) : YAML::Clone(item.second);
  }
  return merged;
}

std::string readScenarioFile(const std::string& path)
{
  return io::readTextFile(path);  // a regular file of bounded size, never a blocking FIFO
}

YAML::Node loadFileTree(const std::string& path, int depth)
{
  return loadTree(readScenarioFile(path), path, depth);
}

YAML::Node loadTree(const std::string& yaml_text, const std::string& source, int depth)
{
  YAML::Node root;
  try
  {
    root = YAML::Load(yaml_text);
  }
  catch (const YAML::Exception& e)
  {
    throw std::runtime_error(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap())
    throw std::runtime_error(source + ": expected a YAML mapping at the top level");
  const YAML::Node extends = root["extends"];
  if (!extends)
    return root;
  if (!extends.IsScalar())
    throw std::invalid_argument(source + ": field 'extends' must be the path of another scenario file");
  if (depth >= kMaxExtends)
    throw std::runtime_error(source + ": field 'extends' chains more than " + std::to_string(kMaxExtends) +
                             " files (a loop?)");
  const std::filesystem::path base = std::filesystem::path(source).parent_path() / extends.as<std::string>();
  YAML::Node own = YAML::Clone(root);
  own.remove("extends");
  return overlay(loadFileTree(base.string(), depth + 1), own);
}

bool isMultiple(double period, double step)
{
  const double ratio = period / step;
  return ratio >= 1.0 - 1e-9 && std::fabs(ratio - std::round(ratio)) < 1e-6;
}

}  // namespace

std::string toString(RobotKind kind)
{
  return kind == RobotKind::Scara ? "scara" : "free_camera";
}

RobotKind parseRobotKind(const std::string& text)
{
  if (text == "scara")
    return RobotKind::Scara;
  if (text == "free_camera")
    return RobotKind::FreeCamera;
  throw std::invalid_argument("unknown robot kind '" + text + "' (expected 'scara' or 'free_camera')");
}

Scenario parseScenario(const std::string& yaml_text, const std::string& source)
{
  const YAML::Node root = loadTree(yaml_text, source, 0);
  const FieldReader r(root, source);

  Scenario s;
  s.source = source;
  s.timing.physics_step = r.number("timing.physics_step");
  s.timing.control_period = r.number("timing.control_period");
  s.timing.visual_period = r.number("timing.visual_period");
  const long long delay = r.integer("timing.command_delay_samples");
  if (delay < 0 || delay > kMaxCommandDelaySamples)
    r.fail("timing.command_delay_samples", "must be between 0 and " + std::to_string(kMaxCommandDelaySamples));
  s.timing.command_delay_samples = static_cast<int>(delay);

  s.motion.lag_pole = r.number("motion.lag_pole");
  s.motion.rotation_lag_pole = r.number("motion.rotation_lag_pole");
  s.motion.max_translation_per_sample = r.number("motion.max_translation_per_sample");
  s.motion.max_rotation_per_sample = r.number("motion.max_rotation_per_sample");
  s.motion.linear_move_acceleration = r.number("motion.linear_move_acceleration");
  s.motion.arrival_position_tolerance = r.number("motion.arrival_position_tolerance");
  s.motion.arrival_yaw_tolerance = r.number("motion.arrival_yaw_tolerance");

  s.servo.bandwidth = r.number("servo.bandwidth");
  s.servo.damping_ratio = r.number("servo.damping_ratio");
  s.servo.gravity = r.vector<3>("servo.gravity");
  s.servo.home_joints = r.vector<4>("servo.home_joints");

  s.camera.focal_length = r.number("camera.focal_length");
  s.camera.sensor_width = r.number("camera.sensor_width");
  s.camera.sensor_height = r.number("camera.sensor_height");
  const long long width = r.integer("camera.width");
  const long long height = r.integer("camera.height");
  if (width < 1 || width > 100000)
    r.fail("camera.width", "must be between 1 and 100000");
  if (height < 1 || height > 100000)
    r.fail("camera.height", "must be between 1 and 100000");
  s.camera.width = static_cast<int>(width);
  s.camera.height = static_cast<int>(height);
  if (r.has("camera.principal_point_offset"))
    s.camera.principal_point_offset = r.vector<2>("camera.principal_point_offset");
  if (r.has("camera.distortion"))
  {
    const Eigen::Matrix<double, 5, 1> d = r.vector<5>("camera.distortion");
    for (int i = 0; i < 5; ++i)
      s.camera.distortion.coefficients[static_cast<std::size_t>(i)] = d[i];
  }

  s.render.background = r.number("render.background");
  s.render.foreground = r.number("render.foreground");
  s.render.noise_sigma = r.number("render.noise_sigma");
  s.render.blur_sigma = r.number("render.blur_sigma");
  if (r.has("render.vignetting"))
    s.render.vignetting = r.number("render.vignetting");
  if (r.has("render.full_well"))
    s.render.full_well = r.number("render.full_well");
  if (r.has("render.exposure_time"))
    s.render.exposure_time = r.number("render.exposure_time");
  const long long seed = r.integer("seed");
  if (seed < 0)
    r.fail("seed", "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);

  s.object.side = r.number("object.side");
  s.object.centre = r.vector<3>("object.centre");
  s.object.yaw = r.number("object.yaw");
  s.object.pitch = r.number("object.pitch");

  s.start.position = r.vector<3>("start.camera_position");
  s.start.yaw = r.number("start.camera_yaw");
  if (r.has("start.camera_pitch"))
    s.start.pitch = r.number("start.camera_pitch");
  if (r.has("start.camera_roll"))
    s.start.roll = r.number("start.camera_roll");

  if (r.has("robot.kind"))
  {
    const std::string kind = r.text("robot.kind");
    try
    {
      s.robot.kind = parseRobotKind(kind);
    }
    catch (const std::invalid_argument&)
    {
      r.fail("robot.kind", "must be 'scara' or 'free_camera', not '" + kind + "'");
    }
  }
  if (r.has("robot.mass"))
    s.robot.mass = r.number("robot.mass");
  if (r.has("robot.size"))
    s.robot.size = r.number("robot.size");

  s.points.target = r.vector<3>("points.target");
  s.points.learning_starts = r.points("points.learning_starts", 4);
  s.points.test_starts = r.points("points.test_starts", 4);
  if (r.has("points.test_start_angles"))
    s.points.test_start_angles = r.points("points.test_start_angles", 4);

  s.tracking.object_start = r.vector<3>("tracking.object_start");
  s.tracking.object_end = r.vector<3>("tracking.object_end");
  s.tracking.object_speed = r.number("tracking.object_speed");
  s.tracking.object_yaw = r.number("tracking.object_yaw");
  s.tracking.camera_start = r.vector<3>("tracking.camera_start");

  if (r.has("benchmark"))
  {
    BenchmarkEnvelope e;
    e.x = r.vector<2>("benchmark.x");
    e.y = r.vector<2>("benchmark.y");
    e.z = r.vector<2>("benchmark.z");
    e.yaw = r.vector<2>("benchmark.yaw");
    if (r.has("benchmark.pitch"))
      e.pitch = r.vector<2>("benchmark.pitch");
    if (r.has("benchmark.roll"))
      e.roll = r.vector<2>("benchmark.roll");
    s.benchmark = e;
  }

  r.refuseUnknownFields();
  validateScenario(s);
  return s;
}

Plant Scenario::plant() const
{
  Plant p;
  p.visual_period = timing.visual_period;
  p.command_delay_samples = timing.command_delay_samples;
  p.lag_pole = motion.lag_pole;
  p.rotation_lag_pole = motion.rotation_lag_pole;
  p.max_translation = motion.max_translation_per_sample;
  p.max_rotation = motion.max_rotation_per_sample;
  return p;
}

Scenario loadScenario(const std::string& path)
{
  return parseScenario(readScenarioFile(path), path);
}

void validateScenario(const Scenario& s)
{
  const auto fail = [&s](const std::string& field, const std::string& what) {
    throw std::invalid_argument(s.source + ": field '" + field + "' " + what);
  };
  const auto positive = [&fail](double value, const std::string& field) {
    if (!(value > 0.0) || !std::isfinite(value))
      fail(field, "must be positive");
  };
  const auto non_negative = [&fail](double value, const std::string& field) {
    if (!(value >= 0.0) || !std::isfinite(value))
      fail(field, "must be >= 0");
  };

  positive(s.timing.physics_step, "timing.physics_step");
  // Bounded work per visual sample (issue 26): 1e-7 s ran past every timeout without output.
  if (!(s.timing.physics_step >= kMinPhysicsStep))
    fail("timing.physics_step", "must be at least " + io::formatDouble(kMinPhysicsStep) + " s");
  positive(s.timing.control_period, "timing.control_period");
  positive(s.timing.visual_period, "timing.visual_period");
  if (!isMultiple(s.timing.control_period, s.timing.physics_step))
    fail("timing.control_period", "must be a whole multiple of timing.physics_step");
  if (!isMultiple(s.timing.visual_period, s.timing.control_period))
    fail("timing.visual_period", "must be a whole multiple of timing.control_period");
  if (s.timing.visual_period / s.timing.physics_step > kMaxPhysicsStepsPerVisualSample + 0.5)
    fail("timing.visual_period", "must be at most " + std::to_string(kMaxPhysicsStepsPerVisualSample) +
                                     " physics steps (timing.physics_step) long: the work of one image stays bounded");
  if (s.timing.command_delay_samples < 0)
    fail("timing.command_delay_samples", "must be >= 0");

  positive(s.motion.lag_pole, "motion.lag_pole");
  positive(s.motion.rotation_lag_pole, "motion.rotation_lag_pole");
  positive(s.motion.max_translation_per_sample, "motion.max_translation_per_sample");
  positive(s.motion.max_rotation_per_sample, "motion.max_rotation_per_sample");
  if (s.motion.max_rotation_per_sample > M_PI)
    fail("motion.max_rotation_per_sample", "must be at most pi");
  positive(s.motion.linear_move_acceleration, "motion.linear_move_acceleration");
  positive(s.motion.arrival_position_tolerance, "motion.arrival_position_tolerance");
  positive(s.motion.arrival_yaw_tolerance, "motion.arrival_yaw_tolerance");

  positive(s.servo.bandwidth, "servo.bandwidth");
  positive(s.servo.damping_ratio, "servo.damping_ratio");
  // The explicit integration of a stiff servo stays stable and accurate well inside this bound.
  if (s.servo.bandwidth * s.timing.physics_step > 0.5)
    fail("servo.bandwidth", "times timing.physics_step must be at most 0.5 for a stable servo");
  if (!s.servo.gravity.allFinite())
    fail("servo.gravity", "must be finite");
  if (!s.servo.home_joints.allFinite())
    fail("servo.home_joints", "must be finite");

  positive(s.camera.focal_length, "camera.focal_length");
  positive(s.camera.sensor_width, "camera.sensor_width");
  positive(s.camera.sensor_height, "camera.sensor_height");
  if (s.camera.width < 1)
    fail("camera.width", "must be positive");
  if (s.camera.height < 1)
    fail("camera.height", "must be positive");
  if (static_cast<long long>(s.camera.width) * s.camera.height > kMaxCameraPixels)
    fail("camera.width", "times camera.height must be at most " + std::to_string(kMaxCameraPixels) +
                             " pixels: one image stays a bounded allocation");
  const CameraIntrinsics k = s.camera.intrinsics();
  if (!(k.cx > 0.0 && k.cx < s.camera.width - 1.0 && k.cy > 0.0 && k.cy < s.camera.height - 1.0))
    fail("camera.principal_point_offset", "puts the principal point outside the image");
  try
  {
    checkLensDistortion(s.camera.distortion, k, "distortion");
  }
  catch (const std::invalid_argument& e)
  {
    fail("camera.distortion", std::string(e.what()).substr(std::string("distortion: ").size()));
  }

  if (!std::isfinite(s.render.background))
    fail("render.background", "must be finite");
  if (!std::isfinite(s.render.foreground))
    fail("render.foreground", "must be finite");
  non_negative(s.render.noise_sigma, "render.noise_sigma");
  non_negative(s.render.blur_sigma, "render.blur_sigma");
  if (!(s.render.vignetting >= 0.0 && s.render.vignetting < 1.0))
    fail("render.vignetting", "must be in [0, 1) (the light's fall-off at the farthest image corner; 0 = off)");
  if (!(s.render.full_well == 0.0 || (s.render.full_well >= 1.0 && s.render.full_well <= 1e9)))
    fail("render.full_well", "must be 0 (no shot noise) or in [1, 1e9] electrons at grey level 255");
  // The motion during an exposure is taken over the last control period (ScaraSimulator).
  if (!(s.render.exposure_time >= 0.0 && s.render.exposure_time <= s.timing.control_period))
    fail("render.exposure_time", "must be in [0, timing.control_period] s (0 = an instant)");

  positive(s.object.side, "object.side");
  if (!s.object.centre.allFinite())
    fail("object.centre", "must be finite");
  if (!std::isfinite(s.object.yaw))
    fail("object.yaw", "must be finite");
  if (!std::isfinite(s.object.pitch))
    fail("object.pitch", "must be finite");
  if (!s.start.position.allFinite())
    fail("start.camera_position", "must be finite");
  if (!std::isfinite(s.start.yaw))
    fail("start.camera_yaw", "must be finite");
  if (!(std::fabs(s.start.pitch) < 0.5 * M_PI))
    fail("start.camera_pitch", "must be finite and within (-pi/2, pi/2)");
  if (!std::isfinite(s.start.roll))
    fail("start.camera_roll", "must be finite");
  if (s.robot.kind == RobotKind::Scara && (s.start.pitch != 0.0 || s.start.roll != 0.0))
    fail("start.camera_pitch", "and start.camera_roll must be 0 on the SCARA (robot.kind 'scara'), whose line of sight stays horizontal");
  positive(s.robot.mass, "robot.mass");
  positive(s.robot.size, "robot.size");
  if (s.points.learning_starts.size() != 4)
    fail("points.learning_starts", "must hold 4 points");
  if (s.points.test_starts.size() != 4)
    fail("points.test_starts", "must hold 4 points");
  if (!s.points.test_start_angles.empty() && s.points.test_start_angles.size() != 4)
    fail("points.test_start_angles", "must hold 4 [yaw, pitch, roll] triples when given");
  for (const Eigen::Vector3d& angles : s.points.test_start_angles)
  {
    if (!angles.allFinite() || !(std::fabs(angles.y()) < 0.5 * M_PI))
      fail("points.test_start_angles", "must be finite, |pitch| < pi/2");
    if (s.robot.kind == RobotKind::Scara && (angles.y() != 0.0 || angles.z() != 0.0))
      fail("points.test_start_angles", "must have pitch and roll 0 on the SCARA");
  }
  non_negative(s.tracking.object_speed, "tracking.object_speed");
  if (s.benchmark)
  {
    const BenchmarkEnvelope& e = *s.benchmark;
    for (const auto& [range, field] : { std::pair<const Eigen::Vector2d*, const char*>{ &e.x, "benchmark.x" },
                                        { &e.y, "benchmark.y" }, { &e.z, "benchmark.z" },
                                        { &e.yaw, "benchmark.yaw" }, { &e.pitch, "benchmark.pitch" },
                                        { &e.roll, "benchmark.roll" } })
      if (!range->allFinite() || !(range->x() <= range->y()))
        fail(field, "must be a finite range [low, high] with low <= high");
    if (!(std::fabs(e.pitch.x()) < 0.5 * M_PI) || !(std::fabs(e.pitch.y()) < 0.5 * M_PI))
      fail("benchmark.pitch", "must lie within (-pi/2, pi/2)");
    if (!(std::fabs(e.yaw.x()) <= M_PI) || !(std::fabs(e.yaw.y()) <= M_PI) || !(std::fabs(e.roll.x()) <= M_PI) ||
        !(std::fabs(e.roll.y()) <= M_PI))
      fail("benchmark.yaw", "and benchmark.roll must lie within [-pi, pi]");
    if (s.robot.kind == RobotKind::Scara && (e.pitch.cwiseAbs().maxCoeff() != 0.0 || e.roll.cwiseAbs().maxCoeff() != 0.0))
      fail("benchmark.pitch", "and benchmark.roll must be [0, 0] on the SCARA, whose line of sight stays horizontal");
  }
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
