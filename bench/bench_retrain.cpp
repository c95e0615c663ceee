// Open-loop retraining throughput (issue goal: >= 1e6 samples/s), on a large bag the benchmark
// writes itself into the temporary directory: online training of the two synthetic classes of
// the retraining tests, recorded as record.launch records a run (reference_trajectories,
// servo_state and trajectory_samples). Reported separately: Eq. (11) along the samples already
// in memory, reading and validating the bag, and both, as the retrain tool does them.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "../test/ros/test_retrain_support.h"

namespace
{
namespace fvs = fuzzy_visual_servo;
namespace support = fuzzy_visual_servo::test_support;

constexpr std::size_t kTrialsPerClass = 10000;  // 2.7e5 samples, a 90 MB bag

/// The bag and what retraining starts from, made once.
struct Recording
{
  Recording()
    : library(support::makeLibrary())
    , learning(support::makeLearning())
    , initial(fvs::learning::initialFmfnnSet(library, fvs::learning::FmfnnLayout{}, 0.8))
    , path((std::filesystem::temp_directory_path() / ("fvs_bench_retrain_" + std::to_string(::getpid()) + ".bag"))
               .string())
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
  ~Recording() { std::remove(path.c_str()); }

  fvs::learning::TrajectoryLibrary library;
  fvs::learning::LearningParameters learning;
  fvs::learning::FmfnnSet initial;
  std::string path;
  std::vector<fvs::learning::RecordedSegment> segments;
  std::size_t samples = 0;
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

}  // namespace

BENCHMARK_MAIN();
