// Every command-line tool of the package answers --help with its usage and exit status 0, and
// a flag it does not know with its usage and exit status 2, at once and without a ROS master
// (issue 24: demo_supervisor hung on both, feature_demo ran a demo on anything,
// make_retrain_playback_bag called --help unknown). Every other executable of the package's
// folder (the benchmarks, the tests) answers --help without a master too. And the package's
// folder holds no file-system loop (rosrun's find printed one twice per call).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../support/run_command.h"

namespace
{
const std::vector<std::string> kTools = { "calibrate",      "demo_supervisor", "estimator_accuracy",
                                          "experiment",     "extract_features", "feature_demo",
                                          "make_retrain_playback_bag", "pipeline_latency", "plot_experiment",
                                          "retrain",        "sweep_driver",     "use_sim_time_guard" };

fuzzy_visual_servo::test_support::CommandResult run(const std::string& tool, const std::string& argument)
{
  // No master: a tool that contacted one would wait; the kill turns a hang into a failure.
  return fuzzy_visual_servo::test_support::runCommand("ROS_MASTER_URI=http://127.0.0.1:1 timeout -s KILL 20 " +
                                                      std::string(TOOL_DIR) + "/" + tool + " " + argument);
}

bool showsUsage(const std::string& output)
{
  return output.find("usage") != std::string::npos;
}

/// The executable regular files of the package's folder of programs.
std::vector<std::string> executables()
{
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(TOOL_DIR))
  {
    struct stat st;
    const std::string name = entry.path().filename().string();
    // fuzz_*: libFuzzer programs of the sanitizer workspace, whose flags are -help=1 and whose
    // other arguments are inputs to run.
    if (entry.is_regular_file() && ::stat(entry.path().c_str(), &st) == 0 && (st.st_mode & S_IXUSR) &&
        name.rfind("fuzz_", 0) != 0)
      names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

TEST(ToolUsage, EveryToolAnswersHelpWithItsUsageAndExitZero)
{
  for (const std::string& tool : kTools)
  {
    const auto r = run(tool, "--help");
    EXPECT_EQ(r.status, 0) << tool << "\n" << r.output;
    EXPECT_TRUE(showsUsage(r.output)) << tool << "\n" << r.output;
  }
}

TEST(ToolUsage, EveryExecutableOfThePackageAnswersHelpWithoutAMaster)
{
  const std::vector<std::string> names = executables();
  // The list of tools above is all there: a tool added to the folder but not to kTools is found
  // here (and a test binary answers gtest's --help, a benchmark Google Benchmark's).
  for (const std::string& tool : kTools)
    EXPECT_NE(std::find(names.begin(), names.end(), tool), names.end()) << tool << " is not in " << TOOL_DIR;
  double slowest = 0.0;
  std::string slowest_name;
  for (const std::string& name : names)
  {
    const auto start = std::chrono::steady_clock::now();
    const auto r = run(name, "--help");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.status, 0) << name << " --help\n" << r.output;
    if (name.rfind("test_", 0) != 0 && name.rfind("bench_", 0) != 0)
    {
      EXPECT_NE(std::find(kTools.begin(), kTools.end(), name), kTools.end())
          << name << " is a tool of the package's folder that this test does not know: add it to kTools";
    }
    if (seconds > slowest)
    {
      slowest = seconds;
      slowest_name = name;
    }
  }
  // Reported, not asserted (timings do not travel): the goal is within 2 s.
  std::cout << names.size() << " executables answered --help; the slowest, " << slowest_name << ", in " << slowest
            << " s\n";
}

TEST(ToolUsage, ThePackageFolderHoldsNoFileSystemLoop)
{
  // What rosrun runs over the package's folder (find -L): a loop prints a warning per call.
  const auto r = fuzzy_visual_servo::test_support::runCommand("find -L " + std::string(PACKAGE_DIR) +
                                                              " -name __no_such_file__");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("loop"), std::string::npos) << r.output;
}

TEST(ToolUsage, EveryToolRefusesAnUnknownFlagWithItsUsageAndExitTwo)
{
  for (const std::string& tool : kTools)
  {
    const auto r = run(tool, "--bogus-flag");
    EXPECT_EQ(r.status, 2) << tool << "\n" << r.output;
    EXPECT_TRUE(showsUsage(r.output)) << tool << "\n" << r.output;
  }
  // feature_demo's one argument is a frame count, nothing else.
  for (const char* bad : { "abc", "-5", "1", "2x" })
    EXPECT_EQ(run("feature_demo", bad).status, 2) << bad;
  EXPECT_EQ(run("feature_demo", "3").status, 0);
}

TEST(ToolUsage, AnOptionGivenTwiceIsRefusedUnlessItLists)
{
  // Issue 26, row 11: `--fault drop=0.1 --fault drop=0.2` ran with the last one, without a word.
  // One single-valued option of each tool that parses options itself, given twice.
  const std::vector<std::pair<std::string, std::string>> twice = {
    { "calibrate", "--date 2026-01-01 --date 2026-01-02" },
    { "estimator_accuracy", "--steps 2 --steps 3" },
    { "experiment", "servo --fault drop=0.1 --fault drop=0.2" },
    { "extract_features", "--fx 700 --fx 800 x.png" },
    { "pipeline_latency", "--images 5 --images 6" },
    { "retrain", "--bag a.bag --table t.yaml --table u.yaml --out o.yaml" },
    { "make_retrain_playback_bag", "--out-dir a --out-dir b" },
  };
  for (const auto& [tool, arguments] : twice)
  {
    const auto r = run(tool, arguments);
    EXPECT_EQ(r.status, 2) << tool << " " << arguments << "\n" << r.output;
    EXPECT_NE(r.output.find("given twice"), std::string::npos) << tool << "\n" << r.output;
  }
  // The listing options still list: two bags are two recordings (refused here only later, for
  // the missing files).
  const auto starts = run("retrain", "--bag a.bag --bag b.bag --table t.yaml --out o.yaml");
  EXPECT_EQ(starts.output.find("given twice"), std::string::npos) << starts.output;
}

// Issue 26, item 5: with the file size limit of a full disk, each tool that writes a file
// exits 1 naming it and leaves nothing new behind (experiment and calibrate have their own
// tests beside their other outputs: test_experiments, test_estimation_sim).
TEST(ToolUsage, AFullDiskEndsInAnErrorAndLeavesNothingBehind)
{
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("fvs_full_disk_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string package = PACKAGE_DIR;
  const std::vector<std::pair<std::string, std::string>> writers = {
    { "retrain", "--bag " + package + "/test/data/retrain_playback.bag --table " + package +
                     "/config/rules/fmfnn.yaml --trajectories " + package +
                     "/test/data/retrain_playback/trajectories.yaml --out " + (dir / "new.yaml").string() },
    { "make_retrain_playback_bag", "--out-dir " + (dir / "playback" / "deeper").string() + " --rules-dir " + package +
                                       "/config/rules --scenario " + package + "/config/scenario_paper.yaml --urdf " +
                                       package + "/urdf/scara.urdf" },
  };
  for (const auto& [tool, arguments] : writers)
  {
    // 1 KiB: neither the table (3 KiB) nor the bag (tens of KiB) fits.
    const auto r = fuzzy_visual_servo::test_support::runCommand("bash -c \"trap '' XFSZ; ulimit -f 1; exec " +
                                                                std::string(TOOL_DIR) + "/" + tool + " " + arguments +
                                                                "\"");
    EXPECT_EQ(r.status, 1) << tool << "\n" << r.output;
    EXPECT_NE(r.output.find(dir.string()), std::string::npos) << tool << " does not name the file\n" << r.output;
    EXPECT_TRUE(fs::is_empty(dir)) << tool << " left something in " << dir;
  }
  fs::remove_all(dir);
}
