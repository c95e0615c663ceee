// Issue 25, "layers that fail closed": cmake/check_ros_free_layer.cmake, which every build of the
// ROS-free libraries runs, shown failing on objects that read a ROS header and on a build that
// left nothing to check, and passing on the real core and baselines objects.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/run_command.h"

namespace fuzzy_visual_servo
{
namespace
{
namespace fs = std::filesystem;

class LayerCheck : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("fvs_layer_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "objects" / "src");
    std::ofstream(dir_ / "libfake.so") << "not a library";
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// An object whose dependency file lists `headers`.
  void object(const std::string& name, const std::string& headers) const
  {
    std::ofstream(dir_ / "objects" / "src" / (name + ".cpp.o.d"))
        << "src/" << name << ".cpp.o: /src/" << name << ".cpp \\\n " << headers << "\n";
  }

  test_support::CommandResult check(const fs::path& objects, const std::string& extra = "") const
  {
    return test_support::runCommand(std::string(CMAKE_TOOL) + " -DNAME=fake_core -DOBJECT_DIR=" + objects.string() +
                                    " \"-DROS_PACKAGES=ros;std_msgs;tf2\" -DPACKAGE_INCLUDE=/pkg/include/fuzzy_visual_servo"
                                    " -DDEVEL_INCLUDE=/ws/devel/include -DLIBRARY=" + (dir_ / "libfake.so").string() +
                                    " " + extra + " -P " + std::string(FVS_SOURCE_DIR) +
                                    "/cmake/check_ros_free_layer.cmake");
  }

  fs::path dir_;
};

TEST_F(LayerCheck, PassesObjectsThatReadNoRosHeader)
{
  object("plant", "/usr/include/eigen3/Eigen/Core /usr/include/c++/12/vector /pkg/include/fuzzy_visual_servo/common/plant.h");
  const test_support::CommandResult r = check(dir_ / "objects");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 objects of fake_core, none includes a ROS header"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "libfake.so"));
}

TEST_F(LayerCheck, FailsNamingTheObjectAndTheHeaderAndRemovesTheLibrary)
{
  for (const std::string header : { "/usr/include/std_msgs/Header.h", "/ws/devel/include/fuzzy_visual_servo/ServoState.h",
                                    "/pkg/include/fuzzy_visual_servo/ros/bag_io.h", "/usr/include/ros/time.h" })
  {
    SetUp();
    object("clean", "/usr/include/eigen3/Eigen/Core");
    object("leaky", "/usr/include/c++/12/vector " + header);
    const test_support::CommandResult r = check(dir_ / "objects");
    EXPECT_NE(r.status, 0) << header << "\n" << r.output;
    EXPECT_NE(r.output.find("fake_core must stay ROS-free"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("leaky: " + header), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("clean: "), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "libfake.so")) << "so that the next build links and checks it again";
  }
}

TEST_F(LayerCheck, FailsClosedWhenThereIsNothingToCheckUnlessToldToSkip)
{
  const test_support::CommandResult r = check(dir_ / "objects");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("no compiler dependency files"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fuzzy_visual_servo_SKIP_LAYER_CHECK"), std::string::npos) << r.output;
  std::ofstream(dir_ / "libfake.so") << "not a library";
  const test_support::CommandResult skipped = check(dir_ / "objects", "-DSKIP=ON");
  EXPECT_EQ(skipped.status, 0) << skipped.output;
  EXPECT_NE(skipped.output.find("not checked"), std::string::npos) << skipped.output;
}

TEST_F(LayerCheck, TheRealRosFreeLibrariesAreCheckedAndPass)
{
  // The objects this build made: the check runs on them after each build; here it is shown to
  // have had something to read.
  for (const char* library : { "fuzzy_visual_servo_core", "fuzzy_visual_servo_baselines" })
  {
    const fs::path objects = fs::path(FVS_BINARY_DIR) / "CMakeFiles" / (std::string(library) + ".dir");
    ASSERT_TRUE(fs::is_directory(objects)) << objects;
    const test_support::CommandResult r = test_support::runCommand(
        std::string(CMAKE_TOOL) + " -DNAME=" + library + " -DOBJECT_DIR=" + objects.string() +
        " \"-DROS_PACKAGES=ros;roscpp;std_msgs;tf2;rosbag;nodelet\" -DPACKAGE_INCLUDE=" + FVS_SOURCE_DIR +
        "/include/fuzzy_visual_servo -DDEVEL_INCLUDE=/nonexistent -P " + FVS_SOURCE_DIR + "/cmake/check_ros_free_layer.cmake");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("none includes a ROS header"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace fuzzy_visual_servo
