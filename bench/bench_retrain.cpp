// Open-loop retraining throughput (issue goal: >= 1e6 samples/s), on a large bag the benchmark
// writes itself into the temporary directory: online training of the two synthetic classes of
// the retraining tests, recorded as record.launch records a run (reference_trajectories,
// servo_state and trajectory_samples). Reported separately: Eq. (11) along the samples already
// in memory, reading and validating the bag, and both, as the retrain tool does them; and, in
// the same run, the floor any reader on rosbag's C++ API has on that bag (opening it, and
// instantiating the two topics retraining reads), to which the README compares bag_io.
//
// bench_retrain --write_bag=PATH writes the same recording to PATH (never over an existing file)
// and exits: the bag scripts/bench_rosbags_read.py reads with Python's rosbags (make bench-rosbags).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "../test/ros/test_retrain_support.h"

namespace
{
namespace fvs = fuzzy_visual_servo;
namespace support = fuzzy_visual_servo::test_support;

constexpr std::size_t kTrialsPerClass = 10000;  // 2.7e5 samples, a 90 MB bag

std::string temporaryBag()
{
  return (std::filesystem::temp_directory_path() / ("fvs_bench_retrain_" + std::to_string(::getpid()) + ".bag"))
      .string();
}

/// The bag and what retraining starts from, made once.
struct Recording
{
  explicit Recording(const std::string& bag_path = temporaryBag(), bool keep = false)
    : library(support::makeLibrary())
    , learning(support::makeLearning())
    , initial(fvs::learning::initialFmfnnSet(library, fvs::learning::FmfnnLayout{}, 0.8))
    , path(bag_path)
    , keep_(keep)
  {
    fvs::learning::FmfnnSet trained = initial;
    std::vector<fvs::learning::TrajectorySample> records;
    support::trainOnline(library, learning, 0, kTrialsPerClass, &trained, &records);
    support::trainOnline(library, learning, 1, kTrialsPerClass, &trained, &records);
    // Trial numbers of the two classes would repeat; number them as one controller would.
    std::size_t trial = 0;
    for (std::size_t i = 0; i < records.size(); ++i)
    {
      if (i > 0 && records[i].t < records[i - 1].t)
        ++trial;
      records[i].trial = trial;
    }
    support::writeRecording(path, library, records);
    segments = fvs::learning::splitIntoSegments(records, path);
    samples = records.size();
  }
  ~Recording()
  {
    if (!keep_)
      std::remove(path.c_str());
  }

  fvs::learning::TrajectoryLibrary library;
  fvs::learning::LearningParameters learning;
  fvs::learning::FmfnnSet initial;
  std::string path;
  std::vector<fvs::learning::RecordedSegment> segments;
  std::size_t samples = 0;

private:
  bool keep_ = false;
};

const Recording& recording()
{
  static const std::unique_ptr<Recording> r = std::make_unique<Recording>();
  return *r;
}

void retrainSamplesInMemory(benchmark::State& state)
{
  const Recording& r = recording();
  for (auto _ : state)
    benchmark::DoNotOptimize(fvs::learning::retrainOpenLoop(r.initial, r.library, r.segments, r.learning));
  state.SetItemsProcessed(std::int64_t(state.iterations() * r.samples));
  state.counters["samples"] = double(r.samples);
}
BENCHMARK(retrainSamplesInMemory)->Unit(benchmark::kMillisecond);

void readAndValidateBag(benchmark::State& state)
{
  const Recording& r = recording();
  for (auto _ : state)
  {
    const fvs::bag_io::RetrainingInput input = fvs::bag_io::readRetrainingBags({ r.path }, {});
    fvs::learning::validateSegments(input.segments, input.library->library, r.learning);
    benchmark::DoNotOptimize(input.samples);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * r.samples));
  state.counters["bag_MB"] = double(std::filesystem::file_size(r.path)) / 1e6;
}
BENCHMARK(readAndValidateBag)->Unit(benchmark::kMillisecond);

void readBagAndRetrain(benchmark::State& state)
{
  const Recording& r = recording();
  for (auto _ : state)
  {
    const fvs::bag_io::RetrainingInput input = fvs::bag_io::readRetrainingBags({ r.path }, {});
    benchmark::DoNotOptimize(
        fvs::learning::retrainOpenLoop(r.initial, input.library->library, input.segments, r.learning));
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * r.samples));
}
BENCHMARK(readBagAndRetrain)->Unit(benchmark::kMillisecond);

/// rosbag's own floor: opening the bag (which reads its whole index) and closing it.
void rosbagOpen(benchmark::State& state)
{
  const Recording& r = recording();
  for (auto _ : state)
  {
    rosbag::Bag bag;
    bag.open(r.path, rosbag::bagmode::Read);
    benchmark::DoNotOptimize(bag.getSize());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * r.samples));
}
BENCHMARK(rosbagOpen)->Unit(benchmark::kMillisecond);

/// What any reader on rosbag's C++ API does at least: open the bag and instantiate every message
/// of the two topics retraining reads, through a rosbag::View with a topic query each (no
/// checks, no conversion, nothing kept).
void rosbagInstantiateBothTopics(benchmark::State& state)
{
  const Recording& r = recording();
  for (auto _ : state)
  {
    rosbag::Bag bag;
    bag.open(r.path, rosbag::bagmode::Read);
    std::size_t sum = 0;
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/trajectory_samples")))
      sum += m.instantiate<fvs::FeatureTrajectorySample>()->t;
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/servo_state")))
      sum += m.instantiate<fvs::ServoState>()->phase;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * r.samples));
}
BENCHMARK(rosbagInstantiateBothTopics)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv)
{
  const std::string flag = "--write_bag=";
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind(flag, 0) == 0)
    {
      const std::string path = std::string(argv[i]).substr(flag.size());
      try
      {
        const Recording r(path, true);  // BagWriter refuses an existing path
        std::printf("wrote %s: %zu samples, %.1f MB\n", path.c_str(), r.samples,
                    double(std::filesystem::file_size(path)) / 1e6);
        return 0;
      }
      catch (const std::exception& e)
      {
        std::fprintf(stderr, "bench_retrain: %s\n", e.what());
        return 1;
      }
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
