#include <cmath>
#include <cstdio>
#include <fstream>
#include <array>
#include <algorithm>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/sim/scara_simulator.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr double EPS = 1e-12;

class ScenarioTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    path_ = std::string(FVS_SOURCE_DIR) + "/config/scenario_paper.yaml";
    std::ifstream file(path_);
    std::stringstream text;
    text << file.rdbuf();
    text_ = text.str();
  }

  /// The paper scenario with one edit applied, as YAML text.
  std::string edited(const std::function<void(YAML::Node&)>& edit) const
  {
    YAML::Node root = YAML::Load(text_);
    edit(root);
    YAML::Emitter out;
    out << root;
    return out.c_str();
  }

  /// Message of the std::invalid_argument thrown for the text; empty when nothing is thrown.
  static std::string rejection(const std::string& yaml)
  {
    try
    {
      parseScenario(yaml, "edited.yaml");
    }
    catch (const std::invalid_argument& e)
    {
      return e.what();
    }
    return "";
  }

  std::string path_;
  std::string text_;
};

TEST_F(ScenarioTest, PaperScenarioHoldsThePapersNumbers)
{
  const Scenario s = loadScenario(path_);
  EXPECT_EQ(s.source, path_);
  EXPECT_NEAR(s.timing.control_period, 0.040, EPS);
  EXPECT_NEAR(s.timing.visual_period, 0.160, EPS);
  EXPECT_NEAR(s.motion.lag_pole, 6.5, EPS);
  EXPECT_NEAR(s.motion.max_translation_per_sample, 0.011, EPS);
  EXPECT_LT((s.points.target - Eigen::Vector3d(0.253, 0.558, 0.108)).norm(), EPS);
  ASSERT_EQ(s.points.learning_starts.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_LT((s.points.learning_starts[i] - Eigen::Vector3d(0.130 + 0.02 * i, 0.558, 0.108)).norm(), EPS);
  ASSERT_EQ(s.points.test_starts.size(), 4u);
  EXPECT_LT((s.points.test_starts[2] - Eigen::Vector3d(0.130, 0.6396, 0.108)).norm(), EPS);
  const CameraIntrinsics k = s.camera.intrinsics();
  EXPECT_NEAR(k.fx, 750.0, 1e-9);
  EXPECT_NEAR(k.fy, 750.0, 1e-9);
  EXPECT_NEAR(k.cx, 319.5, EPS);
  // T sits 24.7 cm in front of the object, on its line of sight.
  EXPECT_NEAR((s.object.centre - s.points.target).norm(), 0.247, 1e-9);
  EXPECT_NEAR(s.tracking.object_speed, 0.003, EPS);
}

TEST_F(ScenarioTest, BadFieldsAreRejectedNamingTheFileAndField)
{
  struct Case
  {
    std::string field;
    std::function<void(YAML::Node&)> edit;
  };
  const Case cases[] = {
    { "timing.control_period", [](YAML::Node& r) { r["timing"]["control_period"] = 0.0415; } },
    { "timing.visual_period", [](YAML::Node& r) { r["timing"]["visual_period"] = 0.150; } },
    { "timing.physics_step", [](YAML::Node& r) { r["timing"]["physics_step"] = -0.001; } },
    { "timing.physics_step", [](YAML::Node& r) { r["timing"]["physics_step"] = 1.0e-7; } },
    { "timing.command_delay_samples", [](YAML::Node& r) { r["timing"]["command_delay_samples"] = 11; } },
    { "benchmark.x", [](YAML::Node& r) { r["benchmark"]["x"][0] = 0.3; } },
    { "benchmark.pitch", [](YAML::Node& r) { r["benchmark"]["pitch"] = YAML::Load("[-0.1, 0.1]"); } },
    { "timing.command_delay_samples", [](YAML::Node& r) { r["timing"]["command_delay_samples"] = "one"; } },
    { "motion.lag_pole", [](YAML::Node& r) { r["motion"].remove("lag_pole"); } },
    { "motion.max_translation_per_sample", [](YAML::Node& r) { r["motion"]["max_translation_per_sample"] = 0.0; } },
    { "servo.bandwidth", [](YAML::Node& r) { r["servo"]["bandwidth"] = 2000.0; } },
    { "servo.home_joints", [](YAML::Node& r) { r["servo"]["home_joints"].push_back(1.0); } },
    { "camera.width", [](YAML::Node& r) { r["camera"]["width"] = 0; } },
    { "render.noise_sigma", [](YAML::Node& r) { r["render"]["noise_sigma"] = -2.0; } },
    { "seed", [](YAML::Node& r) { r["seed"] = -1; } },
    { "object.centre", [](YAML::Node& r) { r["object"]["centre"] = "middle"; } },
    { "object.side", [](YAML::Node& r) { r["object"]["side"] = ".nan"; } },
    { "points.learning_starts", [](YAML::Node& r) { r["points"]["learning_starts"].remove(0); } },
    { "points.test_starts[1]", [](YAML::Node& r) { r["points"]["test_starts"][1][2] = "high"; } },
    { "tracking", [](YAML::Node& r) { r.remove("tracking"); } },
    // Issue 23: a key the package does not know was ignored without a word.
    { "camera.focal_lenght", [](YAML::Node& r) { r["camera"]["focal_lenght"] = 0.006; } },
    // camera.distortion now exists: a lens that folds the image, or not five coefficients.
    { "camera.distortion", [](YAML::Node& r) { r["camera"]["distortion"] = YAML::Load("[-1.5, 0, 0, 0, 0]"); } },
    { "camera.distortion", [](YAML::Node& r) { r["camera"]["distortion"] = YAML::Load("[-0.3, 0]"); } },
    { "camera.distortion", [](YAML::Node& r) { r["camera"]["distortion"] = YAML::Load("[0, 0, .nan, 0, 0]"); } },
    // render.exposure_time now exists (motion blur): longer than a control period is refused.
    { "render.exposure_time", [](YAML::Node& r) { r["render"]["exposure_time"] = 0.05; } },
    { "render.exposure_time", [](YAML::Node& r) { r["render"]["exposure_time"] = -0.01; } },
    { "benchmark.yaw_range", [](YAML::Node& r) { r["benchmark"]["yaw_range"] = YAML::Load("[-0.1, 0.1]"); } },
    { "lens", [](YAML::Node& r) { r["lens"] = "wide"; } },
    // Issue 23, item 4: vignetting and shot noise, optional, in their ranges.
    { "render.vignetting", [](YAML::Node& r) { r["render"]["vignetting"] = 1.0; } },
    { "render.vignetting", [](YAML::Node& r) { r["render"]["vignetting"] = -0.2; } },
    { "render.full_well", [](YAML::Node& r) { r["render"]["full_well"] = 0.5; } },
    { "render.full_well", [](YAML::Node& r) { r["render"]["full_well"] = ".inf"; } },
  };
  for (const Case& c : cases)
  {
    const std::string message = rejection(edited(c.edit));
    EXPECT_NE(message.find("edited.yaml"), std::string::npos) << c.field << ": " << message;
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << ": " << message;
  }
}

TEST(DistortedCameraScenario, HoldsItsLensAndThePapersPinholeHasNone)
{
  const std::string config = std::string(FVS_SOURCE_DIR) + "/config/";
  const Scenario distorted = loadScenario(config + "scenario_distorted_camera.yaml");
  EXPECT_EQ(distorted.camera.distortion.coefficients, (std::array<double, 5>{ -0.3, 0.0, 0.0, 0.0, 0.0 }));
  EXPECT_EQ(distorted.camera.intrinsics(), loadScenario(config + "scenario_paper.yaml").camera.intrinsics());
  EXPECT_TRUE(loadScenario(config + "scenario_paper.yaml").camera.distortion.isPinhole());
}

TEST_F(ScenarioTest, UnreadableOrMalformedFilesAreRejectedNamingTheFile)
{
  try
  {
    loadScenario(path_ + ".missing");
    FAIL() << "no exception";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("scenario_paper.yaml.missing"), std::string::npos);
  }
  EXPECT_THROW(parseScenario("timing: [unclosed", "broken.yaml"), std::runtime_error);
  EXPECT_THROW(parseScenario("- just\n- a list\n", "list.yaml"), std::runtime_error);
}

TEST_F(ScenarioTest, ValidationCatchesBadValuesSetInCode)
{
  Scenario s = loadScenario(path_);
  s.motion.rotation_lag_pole = 0.0;
  EXPECT_THROW(validateScenario(s), std::invalid_argument);
  s = loadScenario(path_);
  s.render.blur_sigma = std::nan("");
  EXPECT_THROW(validateScenario(s), std::invalid_argument);
}

TEST_F(ScenarioTest, AFileThatExtendsAnotherOverridesOnlyWhatItNames)
{
  const std::string dir = std::string(FVS_SOURCE_DIR) + "/test/ros";
  const Scenario base = loadScenario(path_);
  const Scenario other = loadScenario(dir + "/scenario_anisotropic_camera.yaml");
  // The camera block is merged key by key: what the file names changes, the rest is the base's.
  EXPECT_EQ(other.camera.focal_length, base.camera.focal_length);
  EXPECT_EQ(other.camera.width, base.camera.width);
  EXPECT_NEAR(other.camera.intrinsics().fx, 800.0, 1e-9);
  EXPECT_NEAR(other.camera.intrinsics().fy, 703.125, 1e-9);
  EXPECT_NEAR(other.camera.intrinsics().cx, 300.0, 1e-9);
  EXPECT_NEAR(other.camera.intrinsics().cy, 260.0, 1e-9);
  EXPECT_EQ(other.points.target, base.points.target);
  EXPECT_EQ(other.timing.visual_period, base.timing.visual_period);
  // Relative to the file that extends, and named in errors.
  const std::string relative = "extends: scenario_paper.yaml\nseed: 7\n";
  EXPECT_EQ(parseScenario(relative, std::string(FVS_SOURCE_DIR) + "/config/edited.yaml").seed, 7u);
  // The optional render keys: off in the paper's camera, read where a file names them.
  EXPECT_EQ(base.render.vignetting, 0.0);
  EXPECT_EQ(base.render.full_well, 0.0);
  const Scenario lit = parseScenario("extends: scenario_paper.yaml\nrender: {vignetting: 0.3, full_well: 5000}\n",
                                     std::string(FVS_SOURCE_DIR) + "/config/edited.yaml");
  EXPECT_EQ(lit.render.vignetting, 0.3);
  EXPECT_EQ(lit.render.full_well, 5000.0);
  EXPECT_EQ(lit.render.noise_sigma, base.render.noise_sigma);
  try
  {
    parseScenario("extends: missing.yaml\n", dir + "/edited.yaml");
    ADD_FAILURE() << "a missing base was accepted";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
  }
}

TEST_F(ScenarioTest, ExtendsLoopsAndPrincipalPointsOutsideTheImageAreRefused)
{
  const std::string self = std::string(::testing::TempDir()) + "/fvs_scenario_loop.yaml";
  {
    std::ofstream file(self);
    file << "extends: fvs_scenario_loop.yaml\n";
  }
  EXPECT_THROW(loadScenario(self), std::runtime_error);
  std::remove(self.c_str());
  const std::string message = rejection(edited([](YAML::Node& root) {
    root["camera"]["principal_point_offset"] = std::vector<double>{ 400.0, 0.0 };
  }));
  EXPECT_NE(message.find("camera.principal_point_offset"), std::string::npos) << message;
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
// Bounded work (issue 26): clocks drawn over many decades, each either refused naming a timing
// field (or the servo bandwidth that a long step makes unstable) or accepted with at most
// kMaxPhysicsStepsPerVisualSample physics steps per image; a few accepted ones then simulate
// one visual sample, which takes exactly that many steps.
TEST_F(ScenarioTest, EveryAcceptedClockSimulatesAnImageInABoundedNumberOfSteps)
{
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> decade(-8.0, 0.0);
  std::uniform_real_distribution<double> log_multiple(0.0, std::log(3000.0));
  const auto multiple = [&](std::mt19937& g) { return std::round(std::exp(log_multiple(g))); };
  std::bernoulli_distribution whole(0.8);
  std::size_t accepted = 0, refused = 0, simulated = 0;
  for (int i = 0; i < 400; ++i)
  {
    const double physics = std::pow(10.0, decade(rng));
    // Mostly whole multiples, as a user writes them; sometimes not.
    const double control = physics * (whole(rng) ? multiple(rng) : multiple(rng) + 0.37);
    const double visual = control * (whole(rng) ? multiple(rng) : multiple(rng) + 0.5);
    const std::string yaml = edited([&](YAML::Node& root) {
      root["timing"]["physics_step"] = physics;
      root["timing"]["control_period"] = control;
      root["timing"]["visual_period"] = visual;
    });
    Scenario s;
    try
    {
      s = parseScenario(yaml, "edited.yaml");
    }
    catch (const std::invalid_argument& e)
    {
      const std::string why = e.what();
      EXPECT_TRUE(why.find("edited.yaml") != std::string::npos &&
                  (why.find("timing.") != std::string::npos || why.find("servo.bandwidth") != std::string::npos))
          << why;
      ++refused;
      continue;
    }
    ++accepted;
    const double steps = s.timing.visual_period / s.timing.physics_step;
    EXPECT_GE(s.timing.physics_step, kMinPhysicsStep);
    EXPECT_LE(steps, kMaxPhysicsStepsPerVisualSample + 0.5) << physics << " " << control << " " << visual;
    if (simulated < 3)
    {
      ScaraSimulator sim(s, std::string(FVS_SOURCE_DIR) + "/urdf/scara.urdf");
      const VisualSample sample = sim.stepVisualSample();
      EXPECT_NEAR(sample.time, s.timing.visual_period, 1e-9 * std::max(1.0, s.timing.visual_period));
      EXPECT_FALSE(sample.image.empty());
      ++simulated;
    }
  }
  // The draws reached both sides of every bound.
  EXPECT_GT(accepted, 20u);
  EXPECT_GT(refused, 100u);
  EXPECT_EQ(simulated, 3u);
}

/// Every number of the YAML tree under `node`, each scaled with probability `p` by a factor of
/// 10^U(-4, 4), its sign flipped now and then, or set to 0; integers stay integers.
void perturbNumbers(YAML::Node node, std::mt19937& rng, double p)
{
  if (node.IsMap())
  {
    for (auto it = node.begin(); it != node.end(); ++it)
      perturbNumbers(it->second, rng, p);
    return;
  }
  if (node.IsSequence())
  {
    for (std::size_t i = 0; i < node.size(); ++i)
      perturbNumbers(node[i], rng, p);
    return;
  }
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::bernoulli_distribution(p)(rng))
    return;
  const std::string text = node.Scalar();
  const bool integer = text.find_first_of(".eE") == std::string::npos;
  const int kind = std::uniform_int_distribution<int>(0, 9)(rng);
  double changed = kind == 0 ? 0.0 : value * std::pow(10.0, std::uniform_real_distribution<double>(-4.0, 4.0)(rng));
  if (kind == 1)
    changed = -changed;
  if (integer)
    node = static_cast<long long>(std::llround(std::clamp(changed, -1e12, 1e12)));
  else
    node = changed;
}

// Bounded work for every accepted input (issue 26): random scenarios, every field of the paper's
// perturbed over decades, are each refused naming the file, or accepted with an image of bounded
// size and steps; the accepted ones then build a simulator (which may still refuse a start out of
// reach, with a message) and simulate one image.
TEST_F(ScenarioTest, EveryAcceptedRandomScenarioSimulatesAnImageWithBoundedWork)
{
  std::mt19937 rng(2026);
  std::size_t accepted = 0, refused = 0, simulated = 0;
  for (int i = 0; i < 300; ++i)
  {
    const std::string yaml = edited([&](YAML::Node& root) { perturbNumbers(root, rng, i < 100 ? 0.02 : 0.1); });
    Scenario s;
    try
    {
      s = parseScenario(yaml, "edited.yaml");
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("edited.yaml"), std::string::npos) << e.what();
      ++refused;
      continue;
    }
    ++accepted;
    const double steps = s.timing.visual_period / s.timing.physics_step;
    ASSERT_LE(steps, kMaxPhysicsStepsPerVisualSample + 0.5);
    ASSERT_LE(static_cast<long long>(s.camera.width) * s.camera.height, kMaxCameraPixels);
    // Simulated where one image is small enough for a unit test (a few megapixels).
    if (static_cast<long long>(s.camera.width) * s.camera.height > 4000000LL)
      continue;
    std::unique_ptr<ScaraSimulator> sim;
    try
    {
      sim = std::make_unique<ScaraSimulator>(s, std::string(FVS_SOURCE_DIR) + "/urdf/scara.urdf");
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_FALSE(std::string(e.what()).empty());
      continue;
    }
    const VisualSample sample = sim->stepVisualSample();
    EXPECT_NEAR(sample.time, s.timing.visual_period, 1e-9 * std::max(1.0, s.timing.visual_period));
    EXPECT_EQ(sample.image.cols, s.camera.width);
    EXPECT_EQ(sample.image.rows, s.camera.height);
    ++simulated;
  }
  EXPECT_GT(accepted, 30u);
  EXPECT_GT(refused, 30u);
  EXPECT_GT(simulated, 20u);
}

TEST_F(ScenarioTest, ACameraOfTooManyPixelsIsRefused)
{
  const std::string at_bound = edited([](YAML::Node& root) {
    root["camera"]["width"] = 8192;
    root["camera"]["height"] = 8192;
  });
  EXPECT_EQ(rejection(at_bound), "");
  const std::string over = edited([](YAML::Node& root) {
    root["camera"]["width"] = 100000;
    root["camera"]["height"] = 100000;
  });
  const std::string why = rejection(over);
  EXPECT_NE(why.find("camera.width"), std::string::npos) << why;
  EXPECT_NE(why.find("67108864"), std::string::npos) << why;
}

TEST_F(ScenarioTest, AVisualPeriodOfTooManyPhysicsStepsIsRefused)
{
  const std::string at_bound = edited([](YAML::Node& root) {
    root["timing"]["physics_step"] = 1e-4;
    root["timing"]["control_period"] = 0.04;
    root["timing"]["visual_period"] = 2.0;  // 20000 steps
  });
  EXPECT_EQ(rejection(at_bound), "");
  const std::string over = edited([](YAML::Node& root) {
    root["timing"]["physics_step"] = 1e-4;
    root["timing"]["control_period"] = 0.04;
    root["timing"]["visual_period"] = 2.04;  // 20400 steps
  });
  const std::string why = rejection(over);
  EXPECT_NE(why.find("timing.visual_period"), std::string::npos) << why;
  EXPECT_NE(why.find("20000"), std::string::npos) << why;
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
