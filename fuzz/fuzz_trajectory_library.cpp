// libFuzzer target: the trajectory-library reader (learning/trajectory_library_file.h) on
// arbitrary text. Refused input: any std::exception from parseTrajectoryLibrary(). An accepted
// library must format, parse back to itself and format to the same bytes; its references and
// class brackets must be finite for any delta F3; and making the initial networks from it
// (learning::initialFmfnnSet(), what `experiment train` does) may refuse it only with a
// std::exception.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "fuzz_support.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"

namespace learning = fuzzy_visual_servo::learning;
namespace io = fuzzy_visual_servo::io;

namespace
{
const std::string kSource = "fuzz_trajectories.yaml";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text = fvs_fuzz::asText(data, size);
  std::optional<learning::TrajectoryLibraryFile> parsed;
  if (fvs_fuzz::refused(kSource, [&] { parsed.emplace(learning::parseTrajectoryLibrary(text, kSource)); }))
    return 0;
  const learning::TrajectoryLibraryFile& file = *parsed;

  // Accepted: from here on anything that throws or differs is a finding.
  const std::string formatted = learning::formatTrajectoryLibrary(file);
  const learning::TrajectoryLibraryFile again = learning::parseTrajectoryLibrary(formatted, kSource);
  fvs_fuzz::require(again == file, "an accepted trajectory library does not parse back to itself:\n" + formatted);
  fvs_fuzz::require(learning::formatTrajectoryLibrary(again) == formatted,
                    "formatting a trajectory library twice gives other bytes");

  const learning::TrajectoryLibrary& library = file.library;
  fvs_fuzz::require(library.size() >= 1 && library.deltaF3Keys().size() == library.size(),
                    "a library without one key per trajectory");
  std::vector<double> deltas = { 0.0, -1.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest() };
  for (double k : library.deltaF3Keys())
    deltas.insert(deltas.end(), { k, k * 0.5, k * 2.0 });
  for (double d : deltas)
  {
    const learning::ClassBracket b = library.bracket(d);
    fvs_fuzz::require(b.lower < library.size() && b.upper < library.size() && b.upper_weight >= 0.0 &&
                          b.upper_weight <= 1.0,
                      "class bracket out of range for delta F3 = " + io::formatDouble(d));
  }
  for (const learning::DesiredTrajectory& t : library.trajectories())
  {
    const std::size_t n = t.size();
    for (double tau : { 0.0, 0.5, double(n) / 2.0, double(n), double(n) + 10.0 })
      fvs_fuzz::require(std::isfinite(t.referenceSinceCrossing(tau)),
                        "reference not finite at tau = " + io::formatDouble(tau));
    fvs_fuzz::require(std::isfinite(t.reference(n)), "reference not finite past the end");
  }
  fvs_fuzz::refused("", [&] {
    fvs_fuzz::require(std::isfinite(library.fullSpeedF3AtD()), "full-speed F3^D not finite");
    const learning::FmfnnSet initial = learning::initialFmfnnSet(library, learning::FmfnnLayout());
    fvs_fuzz::require(initial.size() == library.size(), "initial networks: not one per class");
  });
  return 0;
}
