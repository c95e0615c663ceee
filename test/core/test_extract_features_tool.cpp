// The extract_features tool: YAML per image, unreadable files named and counted in the exit
// status while the other images are still processed.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include "render_support.h"

namespace fvs = fuzzy_visual_servo;
namespace fs = std::filesystem;

namespace
{
struct ToolRun
{
  int status;
  std::string out;
  std::string err;
};

ToolRun runTool(const std::string& args, const fs::path& dir)
{
  const fs::path err_file = dir / "stderr.txt";
  const std::string command = std::string(EXTRACT_FEATURES_TOOL) + " " + args + " 2>" + err_file.string();
  ToolRun run;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe))
    run.out += buffer.data();
  run.status = WEXITSTATUS(pclose(pipe));
  FILE* err = std::fopen(err_file.c_str(), "r");
  while (err && std::fgets(buffer.data(), buffer.size(), err))
    run.err += buffer.data();
  if (err)
    std::fclose(err);
  return run;
}

class ExtractFeaturesTool : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("fvs_extract_features_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const auto k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
    pose_.centre = Eigen::Vector3d(0.01, -0.02, 0.25);
    pose_.roll = 0.15;
    cv::imwrite((dir_ / "square.png").string(), fvs::test::renderSquare(pose_, k));
    cv::imwrite((dir_ / "dark.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(20)));
    centre_ = fvs::test::projectCentre(pose_, k) - Eigen::Vector2d(k.cx, k.cy);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  fvs::test::SquarePose pose_;
  Eigen::Vector2d centre_;
};

TEST_F(ExtractFeaturesTool, PrintsFeaturesOfEachImageAsYaml)
{
  const ToolRun run = runTool((dir_ / "square.png").string() + " " + (dir_ / "dark.png").string(), dir_);
  EXPECT_EQ(run.status, 0) << run.err;
  const YAML::Node doc = YAML::Load(run.out);
  ASSERT_TRUE(doc.IsSequence());
  ASSERT_EQ(doc.size(), 2u);
  const YAML::Node square = doc[0];
  EXPECT_EQ(square["file"].as<std::string>(), (dir_ / "square.png").string());
  EXPECT_TRUE(square["valid"].as<bool>());
  EXPECT_EQ(square["corners"].size(), 4u);
  EXPECT_NEAR(square["F1"].as<double>(), centre_.x(), 0.1);
  EXPECT_NEAR(square["F2"].as<double>(), centre_.y(), 0.1);
  EXPECT_NEAR(square["F6"].as<double>(), pose_.roll, 0.2 * M_PI / 180);
  const YAML::Node dark = doc[1];
  EXPECT_FALSE(dark["valid"].as<bool>());
  EXPECT_EQ(dark["reason"].as<std::string>().rfind("no_blob", 0), 0u);
  EXPECT_TRUE(dark["F3"].IsNull());
}

TEST_F(ExtractFeaturesTool, UnreadableFileIsNamedAndOthersStillProcessed)
{
  const std::string missing = (dir_ / "missing.png").string();
  const ToolRun run = runTool(missing + " " + (dir_ / "square.png").string(), dir_);
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;
  const YAML::Node doc = YAML::Load(run.out);
  ASSERT_EQ(doc.size(), 1u);
  EXPECT_TRUE(doc[0]["valid"].as<bool>());
}

TEST_F(ExtractFeaturesTool, UnknownOptionIsAUsageError)
{
  EXPECT_EQ(runTool("--no-such-option " + (dir_ / "square.png").string(), dir_).status, 2);
}

TEST_F(ExtractFeaturesTool, ATinyImageBetweenGoodOnesIsReportedNotFatal)
{
  // A 1 x 1 image used to end the tool in cv::resize, without any output.
  cv::imwrite((dir_ / "one_pixel.png").string(), cv::Mat(1, 1, CV_8UC1, cv::Scalar(255)));
  const std::string good = (dir_ / "square.png").string();
  const ToolRun run = runTool(good + " " + (dir_ / "one_pixel.png").string() + " " + good, dir_);
  EXPECT_EQ(run.status, 0) << run.err;
  const YAML::Node doc = YAML::Load(run.out);
  ASSERT_EQ(doc.size(), 3u);
  EXPECT_TRUE(doc[0]["valid"].as<bool>());
  EXPECT_FALSE(doc[1]["valid"].as<bool>());
  EXPECT_TRUE(doc[2]["valid"].as<bool>());
}

TEST_F(ExtractFeaturesTool, NumbersThatAreNotFiniteOrOutOfRangeAreUsageErrors)
{
  const std::string image = " " + (dir_ / "square.png").string();
  for (const char* bad : { "--fx nan", "--fy inf", "--cx inf", "--fx -750", "--fx 0", "--fixed-threshold 300",
                           "--fixed-threshold -1", "--fixed-threshold 1.5" })
  {
    const ToolRun run = runTool(bad + image, dir_);
    EXPECT_EQ(run.status, 2) << bad;
    EXPECT_NE(run.err.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << bad << ": " << run.out;
  }
}

}  // namespace
