// Recording D->T feature trajectories to bags and retraining from them: bag_io and the retrain
// tool on bags written in the fixture (no ROS master needed).
#include <sys/resource.h>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <rosbag/view.h>
#include <std_msgs/String.h>
#include <topic_tools/shape_shifter.h>

#include "fuzzy_visual_servo/IdentificationCommand.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/ros/calibration_bag.h"
#include "test_retrain_support.h"
#include "../support/run_command.h"

namespace fuzzy_visual_servo
{
namespace
{
namespace fs = std::filesystem;
using test_support::writeRecording;

constexpr double EPS = 1e-12;  // the bound on replayed weights; the replay is bit-exact

using test_support::CommandResult;
using test_support::runCommand;

std::string readBytes(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// What a recorder killed mid-run leaves: the data written so far, the index never. A child
/// process writes the bag and ends without closing it.
void writeCrashedRecording(const std::string& path, const std::vector<learning::TrajectorySample>& records)
{
  const pid_t child = ::fork();
  if (child == 0)
  {
    rosbag::Bag crashing;
    crashing.open(path, rosbag::bagmode::Write);
    crashing.setChunkThreshold(1024);
    std_msgs::Header header;
    for (const learning::TrajectorySample& r : records)
    {
      header.stamp += ros::Duration(test_support::kSamplePeriod);
      crashing.write("/trajectory_samples", header.stamp, toMsg(r, header));
    }
    std::fflush(nullptr);
    ::_exit(0);
  }
  int status = 0;
  if (child > 0)
    ::waitpid(child, &status, 0);
}

void expectContains(const std::string& text, const std::vector<std::string>& parts)
{
  for (const std::string& part : parts)
    EXPECT_NE(text.find(part), std::string::npos) << "lacks \"" << part << "\" in:\n" << text;
}

class RetrainBagTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir = fs::temp_directory_path() /
          ("fvs_retrain_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);

    library = std::make_unique<learning::TrajectoryLibrary>(test_support::makeLibrary());
    learning = test_support::makeLearning();
    initial = std::make_unique<learning::FmfnnSet>(learning::initialFmfnnSet(*library, learning::FmfnnLayout{}, 0.8));
    online = std::make_unique<learning::FmfnnSet>(*initial);
    test_support::trainOnline(*library, learning, 0, 4, online.get(), &records);
    test_support::trainOnline(*library, learning, 1, 3, online.get(), &records);

    io::Provenance provenance;
    provenance.tool = "test";
    provenance.scenario = "synthetic";
    provenance.date = "2026-01-01";
    learning::recordTraining(learning::FmfnnLayout{}, 0.8, learning, 0, &provenance);
    table = (dir / "current.yaml").string();
    learning::saveFmfnnSet({ "approach_fmfnn", provenance, *initial }, table);
    bag = (dir / "run.bag").string();
    writeRecording(bag, *library, records);
    out = (dir / "new.yaml").string();
  }

  void TearDown() override { fs::remove_all(dir); }

  bag_io::RetrainingInput read(const std::vector<std::string>& bags, bool samples = true, bool reference = false) const
  {
    bag_io::BagRequirements requirements;
    requirements.trajectory_samples = samples;
    requirements.reference_trajectories = reference;
    return bag_io::readRetrainingBags(bags, requirements);
  }

  void expectReadFails(const std::vector<std::string>& bags, const std::vector<std::string>& parts,
                       bool samples = true, bool reference = false) const
  {
    try
    {
      read(bags, samples, reference);
      FAIL() << "accepted";
    }
    catch (const std::runtime_error& e)
    {
      expectContains(e.what(), parts);
    }
  }

  CommandResult retrain(const std::string& arguments) const { return runCommand(std::string(RETRAIN_TOOL) + " " + arguments); }

  std::string openLoopArguments(const std::string& bag_path) const
  {
    return "--bag " + bag_path + " --table " + table + " --out " + out + " --date 2026-02-03";
  }

  /// The tool fails with a message holding parts, and leaves no output file.
  void expectToolRefuses(const std::string& arguments, const std::vector<std::string>& parts) const
  {
    const CommandResult r = retrain(arguments);
    EXPECT_NE(r.status, 0) << r.output;
    expectContains(r.output, parts);
    EXPECT_FALSE(fs::exists(out)) << "wrote " << out << " although it failed";
  }

  /// Another run of the same trials: every area a little off, as another run's image noise
  /// leaves it (the same records twice are refused as the same run).
  std::vector<learning::TrajectorySample> anotherRun() const
  {
    std::vector<learning::TrajectorySample> other = records;
    for (learning::TrajectorySample& r : other)
      r.f3 += 0.5;
    return other;
  }

  fs::path dir;
  std::unique_ptr<learning::TrajectoryLibrary> library;
  learning::LearningParameters learning;
  std::unique_ptr<learning::FmfnnSet> initial, online;
  std::vector<learning::TrajectorySample> records;
  std::string table, bag, out;
};

TEST_F(RetrainBagTest, OnlineTrainingRecordedToABagRetrainsToTheSameWeights)
{
  const bag_io::RetrainingInput input = read({ bag });
  EXPECT_EQ(input.samples, records.size());
  EXPECT_EQ(input.segments.size(), 7u);
  ASSERT_TRUE(input.library);
  EXPECT_EQ(input.library->library, *library);
  EXPECT_EQ(input.library_bag, bag);

  const learning::RetrainingResult result =
      learning::retrainOpenLoop(*initial, input.library->library, input.segments, learning);
  ASSERT_NE(*online, *initial);
  for (std::size_t c = 0; c < online->size(); ++c)
    for (std::size_t i = 0; i < online->network(c).size(); ++i)
      EXPECT_NEAR(result.networks.network(c).weights()[i], online->network(c).weights()[i], EPS);
  EXPECT_EQ(result.networks, *online);  // bit for bit
}

TEST_F(RetrainBagTest, SamplesReadBackEqualTheRecordsWritten)
{
  const bag_io::RetrainingInput input = read({ bag });
  std::vector<learning::TrajectorySample> back;
  for (const learning::RecordedSegment& s : input.segments)
  {
    EXPECT_EQ(s.source, bag + ", topic trajectory_samples");
    back.insert(back.end(), s.samples.begin(), s.samples.end());
  }
  EXPECT_EQ(back, records);
}

TEST_F(RetrainBagTest, ReferenceTrajectoriesMessageIsLosslessWithStarts)
{
  const std::vector<std::optional<Eigen::Vector3d>> starts = { Eigen::Vector3d(0.19, 0.558, 0.108), std::nullopt };
  const ReferenceLibrary back =
      fromMsg(toMsg(*library, starts, "lib", "lib.yaml", std_msgs::Header()), "test");
  EXPECT_EQ(back.library, *library);
  EXPECT_EQ(back.starts, starts);
  EXPECT_EQ(back.name, "lib");
  EXPECT_EQ(back.source, "lib.yaml");

  // From a library file whose provenance records the starts of its moves.
  learning::TrajectoryLibraryFile file{ "lib", {}, *library, std::nullopt };
  learning::recordStarts({ Eigen::Vector3d(0.19, 0.558, 0.108), Eigen::Vector3d(1.0 / 3.0, 0.5, 0.1) },
                         &file.provenance);
  const ReferenceTrajectories msg = toMsg(file, "config/rules/trajectories.yaml", std_msgs::Header());
  ASSERT_EQ(msg.trajectories.size(), 2u);
  EXPECT_TRUE(msg.trajectories[1].start_known);
  EXPECT_EQ(msg.trajectories[1].start.x, 1.0 / 3.0);
  EXPECT_EQ(msg.source, "config/rules/trajectories.yaml");
  EXPECT_THROW(toMsg(*library, { std::nullopt }, "lib", "", std_msgs::Header()), std::invalid_argument);
}

TEST_F(RetrainBagTest, InvalidReferenceTrajectoriesMessageNamesTheField)
{
  ReferenceTrajectories msg = toMsg(*library, {}, "lib", "", std_msgs::Header());
  msg.trajectories[1].f3[3] = std::numeric_limits<double>::quiet_NaN();
  try
  {
    fromMsg(msg, "run.bag, topic reference_trajectories");
    FAIL() << "accepted";
  }
  catch (const std::invalid_argument& e)
  {
    expectContains(e.what(), { "run.bag, topic reference_trajectories", "trajectories[1].f3[3]" });
  }
  msg = toMsg(*library, {}, "lib", "", std_msgs::Header());
  msg.sample_period = 0.0;
  EXPECT_THROW(fromMsg(msg, "x"), std::invalid_argument);
  msg.trajectories.clear();
  EXPECT_THROW(fromMsg(msg, "x"), std::invalid_argument);
}

TEST_F(RetrainBagTest, RosbagInfoReadsOurBags)
{
  const CommandResult r = runCommand("/usr/bin/rosbag info " + bag);
  EXPECT_EQ(r.status, 0) << r.output;
  expectContains(r.output, { "/trajectory_samples", "fuzzy_visual_servo/FeatureTrajectorySample",
                             "/reference_trajectories", "fuzzy_visual_servo/ReferenceTrajectories", "/servo_state",
                             "fuzzy_visual_servo/ServoState", std::to_string(records.size()) + " msgs" });
}

TEST_F(RetrainBagTest, BagWriterLeavesNothingWhenNotClosed)
{
  const std::string path = (dir / "aborted.bag").string();
  {
    bag_io::BagWriter writer(path);
    writer.write("/servo_state", ros::Time(1.0), ServoState());
    EXPECT_TRUE(fs::exists(path + ".active"));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".active"));
}

TEST_F(RetrainBagTest, MissingBagIsRefusedNamingIt)
{
  expectReadFails({ (dir / "nothing.bag").string() }, { "nothing.bag", "no such bag file" });
}

TEST_F(RetrainBagTest, TruncatedBagIsRefusedNamingIt)
{
  const std::string bytes = readBytes(bag);
  const std::string cut = (dir / "cut.bag").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expectReadFails({ cut }, { cut, "truncated or corrupt" });
}

TEST_F(RetrainBagTest, UnindexedBagOfACrashedRecordingSaysThatReindexFixesIt)
{
  const std::string active = (dir / "crashed.bag.active").string();
  writeCrashedRecording(active, records);
  ASSERT_TRUE(fs::exists(active));
  expectReadFails({ active }, { active, "unindexed bag", "rosbag reindex " + active });

  const CommandResult reindex = runCommand("cd " + dir.string() + " && /usr/bin/rosbag reindex " + active);
  ASSERT_EQ(reindex.status, 0) << reindex.output;
  const bag_io::RetrainingInput input = read({ active });
  EXPECT_GT(input.samples, 0u);
}

TEST_F(RetrainBagTest, BagWithoutTheNeededTopicIsRefusedNamingIt)
{
  const std::string states_only = (dir / "states.bag").string();
  test_support::RecordingContents contents;
  contents.trajectory_samples = false;
  contents.reference_trajectories = false;
  writeRecording(states_only, *library, records, contents);
  expectReadFails({ states_only },
                  { states_only, "no messages on topic trajectory_samples", "fuzzy_visual_servo/FeatureTrajectorySample",
                    "the bag holds /servo_state (fuzzy_visual_servo/ServoState, " + std::to_string(records.size()) +
                        " messages)" });
  expectReadFails({ states_only }, { states_only, "no messages on topic reference_trajectories" }, false, true);
  expectReadFails({ states_only, states_only }, { "in any of the bags", "reference_trajectories" }, false, true);
}

/// A recording of identification moves (retrain --identify) that cannot give the moves as they
/// were driven is refused, naming the bag, the topic and the stamp: an image lost from a move, a
/// command without its image, images not one period apart; and a bag without moves.
TEST_F(RetrainBagTest, IdentificationMovesThatAreNotWholeAreRefusedNamingTheBagAndTheStamp)
{
  const auto write = [&](const std::string& name, const std::vector<std::uint32_t>& samples,
                         const std::vector<double>& times) {
    const std::string path = (dir / name).string();
    bag_io::BagWriter writer(path);
    for (std::size_t k = 0; k < samples.size(); ++k)
    {
      IdentificationCommand c;
      c.header.stamp = ros::Time(times[k]);
      c.sample = samples[k];
      c.command = 0.001;
      writer.write("/identification_command", c.header.stamp, c);
    }
    writer.close();
    return path;
  };
  const auto expectRefused = [](const std::string& path, const std::vector<std::string>& parts) {
    try
    {
      readIdentificationBag(path, features::QuadDetectorConfig());
      FAIL() << path << " accepted";
    }
    catch (const std::runtime_error& e)
    {
      expectContains(e.what(), parts);
    }
  };
  const std::string lost = write("lost.bag", { 0, 2 }, { 1.0, 1.32 });
  expectRefused(lost, { lost, "identification_command at t = 1.320000 s", "sample 2 where sample 1 was due" });
  const std::string blind = write("blind.bag", { 0, 1 }, { 1.0, 1.16 });
  expectRefused(blind, { blind, "identification_command at t = 1.000000 s", "no image of that stamp on sweep/image_raw" });
  EXPECT_TRUE(holdsIdentificationMoves(blind));
  EXPECT_FALSE(holdsIdentificationMoves(bag));
  expectRefused(bag, { bag, "no identification_command message" });
  // The tool learns nothing with --identify: learning options are usage errors.
  const CommandResult r = retrain("--identify --bag " + blind + " --trajectories x.yaml --out " + out + " --eta 1e-6");
  EXPECT_EQ(r.status, 2) << r.output;
  expectContains(r.output, { "--eta does not apply to --identify" });
}

TEST_F(RetrainBagTest, WrongMessageTypeOnATopicIsRefused)
{
  const std::string wrong = (dir / "wrong.bag").string();
  {
    bag_io::BagWriter writer(wrong);
    std_msgs::String text;
    text.data = "not a sample";
    writer.write("/trajectory_samples", ros::Time(1.0), text);
    writer.close();
  }
  expectReadFails({ wrong }, { wrong, "topic /trajectory_samples", "holds std_msgs/String messages",
                               "expected fuzzy_visual_servo/FeatureTrajectorySample" });
}

TEST_F(RetrainBagTest, TrialInDToTWithoutSamplesIsAnEmptySegment)
{
  const std::string holey = (dir / "holey.bag").string();
  {
    bag_io::BagWriter writer(holey);
    std_msgs::Header header;
    for (const learning::TrajectorySample& r : records)
    {
      header.stamp += ros::Duration(test_support::kSamplePeriod);
      writer.write("/trajectory_samples", header.stamp, toMsg(r, header));
    }
    control::ServoStatus status;
    status.phase = control::ServoPhase::DToT;
    writer.write("/servo_state", header.stamp, toMsg(status, 9, 0.0, header));
    writer.close();
  }
  const bag_io::RetrainingInput input = read({ holey });
  try
  {
    learning::validateSegments(input.segments, *library, learning);
    FAIL() << "accepted";
  }
  catch (const std::invalid_argument& e)
  {
    expectContains(e.what(), { holey, "topic trajectory_samples", "trial 9", "empty D->T segment" });
  }
}

TEST_F(RetrainBagTest, ReferenceTrajectoriesThatChangeWithinABagAreRefused)
{
  const std::string reloaded = (dir / "reloaded.bag").string();
  {
    bag_io::BagWriter writer(reloaded);
    writer.write("/reference_trajectories", ros::Time(1.0), toMsg(*library, {}, "a", "", std_msgs::Header()));
    const learning::TrajectoryLibrary other(0.16, { library->trajectory(0) });
    writer.write("/reference_trajectories", ros::Time(2.0), toMsg(other, {}, "b", "", std_msgs::Header()));
    writer.close();
  }
  expectReadFails({ reloaded }, { reloaded, "topic reference_trajectories", "message 1", "reloaded" }, false);
}

TEST_F(RetrainBagTest, BagsOfDifferentLibrariesAreRefused)
{
  const std::string other_bag = (dir / "other.bag").string();
  const learning::TrajectoryLibrary other(0.16, { library->trajectory(1) });
  writeRecording(other_bag, other, {});
  expectReadFails({ bag, other_bag }, { other_bag, "another trajectory library than the one in " + bag }, false);
}

TEST_F(RetrainBagTest, RetrainToolReproducesTheOnlineTrainingFromABag)
{
  const CommandResult r = retrain(openLoopArguments(bag));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(learning::loadFmfnnSet(out).set, *online);
  expectContains(r.output, { "segment 1/7: " + bag + ", topic trajectory_samples, trial 0, class 0",
                             "segment 7/7", std::to_string(records.size()) + " samples used",
                             "7 D->T trajectories (class 0: 4, class 1: 3)", "recorded RMS F3 error", "wrote " + out });
}

TEST_F(RetrainBagTest, RetrainToolOutputIsByteIdenticalForTheSameInputs)
{
  const std::string second = (dir / "second.yaml").string();
  ASSERT_EQ(retrain(openLoopArguments(bag)).status, 0);
  const CommandResult r = retrain("--bag " + bag + " --table " + table + " --out " + second + " --date 2026-02-03");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(readBytes(out), readBytes(second));
  const learning::FmfnnSetFile written = learning::loadFmfnnSet(out);
  EXPECT_EQ(written.provenance.tool, "fuzzy_visual_servo/retrain");
  EXPECT_EQ(written.provenance.parameters.at("retrain_mode"), "open-loop");
  EXPECT_EQ(written.provenance.parameters.at("retrain_bags"), "run.bag");
}

TEST_F(RetrainBagTest, RetrainToolFromSeveralBagsLearnsFromEachInTurn)
{
  const std::string second = (dir / "second.bag").string();
  writeRecording(second, *library, anotherRun());
  ASSERT_EQ(retrain("--bag " + bag + " --bag " + second + " --table " + table + " --out " + out).status, 0);
  const bag_io::RetrainingInput input = read({ bag, second });
  EXPECT_EQ(learning::loadFmfnnSet(out).set,
            learning::retrainOpenLoop(*initial, *library, input.segments, learning).networks);
  EXPECT_NE(learning::loadFmfnnSet(out).set, *online);
}

TEST_F(RetrainBagTest, RetrainToolRefusesTheSameBagFileTwice)
{
  // Issue 26, row 10: `--bag run.bag --bag run.bag` trained twice (largest weight change 1.74
  // mm against 0.87). The same file, under its name or another spelling of it: refused, nothing
  // written.
  for (const std::string& second : { bag, (dir / "." / fs::path(bag).filename()).string() })
  {
    const CommandResult r = retrain("--bag " + bag + " --bag " + second + " --table " + table + " --out " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    expectContains(r.output, { "the same file as --bag", "learnt from once" });
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(RetrainBagTest, RetrainToolNeverWritesOverAnInput)
{
  const std::string before = readBytes(table);
  const CommandResult r = retrain("--bag " + bag + " --table " + table + " --out " + (dir / "." / "current.yaml").string());
  EXPECT_EQ(r.status, 2) << r.output;
  expectContains(r.output, { "is the input", "nothing is written over an input" });
  EXPECT_EQ(readBytes(table), before);
  EXPECT_EQ(retrain("--bag " + bag + " --table " + table + " --out " + bag).status, 2);
  EXPECT_GT(fs::file_size(bag), 0u);
}

TEST_F(RetrainBagTest, RetrainToolReplacesOnlyARegularFile)
{
  // A FIFO and a symbolic link were replaced by a regular file.
  const fs::path fifo = dir / "out.fifo", link = dir / "out.link", target = dir / "elsewhere.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::ofstream(target) << "somebody's file";
  fs::create_symlink(target, link);
  for (const fs::path& out : { fifo, link, dir })
  {
    const CommandResult r = retrain("--bag " + bag + " --table " + table + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectContains(r.output, { "not a regular file" });
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(readBytes(target.string()), "somebody's file");
}

TEST_F(RetrainBagTest, RetrainToolRefusesALearningRateBeyondAnyUse)
{
  const std::string out = (dir / "new.yaml").string();
  for (const char* eta : { "1e300", "1e-3", "nan", "-1e-6" })
  {
    const CommandResult r = retrain("--bag " + bag + " --table " + table + " --out " + out + " --eta " + eta);
    EXPECT_EQ(r.status, 2) << eta << ": " << r.output;
    expectContains(r.output, { "eta" });
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RetrainBagTest, RetrainToolRefusesATruncatedBag)
{
  const std::string bytes = readBytes(bag);
  const std::string cut = (dir / "cut.bag").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 3 / 4);
  expectToolRefuses(openLoopArguments(cut), { "retrain: " + cut, "truncated or corrupt" });
}

/// Little-endian 32-bit length, as a bag's records give them.
std::string word(std::uint32_t v)
{
  return std::string{ char(v & 0xFF), char((v >> 8) & 0xFF), char((v >> 16) & 0xFF), char((v >> 24) & 0xFF) };
}

TEST_F(RetrainBagTest, RetrainToolRefusesRecordsWhoseLengthsRosbagWouldTrust)
{
  // What fuzz_bag found: rosbag allocates a 4 GiB header before its read fails, and copies a
  // header field's claimed bytes from beyond its header (docs/sanitizers_and_fuzzing.md).
  const std::string magic = "#ROSBAG V2.0\n";
  const std::string huge = (dir / "huge_header.bag").string();
  std::ofstream(huge, std::ios::binary) << magic + word(0xFFFFFFF0u) + std::string(16, '\0');
  expectToolRefuses(openLoopArguments(huge), { "retrain: " + huge, "not a readable bag (truncated or corrupt)",
                                               "a record header of 4294967280 bytes", "at byte 13" });
  const std::string overrun = (dir / "field_overrun.bag").string();
  const std::string field = "op=\x03";
  std::ofstream(overrun, std::ios::binary) << magic + word(4 + std::uint32_t(field.size())) + word(1000000) + field +
                                                  word(0) + std::string(64, 'x');
  expectToolRefuses(openLoopArguments(overrun),
                    { "retrain: " + overrun, "a header field that runs past its header", "at byte 13" });
  // The same header with the file ending right after it: rosbag still parses the header.
  const std::string cut_after_header = (dir / "cut_after_header.bag").string();
  std::ofstream(cut_after_header, std::ios::binary) << magic + word(4 + std::uint32_t(field.size())) + word(65552) + field;
  expectToolRefuses(openLoopArguments(cut_after_header),
                    { "retrain: " + cut_after_header, "a header field that runs past its header", "at byte 13" });
}

/// One record of a bag: where it starts, its header fields, where its data lies.
struct BagRecord
{
  std::size_t at, data_at, data_length;
  std::map<std::string, std::string> fields;
  char op() const { return fields.count("op") ? fields.at("op")[0] : '\0'; }
};

std::uint32_t readWord(const std::string& bytes, std::size_t at)
{
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(bytes[at + std::size_t(i)]);
  return v;
}

/// The records of bytes[begin, end) of a well-formed bag.
std::vector<BagRecord> bagRecords(const std::string& bytes, std::size_t begin, std::size_t end)
{
  std::vector<BagRecord> records;
  for (std::size_t at = begin; at < end;)
  {
    BagRecord r;
    r.at = at;
    const std::size_t header_length = readWord(bytes, at);
    for (std::size_t f = at + 4; f < at + 4 + header_length; f += 4 + readWord(bytes, f))
    {
      const std::string field = bytes.substr(f + 4, readWord(bytes, f));
      r.fields[field.substr(0, field.find('='))] = field.substr(field.find('=') + 1);
    }
    r.data_at = at + 4 + header_length + 4;
    r.data_length = readWord(bytes, r.data_at - 4);
    records.push_back(r);
    at = r.data_at + r.data_length;
  }
  return records;
}

/// The same messages, written by rosbag with the given chunk compression (`rosbag compress`).
void recompress(const std::string& in, const std::string& out, rosbag::compression::CompressionType compression)
{
  rosbag::Bag source(in, rosbag::bagmode::Read);
  rosbag::Bag target(out, rosbag::bagmode::Write);
  target.setCompression(compression);
  for (const rosbag::MessageInstance& m : rosbag::View(source))
    target.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
}

TEST_F(RetrainBagTest, RetrainToolReadsCompressedBagsAsUncompressedOnes)
{
  // bz2 and lz4 chunks are decompressed and checked like uncompressed ones, and accepted.
  for (const auto& [name, compression] : { std::pair{ "bz2", rosbag::compression::BZ2 },
                                           std::pair{ "lz4", rosbag::compression::LZ4 } })
  {
    const std::string packed = (dir / (std::string(name) + ".bag")).string();
    recompress(bag, packed, compression);
    ASSERT_NE(readBytes(packed).find(std::string("compression=") + name), std::string::npos);
    fs::remove(out);
    const CommandResult r = retrain(openLoopArguments(packed));
    ASSERT_EQ(r.status, 0) << name << ": " << r.output;
    EXPECT_EQ(learning::loadFmfnnSet(out).set, *online) << name;
  }
}

TEST_F(RetrainBagTest, RetrainToolRefusesAnIndexThatPointsInsideAChunksRecord)
{
  // F-BAG-5: rosbag jumps to each index entry's offset in its chunk and parses a header there
  // without checking that it fits; Release retrain died of a segfault inside rosbag.
  for (const auto& [name, compression] : { std::pair{ "none", rosbag::compression::Uncompressed },
                                           std::pair{ "bz2", rosbag::compression::BZ2 } })
  {
    const std::string source = (dir / (std::string(name) + "_source.bag")).string();
    recompress(bag, source, compression);
    std::string bytes = readBytes(source);
    const std::vector<BagRecord> top = bagRecords(bytes, 13, bytes.size());
    const auto index = std::find_if(top.begin(), top.end(), [](const BagRecord& r) { return r.op() == '\x04'; });
    ASSERT_NE(index, top.end());
    const std::size_t entry = index->data_at + 8;  // the first entry's offset
    const std::string moved = word(readWord(bytes, entry) + 4);
    bytes.replace(entry, 4, moved);
    const std::string damaged = (dir / (std::string(name) + "_index_inside_record.bag")).string();
    std::ofstream(damaged, std::ios::binary) << bytes;
    expectToolRefuses(openLoopArguments(damaged),
                      { "retrain: " + damaged, "not a readable bag (truncated or corrupt)", "an index entry (0)",
                        "that is not a message record of the chunk at byte",
                        "record at byte " + std::to_string(index->at) });
  }
}

TEST_F(RetrainBagTest, RetrainToolRefusesAChunkWhoseRecordsDoNotFitIt)
{
  std::string bytes = readBytes(bag);
  const std::vector<BagRecord> top = bagRecords(bytes, 13, bytes.size());
  const auto chunk = std::find_if(top.begin(), top.end(), [](const BagRecord& r) { return r.op() == '\x05'; });
  ASSERT_NE(chunk, top.end());
  // The chunk's last message claims 100 bytes more than the chunk holds.
  const BagRecord last = bagRecords(bytes, chunk->data_at, chunk->data_at + chunk->data_length).back();
  bytes.replace(last.data_at - 4, 4, word(std::uint32_t(last.data_length + 100)));
  const std::string overlong = (dir / "overlong_message.bag").string();
  std::ofstream(overlong, std::ios::binary) << bytes;
  expectToolRefuses(openLoopArguments(overlong),
                    { overlong, "a chunk whose last record runs past the chunk",
                      "top-level record at byte " + std::to_string(chunk->at) });

  // A bz2 chunk whose compressed bytes were damaged.
  const std::string packed = (dir / "packed.bag").string();
  recompress(bag, packed, rosbag::compression::BZ2);
  bytes = readBytes(packed);
  const std::vector<BagRecord> packed_top = bagRecords(bytes, 13, bytes.size());
  const auto bz2 = std::find_if(packed_top.begin(), packed_top.end(),
                                [](const BagRecord& r) { return r.op() == '\x05'; });
  ASSERT_NE(bz2, packed_top.end());
  bytes[bz2->data_at + bz2->data_length / 2] ^= 0x5A;
  const std::string broken = (dir / "broken_bz2.bag").string();
  std::ofstream(broken, std::ios::binary) << bytes;
  expectToolRefuses(openLoopArguments(broken), { broken, "a bz2 chunk that does not decompress to the" });
}

TEST_F(RetrainBagTest, RetrainToolRefusesAConnectionHeaderFieldThatRunsPastIt)
{
  // F-BAG-2b: a connection record's data is a header too, which rosbag parses as trusted.
  std::string bytes = readBytes(bag);
  const std::vector<BagRecord> top = bagRecords(bytes, 13, bytes.size());
  const auto connection = std::find_if(top.begin(), top.end(), [](const BagRecord& r) { return r.op() == '\x07'; });
  ASSERT_NE(connection, top.end());
  bytes.replace(connection->data_at, 4, word(std::uint32_t(connection->data_length + 1000)));
  const std::string damaged = (dir / "connection_header.bag").string();
  std::ofstream(damaged, std::ios::binary) << bytes;
  expectToolRefuses(openLoopArguments(damaged),
                    { damaged, "a connection header field that runs past its connection header",
                      "top-level record at byte " + std::to_string(connection->at) });
}

TEST_F(RetrainBagTest, RetrainToolRefusesAnArrayLengthBeyondItsMessageWithoutAllocatingIt)
{
  // F-BAG-3: roscpp resizes an array to the length the bytes claim before reading its elements;
  // 1 GiB of trajectories was allocated and zero-filled before the read ran out of bytes.
  std_msgs::Header header;
  fuzzy_visual_servo::ReferenceTrajectories message = toMsg(*library, {}, "a", "", header);
  message.trajectories.clear();
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(message));
  ros::serialization::OStream serialized(bytes.data(), std::uint32_t(bytes.size()));
  ros::serialization::serialize(serialized, message);
  // The array is the last field: its length is the last four bytes.
  const std::string length = word(std::uint32_t((std::size_t(1) << 30) / sizeof(fuzzy_visual_servo::ReferenceTrajectory)));
  std::copy(length.begin(), length.end(), bytes.end() - 4);
  topic_tools::ShapeShifter raw;
  raw.morph(ros::message_traits::MD5Sum<fuzzy_visual_servo::ReferenceTrajectories>::value(),
            ros::message_traits::DataType<fuzzy_visual_servo::ReferenceTrajectories>::value(),
            ros::message_traits::Definition<fuzzy_visual_servo::ReferenceTrajectories>::value(), "");
  ros::serialization::IStream in(bytes.data(), std::uint32_t(bytes.size()));
  raw.read(in);
  const std::string claimed = (dir / "claimed_array.bag").string();
  {
    bag_io::BagWriter writer(claimed);
    writer.write("/reference_trajectories", ros::Time(1.0), raw);
    writer.write("/trajectory_samples", ros::Time(1.0), toMsg(records.front(), header));
    writer.close();
  }
  const CommandResult r = retrain(openLoopArguments(claimed));
  EXPECT_EQ(r.status, 1) << r.output;
  // No child of this test (each retrain a few tens of MB, under ASan some more) came near 1 GiB.
  rusage children{};
  ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &children), 0);
  EXPECT_LT(children.ru_maxrss, 512 * 1024) << "kB: the claimed array was allocated";
  expectContains(r.output, { claimed, "topic /reference_trajectories", "t = 1.000000 s",
                             "claims an array larger than the message (" + std::to_string(bytes.size()) + " bytes)" });
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RetrainBagTest, RetrainToolRefusesAnIndexBehindABagHeaderThatRunsPastTheFile)
{
  // fuzz_bag: rosbag jumps to the bag header's index_pos whatever that record's data length
  // says; one of 0x20202020 bytes hid the index from the walk, and rosbag read a 1.8 GB header there.
  std::string bytes = readBytes(bag);
  const BagRecord header = bagRecords(bytes, 13, bytes.size()).front();
  ASSERT_EQ(header.op(), '\x03');
  bytes.replace(header.data_at - 4, 4, word(0x20202020u));
  const std::string damaged = (dir / "bag_header_past_the_file.bag").string();
  std::ofstream(damaged, std::ios::binary) << bytes;
  expectToolRefuses(openLoopArguments(damaged), { damaged, "but the file ends inside a record", "at byte 13" });
}

TEST_F(RetrainBagTest, RetrainToolRefusesAChunkInfoWhoseCountOverrunsItsData)
{
  // fuzz_bag: a chunk info claiming more connections than its data holds made rosbag read the
  // next record from its middle (a 1.85 GB "header").
  std::string bytes = readBytes(bag);
  const std::vector<BagRecord> top = bagRecords(bytes, 13, bytes.size());
  const auto info = std::find_if(top.begin(), top.end(), [](const BagRecord& r) { return r.op() == '\x06'; });
  ASSERT_NE(info, top.end());
  const std::size_t count_at = bytes.find("count=", info->at) + 6;
  ASSERT_LT(count_at, info->data_at);
  bytes.replace(count_at, 4, word(readWord(bytes, count_at) + 1));
  const std::string damaged = (dir / "chunk_info_count.bag").string();
  std::ofstream(damaged, std::ios::binary) << bytes;
  expectToolRefuses(openLoopArguments(damaged),
                    { damaged, "a chunk-info record of", "(8 per connection)",
                      "top-level record at byte " + std::to_string(info->at) });
}

TEST_F(RetrainBagTest, RetrainToolRefusesAChunkInfoPointingAtTheFirstLine)
{
  // fuzz_bag: chunk_pos 0 was let through like an unindexed bag's index_pos 0, and rosbag read
  // "#ROS" there as a header length of 1.4 GB.
  std::string bytes = readBytes(bag);
  const std::vector<BagRecord> top = bagRecords(bytes, 13, bytes.size());
  const auto info = std::find_if(top.begin(), top.end(), [](const BagRecord& r) { return r.op() == '\x06'; });
  ASSERT_NE(info, top.end());
  const std::size_t pos_at = bytes.find("chunk_pos=", info->at) + 10;
  ASSERT_LT(pos_at, info->data_at);
  bytes.replace(pos_at, 8, std::string(8, '\0'));
  const std::string damaged = (dir / "chunk_pos_zero.bag").string();
  std::ofstream(damaged, std::ios::binary) << bytes;
  expectToolRefuses(openLoopArguments(damaged),
                    { damaged, "a position (0) that is not the start of a record",
                      "top-level record at byte " + std::to_string(info->at) });
}

TEST_F(RetrainBagTest, RetrainToolRefusesAnUnindexedBag)
{
  const std::string active = (dir / "crashed.bag.active").string();
  writeCrashedRecording(active, records);
  expectToolRefuses(openLoopArguments(active), { active, "unindexed", "rosbag reindex " + active });
}

TEST_F(RetrainBagTest, RetrainToolRefusesABagWithoutTrajectorySamples)
{
  const std::string states_only = (dir / "states.bag").string();
  test_support::RecordingContents contents;
  contents.trajectory_samples = false;
  writeRecording(states_only, *library, records, contents);
  expectToolRefuses(openLoopArguments(states_only) + " --mode open-loop",
                    { states_only, "no messages on topic trajectory_samples" });
}

TEST_F(RetrainBagTest, RetrainToolRefusesABagWithoutReferenceTrajectories)
{
  const std::string no_reference = (dir / "no_reference.bag").string();
  test_support::RecordingContents contents;
  contents.reference_trajectories = false;
  writeRecording(no_reference, *library, records, contents);
  expectToolRefuses(openLoopArguments(no_reference), { "reference_trajectories", "--trajectories FILE" });
  // With the library as a file it retrains.
  const std::string library_file = (dir / "trajectories.yaml").string();
  learning::saveTrajectoryLibrary({ "lib", io::Provenance{ "test", {}, "synthetic", "2026-01-01" }, *library, std::nullopt },
                                  library_file);
  const CommandResult r = retrain(openLoopArguments(no_reference) + " --trajectories " + library_file);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(learning::loadFmfnnSet(out).set, *online);
}

TEST_F(RetrainBagTest, RetrainToolRefusesWrongMessageTypes)
{
  const std::string wrong = (dir / "wrong.bag").string();
  {
    bag_io::BagWriter writer(wrong);
    writer.write("/reference_trajectories", ros::Time(1.0), std_msgs::String());
    writer.write("/trajectory_samples", ros::Time(1.0), toMsg(records.front(), std_msgs::Header()));
    writer.close();
  }
  expectToolRefuses(openLoopArguments(wrong),
                    { wrong, "topic /reference_trajectories", "holds std_msgs/String messages",
                      "expected fuzzy_visual_servo/ReferenceTrajectories" });
}

TEST_F(RetrainBagTest, RetrainToolRefusesATopicWithTwoMessageTypes)
{
  // rosbag's C++ writer keys connections by topic, so the std_msgs/String lands on the
  // FeatureTrajectorySample connection: its bytes used to end in rosbag's bare "Buffer Overrun".
  const std::string mixed = (dir / "mixed.bag").string();
  {
    bag_io::BagWriter writer(mixed);
    writer.write("/trajectory_samples", ros::Time(1.0), toMsg(records.front(), std_msgs::Header()));
    writer.write("/trajectory_samples", ros::Time(1.1), std_msgs::String());
    writer.write("/trajectory_samples", ros::Time(1.2), toMsg(records[1], std_msgs::Header()));
    writer.close();
  }
  expectToolRefuses(openLoopArguments(mixed),
                    { mixed, "topic /trajectory_samples", "t = 1.100000 s",
                      "does not decode as fuzzy_visual_servo/FeatureTrajectorySample" });
}

TEST_F(RetrainBagTest, RetrainToolRefusesEmptyAndTooShortSegments)
{
  // Trial 0 of class 0 (9 + 4 samples), then trial 1 cut after its first sample.
  const std::vector<learning::TrajectorySample> short_trial(records.begin(), records.begin() + 14);
  const std::string short_bag = (dir / "short.bag").string();
  writeRecording(short_bag, *library, short_trial);
  expectToolRefuses(openLoopArguments(short_bag),
                    { short_bag + ", topic trajectory_samples, trial 1, class 0", "too short: 1 samples" });

  const std::string holey = (dir / "holey.bag").string();
  {
    bag_io::BagWriter writer(holey);
    std_msgs::Header header;
    writer.write("/reference_trajectories", ros::Time(1.0), toMsg(*library, {}, "a", "", header));
    for (const learning::TrajectorySample& r : records)
    {
      header.stamp += ros::Duration(test_support::kSamplePeriod);
      writer.write("/trajectory_samples", header.stamp, toMsg(r, header));
    }
    control::ServoStatus status;
    status.phase = control::ServoPhase::DToT;
    writer.write("/servo_state", header.stamp, toMsg(status, 12, 0.0, header));
    writer.close();
  }
  expectToolRefuses(openLoopArguments(holey), { holey, "trial 12", "empty D->T segment" });
}

TEST_F(RetrainBagTest, RetrainToolRefusesATableThatFailsValidation)
{
  std::string text = io::readTextFile(table);
  text.replace(text.find("weights: ["), 10, "weights: [.nan, ");
  std::ofstream(table) << text;
  expectToolRefuses(openLoopArguments(bag), { table, "networks[0].weights" });
  std::ofstream(table) << "schema_version: 1\n";
  expectToolRefuses(openLoopArguments(bag), { table });
}

TEST_F(RetrainBagTest, RetrainToolLeavesAnExistingOutputUnchangedOnFailure)
{
  std::ofstream(out) << "precious\n";
  const std::string cut = (dir / "cut.bag").string();
  std::ofstream(cut, std::ios::binary) << readBytes(bag).substr(0, 100);
  const CommandResult r = retrain(openLoopArguments(cut));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(readBytes(out), "precious\n");
}

TEST_F(RetrainBagTest, RetrainToolRefusesClosedLoopOptionsInOpenLoop)
{
  expectToolRefuses(openLoopArguments(bag) + " --trials 3", { "--trials applies to closed-loop" });
  expectToolRefuses(openLoopArguments(bag) + " --mode sideways", { "--mode", "sideways" });
}

TEST_F(RetrainBagTest, RetrainToolRefusesTheSameRunInACopyOfItsBag)
{
  // Issue 26, row 10: a copy of the bag under another name passed the same-file check and
  // trained the same run twice. Its samples name it: refused, naming both, nothing written.
  const std::string copy = (dir / "copy.bag").string();
  writeRecording(copy, *library, records);
  expectToolRefuses("--bag " + bag + " --bag " + copy + " --table " + table + " --out " + out,
                    { copy + ", topic trajectory_samples, trial 0, class 0: the same",
                      "as " + bag + ", topic trajectory_samples, trial 0, class 0", "given twice" });
}

TEST_F(RetrainBagTest, RetrainLaunchRunsTheToolOnTheBagsGiven)
{
  const std::string second = (dir / "second.bag").string();
  writeRecording(second, *library, anotherRun());
  const CommandResult args = runCommand("roslaunch --args retrain fuzzy_visual_servo retrain.launch bag:=\"" + bag + " " +
                                 second + "\" table:=" + table + " out:=" + out + " args:=\"--date 2026-02-03\"");
  ASSERT_EQ(args.status, 0) << args.output;
  expectContains(args.output, { "--bag " + bag + " --bag " + second, "--table " + table, "--out " + out, "__name:=" });
  // The command line roslaunch would run, with its ROS arguments, retrains.
  const CommandResult r = runCommand(args.output.substr(0, args.output.find_last_not_of("\n") + 1));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(RetrainBagTest, RecordLaunchRecordsTheTopicsRetrainingNeeds)
{
  const CommandResult args =
      runCommand("roslaunch --args /record_run fuzzy_visual_servo record.launch bag:=/tmp/run.bag extra_topics:=camera/image_raw");
  ASSERT_EQ(args.status, 0) << args.output;
  expectContains(args.output, { "record -O /tmp/run.bag", " trajectory_samples ", " servo_state ", " features ",
                                " estimate ", " camera_motion ", " reference_trajectories ", " /tf ", " /tf_static ",
                                " ground_truth/camera_pose ", " ground_truth/object_pose ", " camera/image_raw " });
  const CommandResult without_truth = runCommand(
      "roslaunch --args /robot1/record_run fuzzy_visual_servo record.launch bag:=/tmp/run.bag ground_truth:=false ns:=robot1");
  ASSERT_EQ(without_truth.status, 0) << without_truth.output;
  EXPECT_EQ(without_truth.output.find("ground_truth"), std::string::npos) << without_truth.output;
  expectContains(without_truth.output, { "ROS_NAMESPACE=\"/robot1\"" });
}

// Issue 26, rows 8 and 10: a recording made on another robot kind, with another square or in
// another camera's pixels than the table's rig is refused before anything is written; the same
// rig is accepted, said so, and recorded in the new table.
TEST_F(RetrainBagTest, ARecordingOfAnotherRigIsRefusedAndTheTablesRigIsKept)
{
  const learning::RecordingRig paper = learning::paperRig();
  RigDescription rig;
  rig.scenario = "scenario_paper.yaml";
  rig.robot = "scara";
  rig.object_side = paper.object_side;
  rig.fx = rig.fy = 600.0;  // the camera's own; the features are in the tables' (reference) pixels
  rig.cx = 319.5;
  rig.cy = 239.5;
  rig.width = 640;
  rig.height = 480;
  const auto recording = [&](const std::string& name, const RigDescription& r, const CameraIntrinsics& camera) {
    const std::string path = (dir / name).string();
    test_support::RecordingContents contents;
    contents.rig = r;
    contents.features_camera = camera;
    writeRecording(path, *library, records, contents);
    return path;
  };

  const std::string same = recording("same.bag", rig, paper.camera);
  const CommandResult accepted = retrain(openLoopArguments(same));
  ASSERT_EQ(accepted.status, 0) << accepted.output;
  expectContains(accepted.output, { same + ": rig checked against the table (robot scara, square 0.04 m, "
                                           "features' camera fx 750, fy 750, cx 319.5, cy 239.5 px)" });
  const learning::RecordingRig kept = learning::recordedRig(learning::loadFmfnnSet(out).provenance, out);
  EXPECT_EQ(kept.robot, paper.robot);
  EXPECT_EQ(kept.object_side, paper.object_side);
  EXPECT_EQ(kept.camera, paper.camera);
  fs::remove(out);

  RigDescription free = rig;
  free.robot = "free_camera";
  expectToolRefuses(openLoopArguments(recording("free.bag", free, paper.camera)),
                    { "free.bag was recorded on the free_camera (topic rig_description, field robot)", table });
  RigDescription bigger = rig;
  bigger.object_side = 0.046;
  expectToolRefuses(openLoopArguments(recording("bigger.bag", bigger, paper.camera)),
                    { "bigger.bag was recorded with a square of side 0.046 m", "field object_side", table, "0.04 m" });
  CameraIntrinsics own = paper.camera;
  own.fx = own.fy = 600.0;
  expectToolRefuses(openLoopArguments(recording("own_pixels.bag", rig, own)),
                    { "own_pixels.bag was recorded with features in the pixels of a camera of fx 600",
                      "topic features, fields fx, fy, cx, cy", table, "~range_table" });
  // Of two bags, the one of another rig is named.
  expectToolRefuses("--bag " + same + " --bag " + recording("bigger2.bag", bigger, paper.camera) + " --table " + table +
                        " --out " + out,
                    { "bigger2.bag was recorded with a square of side 0.046 m" });
  RigDescription bogus = rig;
  bogus.robot = "puma";
  expectToolRefuses(openLoopArguments(recording("bogus.bag", bogus, paper.camera)),
                    { "bogus.bag, topic /rig_description message 0: robot: 'puma'" });

  // A table learnt on another rig refuses the paper's recording, naming its rig.
  learning::FmfnnSetFile other = learning::loadFmfnnSet(table);
  learning::RecordingRig free_rig = paper;
  free_rig.robot = "free_camera";
  learning::recordRig(free_rig, &other.provenance);
  const std::string free_table = (dir / "free_table.yaml").string();
  learning::saveFmfnnSet(other, free_table);
  expectToolRefuses("--bag " + same + " --table " + free_table + " --out " + out,
                    { "was recorded on the scara", free_table, "learnt on the free_camera" });
}

TEST_F(RetrainBagTest, FeaturesInTwoCamerasOrRigsThatChangeAreRefused)
{
  const std::string mixed = (dir / "mixed_cameras.bag").string();
  {
    bag_io::BagWriter writer(mixed);
    for (int i = 0; i < 2; ++i)
    {
      ImageFeatures f;
      f.header.stamp = ros::Time(1.0 + i);
      f.fx = f.fy = i == 0 ? 750.0 : 600.0;
      writer.write("/features", f.header.stamp, f);
    }
    writer.close();
  }
  expectReadFails({ mixed }, { mixed, "topic /features", "another camera (fx, fy, cx, cy) than the features before it" },
                  false);
  const std::string changed = (dir / "changed_rig.bag").string();
  {
    bag_io::BagWriter writer(changed);
    RigDescription rig;
    rig.robot = "scara";
    rig.fx = rig.fy = 750.0;
    rig.width = 640;
    rig.height = 480;
    for (double side : { 0.04, 0.05 })
    {
      rig.object_side = side;
      writer.write("/rig_description", ros::Time(side * 100.0), rig);
    }
    writer.close();
  }
  expectReadFails({ changed }, { changed, "topic /rig_description message 1", "another robot or square" }, false);
}

}  // namespace
TEST_F(RetrainBagTest, PlotExperimentRefusesBadBagsAndOutputsCleanlyLeavingNoFolder)
{
  // The figures of a good recording, then the same run refused for each bad bag and each output it
  // must not replace; a refused run leaves no folder behind.
  const std::string plot = std::string("/usr/bin/python3 ") + PLOT_TOOL;
  const fs::path figures = dir / "figures";
  CommandResult r = runCommand(plot + " --bag " + bag + " --out " + figures.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(figures / "fig9_feature_trajectories.png")) << r.output;

  const std::string truncated = (dir / "truncated.bag").string();
  {
    const std::string bytes = readBytes(bag);
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  const std::string strings = (dir / "strings.bag").string();
  {
    bag_io::BagWriter writer(strings);
    writer.write("/trajectory_samples", ros::Time(1.0), std_msgs::String());
    writer.close();
  }
  const std::string text = (dir / "text.bag").string();
  std::ofstream(text) << "not a bag\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
    { truncated, "not a readable bag" },
    { strings, "topic /trajectory_samples holds std_msgs/String messages, expected "
               "fuzzy_visual_servo/FeatureTrajectorySample" },
    { text, "not a readable bag" },
    { (dir / "missing.bag").string(), "no such bag file" },
  };
  for (const auto& [input, message] : bad)
  {
    const fs::path folder = dir / ("out_" + fs::path(input).stem().string());
    r = runCommand(plot + " --bag " + input + " --out " + folder.string());
    EXPECT_EQ(r.status, 1) << r.output;
    expectContains(r.output, { "plot_experiment: " + input, message });
    EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(folder)) << input << ": left " << folder;
  }

  // A FIFO or a link where the figure goes is not replaced (the synthetic recording has no
  // camera poses, so Fig. 9 is its one figure).
  const fs::path guarded = dir / "guarded";
  const fs::path figure = guarded / "fig9_feature_trajectories.png";
  fs::create_directories(guarded);
  ASSERT_EQ(::mkfifo(figure.c_str(), 0644), 0);
  r = runCommand(plot + " --bag " + bag + " --out " + guarded.string());
  EXPECT_EQ(r.status, 1) << r.output;
  expectContains(r.output, { figure.string(), "not a regular file" });
  EXPECT_TRUE(fs::is_fifo(figure));
  fs::remove(figure);
  fs::create_symlink(bag, figure);
  const std::string before = readBytes(bag);
  r = runCommand(plot + " --bag " + bag + " --out " + guarded.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(fs::is_symlink(figure));
  EXPECT_EQ(readBytes(bag), before) << "the bag behind the link was written over";
}

}  // namespace fuzzy_visual_servo
