#ifndef FUZZY_VISUAL_SERVO_TEST_TEMP_DIR_TEST_H
#define FUZZY_VISUAL_SERVO_TEST_TEMP_DIR_TEST_H

#include <gtest/gtest.h>

#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace fuzzy_visual_servo
{
namespace test_support
{
/// The bits of a double: round trips through files must give them back exactly.
inline std::uint64_t bitsOf(double value)
{
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

/// A fixture with a fresh temporary directory per test, removed afterwards (with any permission
/// a test took away given back first), for the tests of the file readers and writers.
class TempDirTest : public ::testing::Test
{
protected:
  /// prefix names the directory, e.g. "fvs_yaml_io" gives <TempDir>/fvs_yaml_io_XXXXXX.
  explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}

  /// A derived SetUp calls this first and returns when it failed (HasFatalFailure()).
  void SetUp() override
  {
    std::string pattern = ::testing::TempDir() + prefix_ + "_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << pattern;
    directory = pattern;
  }

  void TearDown() override
  {
    if (directory.empty())
      return;
    namespace fs = std::filesystem;
    fs::permissions(directory, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(directory);
  }

  /// The path of name in the directory.
  std::string path(const std::string& name) const { return (std::filesystem::path(directory) / name).string(); }

  /// Writes text (bytes as they are) to name in the directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const
  {
    const std::string file = path(name);
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

  /// The names in the directory, sorted: what a write left behind.
  std::vector<std::string> entries() const
  {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  std::string directory;

private:
  std::string prefix_;
};

}  // namespace test_support
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TEST_TEMP_DIR_TEST_H
