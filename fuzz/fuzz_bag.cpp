// libFuzzer target: the bag reader `retrain` uses (ros/bag_io.h) on arbitrary bytes. The input
// is written to a temporary .bag file, which bag_io::inspectBags() and readRetrainingBags()
// open with rosbag, as the tool does. Refused input: any std::exception from either (the
// reader's documented refusal, a std::runtime_error naming the bag). What a bag yields is then
// taken on as the tool takes it: the segments validated against the bag's own trajectory
// library (learning::validateSegments()) and replayed into initial networks of that library
// (learning::retrainOpenLoop()); those may refuse with a std::exception too.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <rosbag/bag.h>

#include "fuzz_support.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/ros/bag_io.h"

namespace bag_io = fuzzy_visual_servo::bag_io;
namespace learning = fuzzy_visual_servo::learning;

namespace
{
std::string bag_path, keep_path;

void removeBag()
{
  if (!bag_path.empty())
    std::remove(bag_path.c_str());
  if (!keep_path.empty())
    std::remove(keep_path.c_str());
}

void writeBag(const std::uint8_t* data, std::size_t size)
{
  std::FILE* f = std::fopen(bag_path.c_str(), "wb");
  if (!f)
    fvs_fuzz::finding("cannot write the temporary bag " + bag_path);
  const bool ok = (size == 0 || std::fwrite(data, 1, size, f) == size) && std::fflush(f) == 0;
  std::fclose(f);
  if (!ok)
    fvs_fuzz::finding("cannot write the temporary bag " + bag_path);
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  const char* dir = std::getenv("TMPDIR");
  bag_path = std::string(dir && *dir ? dir : "/tmp") + "/fvs_fuzz_bag_" + std::to_string(::getpid()) + ".bag";
  keep_path = bag_path + ".keep";
  std::atexit(removeBag);
  // Every rosbag::Bag loads rosbag's encryption plugin through pluginlib, and the last one to
  // close unloads it: a dlopen with its dependencies per input, most of an execution's time,
  // whose static initialisers (never freed) also made libFuzzer run a leak check after every
  // input. One bag held open for the whole run keeps the plugin loaded; the code under test
  // is the same.
  static rosbag::Bag keep(keep_path, rosbag::bagmode::Write);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  writeBag(data, size);
  const std::vector<std::string> paths = { bag_path };
  if (fvs_fuzz::refused(bag_path, [&] { bag_io::inspectBags(paths); }))
    return 0;
  // The three ways retrain asks: open loop, closed loop from the bag's library, and open loop
  // with --trajectories (neither required). The choice costs no input bytes: the bag's size.
  bag_io::BagRequirements requirements;
  requirements.trajectory_samples = size % 3 != 1;
  requirements.reference_trajectories = size % 3 == 1;
  std::optional<bag_io::RetrainingInput> read;
  if (fvs_fuzz::refused(bag_path, [&] { read.emplace(bag_io::readRetrainingBags(paths, requirements)); }))
    return 0;
  const bag_io::RetrainingInput& input = *read;
  fvs_fuzz::require(!requirements.trajectory_samples || input.samples > 0, "open-loop input without samples accepted");
  fvs_fuzz::require(!requirements.reference_trajectories || input.library.has_value(),
                    "closed-loop input without a library accepted");
  if (!input.library || input.segments.empty())
    return 0;
  const learning::TrajectoryLibrary& library = input.library->library;
  const learning::LearningParameters parameters;
  fvs_fuzz::refused("", [&] {
    learning::validateSegments(input.segments, library, parameters);
    const learning::FmfnnSet initial = learning::initialFmfnnSet(library, learning::FmfnnLayout());
    const learning::RetrainingResult result = learning::retrainOpenLoop(initial, library, input.segments, parameters);
    fvs_fuzz::require(result.networks.size() == library.size(), "retrained networks: not one per class");
  });
  return 0;
}
