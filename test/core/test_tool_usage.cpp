// Every command-line tool of the package answers --help with its usage and exit status 0, and
// a flag it does not know with its usage and exit status 2, at once and without a ROS master
// (issue 24: demo_supervisor hung on both, feature_demo ran a demo on anything,
// make_retrain_playback_bag called --help unknown).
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
                                          "retrain",        "use_sim_time_guard" };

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

TEST(ToolUsage, EveryToolAnswersHelpWithItsUsageAndExitZero)
{
  for (const std::string& tool : kTools)
  {
    const auto r = run(tool, "--help");
    EXPECT_EQ(r.status, 0) << tool << "\n" << r.output;
    EXPECT_TRUE(showsUsage(r.output)) << tool << "\n" << r.output;
  }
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

}  // namespace
