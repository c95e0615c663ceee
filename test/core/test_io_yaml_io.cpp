#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "../support/temp_dir_test.h"

namespace fuzzy_visual_servo
{
namespace io
{
namespace
{
namespace fs = std::filesystem;
using test_support::bitsOf;

constexpr double EPS = 0.0;  // formatted doubles must parse back bit for bit

class YamlIoTest : public test_support::TempDirTest
{
protected:
  YamlIoTest() : TempDirTest("fvs_yaml_io") {}

  void SetUp() override
  {
    TempDirTest::SetUp();
    if (HasFatalFailure())
      return;

    std::mt19937_64 rng(11);
    while (doubles.size() < 5000)
    {
      const std::uint64_t bits = rng();
      double value = 0.0;
      std::memcpy(&value, &bits, sizeof value);
      if (std::isfinite(value))
        doubles.push_back(value);
    }
    std::uniform_real_distribution<double> ordinary(-10.0, 10.0);
    for (int i = 0; i < 2000; ++i)
      doubles.push_back(ordinary(rng));
    for (double special : { 0.0, -0.0, 0.1, 1.0 / 3.0, 1e300, -1e-300, std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::lowest(), std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::denorm_min(), 123456789.0, 1e22, 1e23 })
      doubles.push_back(special);
  }

  static void writePlain(const std::string& file, const std::string& text)
  {
    std::ofstream out(file, std::ios::binary);
    out << text;
  }

  static std::string fieldOfError(const std::string& text)
  {
    try
    {
      YamlField::parse(text, "probe.yaml");
    }
    catch (const FileFormatError& e)
    {
      EXPECT_EQ(e.file(), "probe.yaml");
      return e.field();
    }
    ADD_FAILURE() << "parsed without error:\n" << text;
    return "";
  }

  std::vector<double> doubles;
};

TEST_F(YamlIoTest, FormattedDoublesParseBackBitForBit)
{
  for (double value : doubles)
  {
    const std::string text = formatDouble(value);
    const double via_yaml = YAML::Load(text).as<double>();
    const double via_strtod = std::strtod(text.c_str(), nullptr);
    EXPECT_EQ(bitsOf(via_yaml), bitsOf(value)) << text;
    EXPECT_EQ(bitsOf(via_strtod), bitsOf(value)) << text;
    EXPECT_LE(std::abs(via_yaml - value), EPS);
  }
}

TEST_F(YamlIoTest, FormattedDoublesAlwaysLookLikeFloats)
{
  for (double value : doubles)
    EXPECT_NE(formatDouble(value).find('.'), std::string::npos) << formatDouble(value);
  EXPECT_EQ(formatDouble(2.0), "2.0");
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(1e-7), "1.0e-07");
  EXPECT_EQ(formatDouble(-0.0), "-0.0");
}

TEST_F(YamlIoTest, FormatDoubleRejectsNonFiniteValues)
{
  EXPECT_THROW(formatDouble(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(formatDouble(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST_F(YamlIoTest, ReadErrorsNameFileAndFieldPath)
{
  const YamlField root = YamlField::parse("a:\n  b: [1.0, x, .nan]\n  n: 1.5\n  s: [1]\n", "doc.yaml");
  try
  {
    root.child("a").child("b").asDoubles();
    ADD_FAILURE() << "read a non-number";
  }
  catch (const FileFormatError& e)
  {
    EXPECT_EQ(e.file(), "doc.yaml");
    EXPECT_EQ(e.field(), "a.b[1]");
    EXPECT_EQ(std::string(e.what()), "doc.yaml: a.b[1]: not a number");
  }
  try
  {
    root.child("a").child("b").element(2).asDouble();
    ADD_FAILURE() << "read a NaN";
  }
  catch (const FileFormatError& e)
  {
    EXPECT_EQ(std::string(e.what()), "doc.yaml: a.b[2]: not a finite number");
  }
  try
  {
    root.child("a").child("missing");
    ADD_FAILURE() << "read a missing field";
  }
  catch (const FileFormatError& e)
  {
    EXPECT_EQ(std::string(e.what()), "doc.yaml: a.missing: missing field");
  }
  EXPECT_THROW(root.child("a").child("n").asInt(), FileFormatError);
  EXPECT_THROW(root.child("a").child("s").asString(), FileFormatError);
  EXPECT_THROW(root.child("a").child("n").sequenceSize(), FileFormatError);
  EXPECT_THROW(root.child("a").child("s").element(1), FileFormatError);
}

TEST_F(YamlIoTest, StringsMustBeValidUtf8SoThatTheyWriteBackUnchanged)
{
  // Well-formed UTF-8 of one to four bytes reads as it is.
  const std::string text = "px\xC2\xB2 \xC2\xB5m \xE2\x86\x92 \xF0\x9F\x98\x80";  // px² µm → 😀
  EXPECT_EQ(YamlField::parse("unit: \"" + text + "\"\n", "ok.yaml").child("unit").asString(), text);
  // A stray continuation byte, a truncated sequence, an overlong form, a surrogate, beyond
  // U+10FFFF: the writer would replace each, so reading refuses it, naming the field.
  for (const std::string& bad : { std::string("a\x80" "b"), std::string("a\xC3"), std::string("\xC0\xAF"),
                                  std::string("\xED\xA0\x80"), std::string("\xF4\x90\x80\x80") })
  {
    try
    {
      YamlField::parse("provenance:\n  tool: \"" + bad + "\"\n", "bad.yaml").child("provenance").asScalarMap();
      ADD_FAILURE() << "accepted " << bad.size() << " bytes of invalid UTF-8";
    }
    catch (const FileFormatError& e)
    {
      EXPECT_EQ(e.field(), "provenance.tool");
      EXPECT_NE(std::string(e.what()).find("not valid UTF-8"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(YamlField::parse("m:\n  \"k\xFF\": v\n", "key.yaml").child("m").asScalarMap(), FileFormatError);
}

TEST_F(YamlIoTest, UnknownAndRepeatedKeysAreRejected)
{
  const YamlField typo = YamlField::parse("top:\n  centers: [1.0]\n", "t.yaml");
  try
  {
    typo.child("top").allowOnlyKeys({ "centres" });
    ADD_FAILURE() << "accepted an unknown key";
  }
  catch (const FileFormatError& e)
  {
    EXPECT_EQ(e.field(), "top.centers");
  }
  const YamlField repeated = YamlField::parse("a: 1\nb: 2\na: 3\n", "r.yaml");
  try
  {
    repeated.allowOnlyKeys({ "a", "b" });
    ADD_FAILURE() << "accepted a repeated key";
  }
  catch (const FileFormatError& e)
  {
    EXPECT_EQ(e.field(), "a");
  }
  EXPECT_THROW(YamlField::parse("p: {x: 1, x: 2}\n", "m.yaml").child("p").asScalarMap(), FileFormatError);
}

TEST_F(YamlIoTest, SyntaxErrorsNameTheEnclosingField)
{
  EXPECT_EQ(fieldOfError("a: 1\nout:\n  name: y\n  values: [1.0, 2.0\n").substr(0, 10), "out.values");
  EXPECT_EQ(fieldOfError("a: 1\nb: [1.0,\n  2.0, ]]\n").substr(0, 1), "b");
  EXPECT_EQ(fieldOfError(""), "(document)");
  EXPECT_EQ(fieldOfError("just a scalar\n"), "(document)");
}

TEST_F(YamlIoTest, SchemaVersionMustBeTheSupportedOne)
{
  EXPECT_EQ(checkSchemaVersion(YamlField::parse("schema_version: 1\n", "v.yaml"), 1), 1);
  for (const char* text : { "schema_version: 2\n", "schema_version: 1.5\n", "schema_version: one\n", "x: 1\n" })
  {
    try
    {
      checkSchemaVersion(YamlField::parse(text, "v.yaml"), 1);
      ADD_FAILURE() << "accepted " << text;
    }
    catch (const FileFormatError& e)
    {
      EXPECT_EQ(e.field(), "schema_version") << text;
    }
  }
}

TEST_F(YamlIoTest, EmittedDoublesKeepFullPrecision)
{
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "v" << YAML::Value;
  emitDoubles(out, doubles);
  out << YAML::EndMap;
  const std::vector<double> back = YamlField::parse(emittedText(out), "e.yaml").child("v").asDoubles();
  ASSERT_EQ(back.size(), doubles.size());
  for (std::size_t i = 0; i < back.size(); ++i)
    EXPECT_EQ(bitsOf(back[i]), bitsOf(doubles[i]));
}

TEST_F(YamlIoTest, OnlyARegularFileOfBoundedSizeIsRead)
{
  // Issue 26: a FIFO with no writer blocked the reader (and the nodelet serving images) for
  // ever. A FIFO, a directory and a device are refused at once, saying which; so is a file over
  // the size bound, and a file of exactly the bound is read.
  const std::string fifo = path("table.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto refusal = [](const std::string& file, std::size_t max_bytes) {
    try
    {
      readTextFile(file, max_bytes);
    }
    catch (const std::runtime_error& e)
    {
      return std::string(e.what());
    }
    return std::string("read");
  };
  EXPECT_NE(refusal(fifo, kMaxTextFileBytes).find(fifo + ": not a regular file (a FIFO)"), std::string::npos);
  EXPECT_NE(refusal(directory, kMaxTextFileBytes).find("(a directory)"), std::string::npos);
  EXPECT_NE(refusal("/dev/zero", kMaxTextFileBytes).find("(a device)"), std::string::npos);
  const std::string file = path("sized.yaml");
  writePlain(file, std::string(100, 'x'));
  EXPECT_EQ(refusal(file, 100), "read");
  EXPECT_NE(refusal(file, 99).find("100 bytes, more than the 99 bytes"), std::string::npos);
  EXPECT_NE(refusal(path("missing.yaml"), 100).find("missing.yaml: cannot open"), std::string::npos);
}

TEST_F(YamlIoTest, AtomicWriteReplacesContentKeepsModeAndLeavesNoTemporary)
{
  const std::string file = path("data.yaml");
  writeFileAtomically(file, "first\n");
  EXPECT_EQ(readTextFile(file), "first\n");
  struct stat created;
  ASSERT_EQ(::stat(file.c_str(), &created), 0);
  EXPECT_EQ(created.st_mode & 0777, 0644u);

  ASSERT_EQ(::chmod(file.c_str(), 0640), 0);
  writeFileAtomically(file, "second\n");
  EXPECT_EQ(readTextFile(file), "second\n");
  struct stat replaced;
  ASSERT_EQ(::stat(file.c_str(), &replaced), 0);
  EXPECT_EQ(replaced.st_mode & 0777, 0640u);
  EXPECT_EQ(entries(), std::vector<std::string>{ "data.yaml" });
}

TEST_F(YamlIoTest, AtomicWriteOverADirectoryFailsAndLeavesItUntouched)
{
  const std::string target = path("occupied");
  fs::create_directory(target);
  writePlain((fs::path(target) / "inside").string(), "keep\n");
  EXPECT_THROW(writeFileAtomically(target, "new\n"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(readTextFile((fs::path(target) / "inside").string()), "keep\n");
  EXPECT_EQ(entries(), std::vector<std::string>{ "occupied" });
}

TEST_F(YamlIoTest, ASetOfFilesIsWrittenWholeOrNotAtAll)
{
  writePlain(path("yaw.yaml"), "old yaw\n");
  writePlain(path("range.yaml"), "old range\n");
  fs::create_directory(path("pitch.yaml"));  // refused: not a regular file
  // The last one refused: the first is not replaced either, and no temporary file stays.
  EXPECT_THROW(writeFilesAtomically({ { path("yaw.yaml"), "new yaw\n" }, { path("range.yaml"), "new range\n" },
                                      { path("pitch.yaml"), "new pitch\n" } }),
               std::runtime_error);
  EXPECT_EQ(readTextFile(path("yaw.yaml")), "old yaw\n");
  EXPECT_EQ(readTextFile(path("range.yaml")), "old range\n");
  EXPECT_EQ(entries(), (std::vector<std::string>{ "pitch.yaml", "range.yaml", "yaw.yaml" }));
  fs::remove(path("pitch.yaml"));
  writeFilesAtomically({ { path("yaw.yaml"), "new yaw\n" }, { path("pitch.yaml"), "new pitch\n" } });
  EXPECT_EQ(readTextFile(path("yaw.yaml")), "new yaw\n");
  EXPECT_EQ(readTextFile(path("pitch.yaml")), "new pitch\n");
  EXPECT_EQ(entries(), (std::vector<std::string>{ "pitch.yaml", "range.yaml", "yaw.yaml" }));
}

TEST_F(YamlIoTest, AtomicWriteIntoAMissingDirectoryFailsNamingTheFile)
{
  const std::string file = path("no/such/dir/data.yaml");
  try
  {
    writeFileAtomically(file, "x\n");
    ADD_FAILURE() << "wrote into a missing directory";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(YamlIoTest, AtomicWriteIntoAReadOnlyDirectoryKeepsTheExistingFile)
{
  if (::geteuid() == 0)
    GTEST_SKIP() << "root ignores directory permissions";
  const std::string file = path("data.yaml");
  writePlain(file, "old\n");
  fs::permissions(directory, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  EXPECT_THROW(writeFileAtomically(file, "new\n"), std::runtime_error);
  fs::permissions(directory, fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(readTextFile(file), "old\n");
  EXPECT_EQ(entries(), std::vector<std::string>{ "data.yaml" });
}

TEST_F(YamlIoTest, ReadingAMissingFileNamesIt)
{
  const std::string file = path("absent.yaml");
  try
  {
    YamlField::loadFile(file);
    ADD_FAILURE() << "read a missing file";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace io
}  // namespace fuzzy_visual_servo
