#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "../support/temp_dir_test.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
namespace fs = std::filesystem;
using test_support::bitsOf;

constexpr double EPS = 0.0;  // a round trip must not move any double

const char* const kLibraryText = R"(schema_version: 1
name: approach
provenance:
  tool: test
  parameters: {acceleration: 0.1}
  scenario: fixture
  date: 2000-01-01
sample_period: 0.16
trajectory_count: 2
trajectories:
  - delta_f3_at_d: 600.0
    f3_at_d: 11000.0
    f3_at_t: 14000.0
    f3: [11000.0, 12500.0, 14000.0]
  - delta_f3_at_d: 800.0
    f3_at_d: 11100.0
    f3_at_t: 14100.0
    distance_to_target: [0.02, 0.005, 0.0]
    f3: [11100.0, 13000.0, 14100.0]
)";

const char* const kFmfnnText = R"(schema_version: 1
name: approach_fmfnn
provenance:
  tool: test
  parameters: {eta: 5.0e-07}
  scenario: fixture
  date: 2000-01-01
network_count: 2
networks:
  - delta_f3: 600.0
    slope: 1.0
    centres: [10000.0, 12000.0, 14000.0, 15000.0]
    weights: [0.01, 0.005, 0.001, -0.001]
  - delta_f3: 800.0
    slope: 0.5
    centres: [10000.0, 14000.0]
    weights: [0.02, 0.0]
)";

// text with the first occurrence of from replaced by to.
std::string edited(const std::string& text, const std::string& from, const std::string& to)
{
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  std::string result = text;
  return at == std::string::npos ? result : result.replace(at, from.size(), to);
}

class LearningFilesTest : public test_support::TempDirTest
{
protected:
  LearningFilesTest() : TempDirTest("fvs_learning_files") {}

  void SetUp() override
  {
    TempDirTest::SetUp();
    if (HasFatalFailure())
      return;

    std::mt19937 rng(23);
    std::uniform_real_distribution<double> step(1.0 / 7.0, 900.0 / 7.0);
    std::uniform_real_distribution<double> weight(-0.011, 0.011);
    io::Provenance provenance;
    provenance.tool = "train_fmfnn 1.0";
    provenance.scenario = "synthetic approach from L_1..L_3, 1 ms plant, lag 6.5/(s+6.5)";
    provenance.date = "2000-05-01T12:00:00Z";

    std::vector<DesiredTrajectory> trajectories;
    std::vector<double> keys;
    std::vector<Fmfnn> networks;
    double delta = 300.0 / 3.0;
    for (int i = 0; i < 3; ++i)
    {
      delta += step(rng);
      DesiredTrajectory t;
      t.delta_f3_at_d = delta;
      t.f3_at_d = 11000.0 + step(rng);
      t.f3.push_back(t.f3_at_d);
      for (int k = 0; k < 8; ++k)
        t.f3.push_back(t.f3.back() + step(rng));
      t.f3_at_t = t.f3.back();
      t.crossing_offset = i == 0 ? 0.0 : 0.1 * i + 1.0 / 3.0;
      if (i != 1)
        for (std::size_t k = 0; k < t.f3.size(); ++k)
          t.distance_to_target.push_back(0.1 / static_cast<double>(k + 3));
      trajectories.push_back(t);

      Fmfnn network = Fmfnn::initial(t.f3_at_d, t.f3_at_t, 0.0107, FmfnnLayout{}, 1.0 + i / 3.0);
      for (std::size_t j = 0; j < network.size(); ++j)
        network.addToWeight(j, weight(rng));
      keys.push_back(delta);
      networks.push_back(network);
    }
    io::Provenance library_provenance = provenance;
    library_provenance.setParameter("acceleration", 0.1);
    library = std::make_unique<TrajectoryLibraryFile>(
        TrajectoryLibraryFile{ "approach_l1_to_l3", library_provenance, TrajectoryLibrary(0.16, trajectories), std::nullopt });

    io::Provenance set_provenance = provenance;
    LearningParameters learning;
    learning.rule = LearningRule::MembershipWeighted;
    learning.eta = 2e-6 / 3.0;
    learning.credit_delay = 2;
    recordTraining(FmfnnLayout{}, 1.0, learning, 30, &set_provenance);
    set_provenance.parameters["seed"] = "23";
    set = std::make_unique<FmfnnSetFile>(FmfnnSetFile{ "approach_fmfnn", set_provenance, FmfnnSet(keys, networks) });
  }

  // Loads a bad file and checks that the error names the file and starts with field.
  template <typename Load>
  void expectRejected(Load load, const std::string& text, const std::string& field)
  {
    const std::string file = write("bad.yaml", text);
    try
    {
      load(file);
      ADD_FAILURE() << "accepted a bad file, expected an error naming " << field << ":\n" << text;
    }
    catch (const io::FileFormatError& e)
    {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.field().substr(0, field.size()), field) << e.what();
      EXPECT_EQ(std::string(e.what()).find(file + ": " + field), 0u) << e.what();
    }
  }

  void expectLibraryRejected(const std::string& text, const std::string& field)
  {
    expectRejected([](const std::string& file) { loadTrajectoryLibrary(file); }, text, field);
  }

  void expectFmfnnRejected(const std::string& text, const std::string& field)
  {
    expectRejected([](const std::string& file) { loadFmfnnSet(file); }, text, field);
  }

  std::unique_ptr<TrajectoryLibraryFile> library;
  std::unique_ptr<FmfnnSetFile> set;
};

TEST_F(LearningFilesTest, SavedLibraryLoadsBackBitForBit)
{
  const std::string file = path("library.yaml");
  saveTrajectoryLibrary(*library, file);
  const TrajectoryLibraryFile loaded = loadTrajectoryLibrary(file);
  EXPECT_EQ(loaded, *library);
  for (std::size_t i = 0; i < library->library.size(); ++i)
  {
    const DesiredTrajectory& a = loaded.library.trajectory(i);
    const DesiredTrajectory& b = library->library.trajectory(i);
    EXPECT_EQ(bitsOf(a.delta_f3_at_d), bitsOf(b.delta_f3_at_d));
    ASSERT_EQ(a.f3.size(), b.f3.size());
    for (std::size_t k = 0; k < a.f3.size(); ++k)
    {
      EXPECT_EQ(bitsOf(a.f3[k]), bitsOf(b.f3[k]));
      EXPECT_LE(std::abs(a.f3[k] - b.f3[k]), EPS);
    }
    EXPECT_EQ(a.distance_to_target, b.distance_to_target);
    EXPECT_EQ(bitsOf(a.crossing_offset), bitsOf(b.crossing_offset));
  }
  EXPECT_TRUE(loaded.library.trajectory(1).distance_to_target.empty());
  EXPECT_EQ(loaded.library.samplePeriod(), 0.16);
}

TEST_F(LearningFilesTest, TheRecordedPlantLoadsBackAndIsValidated)
{
  // Issue 22: the tables record the plant they were learnt on.
  TrajectoryLibraryFile with_plant = *library;
  Plant plant;
  plant.visual_period = 0.16;
  plant.command_delay_samples = 2;
  plant.lag_pole = 3.25;
  plant.rotation_lag_pole = 13.0;
  plant.max_translation = 0.0055;
  plant.max_rotation = 0.04;
  with_plant.plant = plant;
  const std::string file = path("library_with_plant.yaml");
  saveTrajectoryLibrary(with_plant, file);
  const TrajectoryLibraryFile loaded = loadTrajectoryLibrary(file);
  ASSERT_TRUE(loaded.plant);
  EXPECT_EQ(*loaded.plant, plant);
  EXPECT_EQ(loaded, with_plant);
  EXPECT_TRUE(plantDifferences(*loaded.plant, plant).empty());

  const std::string text = io::readTextFile(file);
  expectLibraryRejected(edited(text, "command_delay_samples: 2", "command_delay_samples: 11"),
                        "plant.command_delay_samples");
  expectLibraryRejected(edited(text, "command_delay_samples: 2", "command_delay_samples: -1"),
                        "plant.command_delay_samples");
  expectLibraryRejected(edited(text, "lag_pole_per_s: 3.25", "lag_pole_per_s: 0"), "plant.lag_pole_per_s");
  expectLibraryRejected(edited(text, "max_rotation_rad: 0.04", "max_rotation_rad: .nan"), "plant.max_rotation_rad");
  expectLibraryRejected(edited(text, "visual_period_s: 0.16", "visual_period_s: 0.08"), "plant.visual_period_s");
  expectLibraryRejected(edited(text, "  lag_pole_per_s: 3.25\n", ""), "plant.lag_pole_per_s");
  expectLibraryRejected(edited(text, "  lag_pole_per_s: 3.25", "  lag_pole_per_s: 3.25\n  lag_pole: 3"), "plant.lag_pole");

  // Nothing is written for a plant that could not be read back.
  with_plant.plant->command_delay_samples = 11;
  EXPECT_THROW(saveTrajectoryLibrary(with_plant, file), std::invalid_argument);
  EXPECT_EQ(*loadTrajectoryLibrary(file).plant, plant);
}

TEST(PlantRecord, DifferencesNameEachFieldWithBothValues)
{
  Plant a, b;
  EXPECT_TRUE(plantDifferences(a, b).empty());
  b.command_delay_samples = 2;
  b.lag_pole = 3.0;
  const std::vector<std::string> d = plantDifferences(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0], "command_delay_samples 1 vs 2");
  EXPECT_EQ(d[1], "lag_pole_per_s 6.5 vs 3");
  EXPECT_EQ(findPlantProblem(a), "");
  b.visual_period = 0.0;
  EXPECT_EQ(findPlantProblem(b).rfind("visual_period_s:", 0), 0u) << findPlantProblem(b);
}

TEST_F(LearningFilesTest, SavedFmfnnSetLoadsBackBitForBit)
{
  const std::string file = path("fmfnn.yaml");
  saveFmfnnSet(*set, file);
  const FmfnnSetFile loaded = loadFmfnnSet(file);
  EXPECT_EQ(loaded, *set);
  for (std::size_t i = 0; i < set->set.size(); ++i)
  {
    EXPECT_EQ(bitsOf(loaded.set.deltaF3Keys()[i]), bitsOf(set->set.deltaF3Keys()[i]));
    EXPECT_EQ(bitsOf(loaded.set.network(i).slope()), bitsOf(set->set.network(i).slope()));
    for (std::size_t j = 0; j < set->set.network(i).size(); ++j)
    {
      EXPECT_EQ(bitsOf(loaded.set.network(i).weights()[j]), bitsOf(set->set.network(i).weights()[j]));
      EXPECT_EQ(bitsOf(loaded.set.network(i).centres()[j]), bitsOf(set->set.network(i).centres()[j]));
    }
  }
  EXPECT_EQ(loaded.provenance.parameters.at("learning_rule"), "membership_weighted");
  EXPECT_EQ(loaded.provenance.parameters.at("credit_delay"), "2");
  EXPECT_EQ(loaded.provenance.parameters.at("trials"), "30");
  EXPECT_EQ(loaded.provenance.parameters.at("rule_count"), "11");
  EXPECT_EQ(std::stod(loaded.provenance.parameters.at("eta")), 2e-6 / 3.0);
  EXPECT_EQ(loaded.set.step(12000.0, 444.4), set->set.step(12000.0, 444.4));
}

TEST_F(LearningFilesTest, SameContentGivesByteIdenticalFiles)
{
  saveTrajectoryLibrary(*library, path("a.yaml"));
  saveTrajectoryLibrary(loadTrajectoryLibrary(path("a.yaml")), path("b.yaml"));
  EXPECT_EQ(io::readTextFile(path("a.yaml")), io::readTextFile(path("b.yaml")));
  EXPECT_EQ(io::readTextFile(path("a.yaml")), formatTrajectoryLibrary(*library));
  saveFmfnnSet(*set, path("c.yaml"));
  saveFmfnnSet(loadFmfnnSet(path("c.yaml")), path("d.yaml"));
  EXPECT_EQ(io::readTextFile(path("c.yaml")), io::readTextFile(path("d.yaml")));
  EXPECT_EQ(io::readTextFile(path("c.yaml")), formatFmfnnSet(*set));
}

TEST_F(LearningFilesTest, HandWrittenDocumentsLoad)
{
  const TrajectoryLibraryFile l = loadTrajectoryLibrary(write("library.yaml", kLibraryText));
  EXPECT_EQ(l.name, "approach");
  EXPECT_EQ(l.library.deltaF3Keys(), (std::vector<double>{ 600.0, 800.0 }));
  EXPECT_EQ(l.library.trajectory(1).distance_to_target, (std::vector<double>{ 0.02, 0.005, 0.0 }));
  EXPECT_EQ(l.provenance.parameters.at("acceleration"), "0.1");
  // Written before the classes shared one D: each begins at its own F3^D.
  EXPECT_EQ(l.library.trajectory(0).crossing_offset, 0.0);
  const FmfnnSetFile f = loadFmfnnSet(write("fmfnn.yaml", kFmfnnText));
  EXPECT_EQ(f.set.size(), 2u);
  EXPECT_EQ(f.set.network(1).slope(), 0.5);
  EXPECT_EQ(f.set.step(12000.0, 800.0), 0.5 * 0.01);
}

TEST_F(LearningFilesTest, FilesCutAnywhereAreRejected)
{
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> formats{
    { formatTrajectoryLibrary(*library), [](const std::string& text) { parseTrajectoryLibrary(text, "cut.yaml"); } },
    { formatFmfnnSet(*set), [](const std::string& text) { parseFmfnnSet(text, "cut.yaml"); } },
  };
  for (const auto& format : formats)
  {
    const std::string& text = format.first;
    ASSERT_EQ(text.substr(text.size() - 2), "]\n");
    // Dropping only the final line break loses nothing; every shorter cut must be detected.
    for (std::size_t length = 0; length + 1 < text.size(); ++length)
    {
      try
      {
        format.second(text.substr(0, length));
        ADD_FAILURE() << "accepted the file cut to " << length << " of " << text.size() << " bytes";
      }
      catch (const io::FileFormatError& e)
      {
        EXPECT_EQ(e.file(), "cut.yaml");
        EXPECT_FALSE(e.field().empty());
      }
    }
  }
}

TEST_F(LearningFilesTest, BadLibraryFilesAreRejectedNamingTheField)
{
  const std::string text = kLibraryText;
  expectLibraryRejected(edited(text, "schema_version: 1", "schema_version: 2"), "schema_version");
  expectLibraryRejected(edited(text, "name: approach", "name: an approach"), "name");
  expectLibraryRejected(edited(text, "sample_period: 0.16", "sample_period: -0.16"), "sample_period");
  expectLibraryRejected(edited(text, "sample_period: 0.16\n", ""), "sample_period");
  expectLibraryRejected(edited(text, "trajectory_count: 2", "trajectory_count: 3"), "trajectories");
  expectLibraryRejected(edited(text, "trajectory_count: 2", "trajectory_count: 0"), "trajectory_count");
  expectLibraryRejected(edited(text, "delta_f3_at_d: 800.0", "delta_f3_at_d: 600.0"),
                        "trajectories[1].delta_f3_at_d");
  expectLibraryRejected(edited(text, "delta_f3_at_d: 600.0", "delta_f3_at_d: -600.0"),
                        "trajectories[0].delta_f3_at_d");
  expectLibraryRejected(edited(text, "f3: [11000.0, 12500.0, 14000.0]", "f3: [11000.0, .nan, 14000.0]"),
                        "trajectories[0].f3[1]");
  expectLibraryRejected(edited(text, "f3: [11000.0, 12500.0, 14000.0]", "f3: [11000.0]"), "trajectories[0].f3");
  expectLibraryRejected(edited(text, "f3_at_t: 14100.0", "f3_at_t: 11100.0"), "trajectories[1].f3_at_t");
  expectLibraryRejected(edited(text, "[0.02, 0.005, 0.0]", "[0.02, 0.0]"), "trajectories[1].distance_to_target");
  expectLibraryRejected(edited(text, "[0.02, 0.005, 0.0]", "[0.02, -0.005, 0.0]"),
                        "trajectories[1].distance_to_target[1]");
  expectLibraryRejected(edited(text, "    f3_at_d: 11100.0", "    f3_at_d: 11100.0\n    f3_at_D: 1.0"),
                        "trajectories[1].f3_at_D");
  expectLibraryRejected(edited(text, "    f3_at_d: 11000.0\n", ""), "trajectories[0].f3_at_d");
  for (const char* offset : { "-0.1", "1.0", ".nan" })
    expectLibraryRejected(edited(text, "    f3_at_t: 14100.0", std::string("    f3_at_t: 14100.0\n    crossing_offset: ") + offset),
                          "trajectories[1].crossing_offset");
  expectLibraryRejected(edited(text, "  date: 2000-01-01\n", ""), "provenance.date");
  expectLibraryRejected(edited(text, "trajectories:", "trajectory:"), "trajectory");
  expectLibraryRejected(edited(text, "f3: [11000.0, 12500.0, 14000.0]", "f3: [11000.0, 12500.0, 14000.0"),
                        "trajectories");
  expectLibraryRejected("", "(document)");
}

TEST_F(LearningFilesTest, BadFmfnnFilesAreRejectedNamingTheField)
{
  const std::string text = kFmfnnText;
  expectFmfnnRejected(edited(text, "schema_version: 1", "schema_version: one"), "schema_version");
  expectFmfnnRejected(edited(text, "name: approach_fmfnn", "name: 9lives"), "name");
  expectFmfnnRejected(edited(text, "network_count: 2", "network_count: 1"), "networks");
  expectFmfnnRejected(edited(text, "delta_f3: 800.0", "delta_f3: 500.0"), "networks[1].delta_f3");
  expectFmfnnRejected(edited(text, "slope: 0.5", "slope: 0.0"), "networks[1].slope");
  expectFmfnnRejected(edited(text, "slope: 0.5", "slope: .inf"), "networks[1].slope");
  expectFmfnnRejected(edited(text, "[10000.0, 12000.0, 14000.0, 15000.0]", "[10000.0, 14000.0, 12000.0, 15000.0]"),
                      "networks[0].centres[2]");
  expectFmfnnRejected(edited(text, "[10000.0, 14000.0]", "[10000.0]"), "networks[1].centres");
  expectFmfnnRejected(edited(text, "weights: [0.02, 0.0]", "weights: [0.02]"), "networks[1].weights");
  expectFmfnnRejected(edited(text, "weights: [0.02, 0.0]", "weights: [0.02, nan]"), "networks[1].weights[1]");
  expectFmfnnRejected(edited(text, "    slope: 1.0\n", "    slope: 1.0\n    bias: 0.0\n"), "networks[0].bias");
  expectFmfnnRejected(edited(text, "    slope: 1.0\n", ""), "networks[0].slope");
}

TEST_F(LearningFilesTest, NetworksThatParseButCommandNoPhysicalStepAreRejected)
{
  // Weights of +-1e300 used to be accepted and drove the camera into the square.
  expectFmfnnRejected(edited(kFmfnnText, "weights: [0.02, 0.0]", "weights: [1e300, 0.0]"), "networks[1].weights[0]");
  expectFmfnnRejected(edited(kFmfnnText, "weights: [0.02, 0.0]", "weights: [0.02, -0.25]"), "networks[1].weights[1]");
  expectFmfnnRejected(edited(kFmfnnText, "centres: [10000.0, 14000.0]", "centres: [-10.0, 14000.0]"),
                      "networks[1].centres[0]");
  // ... and a set that would not read back is not written, the file it would replace untouched.
  const std::string file = write("fmfnn.yaml", kFmfnnText);
  FmfnnSetFile runaway = loadFmfnnSet(file);
  Fmfnn network = runaway.set.network(0);
  network.addToWeight(0, 1e300);
  runaway.set.replaceNetwork(0, network);
  EXPECT_THROW(saveFmfnnSet(runaway, file), std::invalid_argument);
  EXPECT_EQ(io::readTextFile(file), kFmfnnText);
}

TEST_F(LearningFilesTest, CentresWhoseDistanceOverflowsAreRejected)
{
  expectFmfnnRejected(edited(kFmfnnText, "centres: [10000.0, 14000.0]", "centres: [-1.7e308, 1.7e308]"),
                      "networks[1].centres");
}

TEST_F(LearningFilesTest, InvalidNameIsRefusedBeforeTheExistingFileIsTouched)
{
  const std::string file = path("library.yaml");
  saveTrajectoryLibrary(*library, file);
  const std::string before = io::readTextFile(file);
  TrajectoryLibraryFile invalid = *library;
  invalid.name = "approach l1";
  EXPECT_THROW(saveTrajectoryLibrary(invalid, file), std::invalid_argument);
  EXPECT_EQ(io::readTextFile(file), before);

  const std::string set_file = path("fmfnn.yaml");
  saveFmfnnSet(*set, set_file);
  const std::string set_before = io::readTextFile(set_file);
  FmfnnSetFile invalid_set = *set;
  invalid_set.name.clear();
  EXPECT_THROW(saveFmfnnSet(invalid_set, set_file), std::invalid_argument);
  EXPECT_EQ(io::readTextFile(set_file), set_before);
  EXPECT_EQ(entries(), (std::vector<std::string>{ "fmfnn.yaml", "library.yaml" }));
}

TEST_F(LearningFilesTest, FailedSaveLeavesNoTemporaryFile)
{
  const std::string occupied = path("occupied.yaml");
  fs::create_directory(occupied);
  EXPECT_THROW(saveTrajectoryLibrary(*library, occupied), std::runtime_error);
  EXPECT_THROW(saveFmfnnSet(*set, occupied), std::runtime_error);
  EXPECT_THROW(saveFmfnnSet(*set, path("missing/fmfnn.yaml")), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(occupied));
  EXPECT_EQ(entries(), std::vector<std::string>{ "occupied.yaml" });
}

TEST_F(LearningFilesTest, MissingFileIsReportedByName)
{
  const std::string file = path("absent.yaml");
  for (const std::function<void()>& load : std::vector<std::function<void()>>{
           [&] { loadTrajectoryLibrary(file); }, [&] { loadFmfnnSet(file); } })
  {
    try
    {
      load();
      ADD_FAILURE() << "loaded a missing file";
    }
    catch (const std::runtime_error& e)
    {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
