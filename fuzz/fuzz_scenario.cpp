// libFuzzer target: the scenario reader (sim/scenario.h) on arbitrary text (issue 26: every
// accepted input is bounded work). Refused input: any std::exception from parseScenario(). The
// source is a path in a folder that does not exist, so that an `extends` relative to it is
// refused rather than read. An accepted scenario must validate again, describe a valid plant
// (common/plant.h) and a camera whose intrinsics are a camera, keep one image's work within the
// bounds (steps per visual period, pixels), and its benchmark envelope, if any, must hold finite
// ranges.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_support.h"
#include "fuzzy_visual_servo/common/plant.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;
namespace sim = fuzzy_visual_servo::sim;

namespace
{
const std::string kSource = "/nonexistent_fvs_fuzz_dir/fuzz_scenario.yaml";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text = fvs_fuzz::asText(data, size);
  std::optional<sim::Scenario> parsed;
  if (fvs_fuzz::refused(kSource, [&] { parsed.emplace(sim::parseScenario(text, kSource)); }))
    return 0;
  const sim::Scenario& s = *parsed;

  // Accepted: from here on anything that throws or differs is a finding.
  sim::validateScenario(s);
  const std::string problem = fvs::findPlantProblem(s.plant());
  fvs_fuzz::require(problem.empty(), "an accepted scenario's plant: " + problem);
  fvs::checkIntrinsics(s.camera.intrinsics(), "an accepted scenario's camera");
  // Multiples of each other within the reader's 1e-9 (sim/scenario.cpp, isMultiple).
  fvs_fuzz::require(s.timing.physics_step > 0.0 && s.timing.control_period >= s.timing.physics_step * (1.0 - 1e-6) &&
                        s.timing.visual_period >= s.timing.control_period * (1.0 - 1e-6),
                    "an accepted scenario's periods are out of order");
  // Bounded work per image: the step floor, the steps of one visual period, the pixels of one image.
  fvs_fuzz::require(s.timing.physics_step >= sim::kMinPhysicsStep &&
                        s.timing.visual_period / s.timing.physics_step <= sim::kMaxPhysicsStepsPerVisualSample + 0.5,
                    "an accepted scenario's image takes more physics steps than the bound");
  fvs_fuzz::require(static_cast<long long>(s.camera.width) * s.camera.height <= sim::kMaxCameraPixels,
                    "an accepted scenario's camera has more pixels than the bound");
  if (s.benchmark)
    for (const auto& range : { s.benchmark->x, s.benchmark->y, s.benchmark->z, s.benchmark->yaw })
      fvs_fuzz::require(std::isfinite(range[0]) && std::isfinite(range[1]) && range[0] <= range[1],
                        "an accepted benchmark envelope has a range that is not finite or reversed");
  return 0;
}
