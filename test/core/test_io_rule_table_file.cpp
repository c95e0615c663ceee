#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/io/rule_table_file.h"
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

constexpr double EPS = 0.0;  // a round trip must not move any double

// Pieces of a rule-table document; each bad-file test breaks one of them.
struct DocumentParts
{
  std::string version = "1";
  std::string centres = "[-0.5, -0.25, 0.0, 0.25, 0.5]";
  std::string values = "[-0.7, -0.3, 0.0, 0.3, 0.7]";
  bool with_output_unit = true;
  std::string input_extra;
};

std::string documentText(const DocumentParts& parts)
{
  std::string text = "schema_version: " + parts.version + "\n" +
                     "name: yaw_from_f4\n"
                     "provenance:\n"
                     "  tool: test\n"
                     "  parameters: {beta_max: 0.5}\n"
                     "  scenario: fixture\n"
                     "  date: 2000-01-01\n"
                     "input:\n"
                     "  name: F4\n"
                     "  unit: px\n"
                     "  centres: " +
                     parts.centres + "\n" + parts.input_extra +
                     "output:\n"
                     "  name: beta\n";
  if (parts.with_output_unit)
    text += "  unit: rad\n";
  return text + "  values: " + parts.values + "\n";
}

class RuleTableFileTest : public test_support::TempDirTest
{
protected:
  RuleTableFileTest() : TempDirTest("fvs_rule_table") {}

  void SetUp() override
  {
    TempDirTest::SetUp();
    if (HasFatalFailure())
      return;

    std::mt19937 rng(18);
    std::uniform_real_distribution<double> gap(1e-3, 0.3);
    std::uniform_real_distribution<double> value(-2.0, 2.0);
    std::vector<double> centres{ -1.0 / 3.0 };
    std::vector<double> values{ value(rng) };
    for (int i = 1; i < 11; ++i)
    {
      centres.push_back(centres.back() + gap(rng));
      values.push_back(value(rng));
    }
    Provenance provenance;
    provenance.tool = "make_rule_tables 1.0";
    provenance.setParameter("beta_max", 0.52359877559829882);
    provenance.setParameter("beta_step", 0.1 * 0.3);
    provenance.parameters["camera"] = "synthetic: 640x480";
    provenance.parameters["note"] = "  padded, \"quoted\" #hash\nsecond line";
    provenance.parameters["looks_like_null"] = "null";
    provenance.parameters["looks_like_number"] = "123";
    provenance.parameters["empty"] = "";
    provenance.scenario = "object rotated about its X axis, camera 0.3 m in front — ±30°";
    provenance.date = "2000-05-01T12:00:00Z";
    table = std::make_unique<RuleTable>(RuleTable{ "yaw_from_f4", { "F4", "px" }, { "beta", "rad" },
                                                   fuzzy::TakagiSugenoTable(centres, values), provenance });
  }

  // Loads a bad file into a variable that already holds a table, as a node reloading its
  // tables does, and checks the error and that the variable kept its table.
  void expectRejected(const std::string& text, const std::string& field)
  {
    const std::string file = write("bad.yaml", text);
    RuleTable current = *table;
    try
    {
      current = loadRuleTable(file);
      ADD_FAILURE() << "accepted a bad file, expected an error naming " << field << ":\n" << text;
    }
    catch (const FileFormatError& e)
    {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.field().substr(0, field.size()), field) << e.what();
      const std::string message = e.what();
      EXPECT_EQ(message.find(file + ": " + field), 0u) << message;
    }
    EXPECT_EQ(current, *table);
  }

  std::unique_ptr<RuleTable> table;
};

TEST_F(RuleTableFileTest, SavedTableLoadsBackBitForBit)
{
  const std::string file = path("yaw.yaml");
  saveRuleTable(*table, file);
  const RuleTable loaded = loadRuleTable(file);
  EXPECT_EQ(loaded, *table);
  for (std::size_t i = 0; i < table->table.size(); ++i)
  {
    EXPECT_EQ(bitsOf(loaded.table.centres()[i]), bitsOf(table->table.centres()[i]));
    EXPECT_EQ(bitsOf(loaded.table.output(i)), bitsOf(table->table.output(i)));
    EXPECT_LE(std::abs(loaded.table.output(i) - table->table.output(i)), EPS);
  }
  EXPECT_EQ(loaded.provenance.parameters, table->provenance.parameters);
}

TEST_F(RuleTableFileTest, TextWithControlCharactersLoadsBackUnchanged)
{
  // Found by fuzz_rule_table: a tool name ending in carriage returns was written as a plain
  // scalar, raw, and read back as "fuzz/seed". Every text field, with every kind of control
  // character, a carriage return also before the next line.
  RuleTable odd = *table;
  odd.provenance.tool = "fuzz/seed\r\r\r";
  odd.provenance.scenario = "a\tb\x7f\x01";
  odd.provenance.date = "\r";
  odd.provenance.parameters["ends\r"] = "x\r\n";
  odd.provenance.parameters["nul"] = std::string("a\0b", 3);
  odd.input.unit = "px\r";
  odd.output.unit = "\x1b[0m";
  const std::string file = path("odd.yaml");
  saveRuleTable(odd, file);
  EXPECT_EQ(loadRuleTable(file), odd);
}

TEST_F(RuleTableFileTest, SameTableGivesByteIdenticalFiles)
{
  saveRuleTable(*table, path("a.yaml"));
  const RuleTable copy = loadRuleTable(path("a.yaml"));
  saveRuleTable(copy, path("b.yaml"));
  saveRuleTable(*table, path("c.yaml"));
  const std::string a = readTextFile(path("a.yaml"));
  EXPECT_EQ(a, readTextFile(path("b.yaml")));
  EXPECT_EQ(a, readTextFile(path("c.yaml")));
  EXPECT_EQ(a, formatRuleTable(*table));
}

TEST_F(RuleTableFileTest, HandWrittenDocumentLoads)
{
  const RuleTable loaded = loadRuleTable(write("good.yaml", documentText(DocumentParts())));
  EXPECT_EQ(loaded.name, "yaw_from_f4");
  EXPECT_EQ(loaded.input, (VariableDescription{ "F4", "px" }));
  EXPECT_EQ(loaded.output, (VariableDescription{ "beta", "rad" }));
  EXPECT_EQ(loaded.table.centres(), (std::vector<double>{ -0.5, -0.25, 0.0, 0.25, 0.5 }));
  EXPECT_EQ(loaded.table.outputs(), (std::vector<double>{ -0.7, -0.3, 0.0, 0.3, 0.7 }));
  EXPECT_EQ(loaded.provenance.parameters.at("beta_max"), "0.5");
  EXPECT_EQ(loaded.provenance.date, "2000-01-01");
}

TEST_F(RuleTableFileTest, TruncatedFileIsRejected)
{
  const std::string text = documentText(DocumentParts());
  expectRejected(text.substr(0, text.size() - 5), "output.values");
  expectRejected(text.substr(0, text.find("output:")), "output");
}

TEST_F(RuleTableFileTest, SavedFileCutAnywhereIsRejected)
{
  const std::string text = formatRuleTable(*table);
  ASSERT_EQ(text.substr(text.size() - 2), "]\n");
  // Dropping only the final line break loses nothing; every shorter cut must be detected.
  for (std::size_t length = 0; length + 1 < text.size(); ++length)
  {
    try
    {
      parseRuleTable(text.substr(0, length), "cut.yaml");
      ADD_FAILURE() << "accepted the file cut to " << length << " of " << text.size() << " bytes";
    }
    catch (const FileFormatError& e)
    {
      EXPECT_EQ(e.file(), "cut.yaml");
      EXPECT_FALSE(e.field().empty());
    }
  }
}

TEST_F(RuleTableFileTest, GarbledFileIsRejected)
{
  DocumentParts parts;
  parts.centres = "[-0.5, -0.25, 0.0, 0.25, 0.5";
  expectRejected(documentText(parts), "input.centres");
  expectRejected("schema_version: 1\nname: [unclosed\n", "name");
  expectRejected("\x01\x02 binary junk: : :\n", "");
}

TEST_F(RuleTableFileTest, NonFiniteNumberIsRejectedNamingTheElement)
{
  DocumentParts parts;
  parts.values = "[-0.7, -0.3, 0.0, .nan, 0.7]";
  expectRejected(documentText(parts), "output.values[3]");
  parts = DocumentParts();
  parts.centres = "[-0.5, -0.25, -.inf, 0.25, 0.5]";
  expectRejected(documentText(parts), "input.centres[2]");
  parts = DocumentParts();
  parts.values = "[-0.7, -0.3, zero, 0.3, 0.7]";
  expectRejected(documentText(parts), "output.values[2]");
  parts = DocumentParts();
  parts.values = "[-0.7, -0.3, 1e999, 0.3, 0.7]";
  expectRejected(documentText(parts), "output.values[2]");
}

TEST_F(RuleTableFileTest, UnsortedCentresAreRejectedNamingTheElement)
{
  DocumentParts parts;
  parts.centres = "[-0.5, -0.25, 0.25, 0.0, 0.5]";
  expectRejected(documentText(parts), "input.centres[3]");
  parts.centres = "[-0.5, -0.25, -0.25, 0.0, 0.5]";
  expectRejected(documentText(parts), "input.centres[2]");
}

TEST_F(RuleTableFileTest, CentresWhoseDistanceOverflowsAreRejected)
{
  DocumentParts parts;
  parts.centres = "[-1.7e308, 1.0e308, 1.2e308, 1.5e308, 1.7e308]";
  expectRejected(documentText(parts), "input.centres");
}

TEST_F(RuleTableFileTest, LengthMismatchIsRejected)
{
  DocumentParts parts;
  parts.values = "[-0.7, -0.3, 0.0, 0.3]";
  expectRejected(documentText(parts), "output.values");
  parts.values = "[-0.7, -0.3, 0.0, 0.3, 0.7, 0.9]";
  expectRejected(documentText(parts), "output.values");
}

TEST_F(RuleTableFileTest, FewerThanTwoRulesAreRejected)
{
  DocumentParts parts;
  parts.centres = "[0.0]";
  parts.values = "[0.0]";
  expectRejected(documentText(parts), "input.centres");
}

TEST_F(RuleTableFileTest, UnknownSchemaVersionIsRejected)
{
  DocumentParts parts;
  parts.version = "2";
  expectRejected(documentText(parts), "schema_version");
  parts.version = "one";
  expectRejected(documentText(parts), "schema_version");
}

TEST_F(RuleTableFileTest, MissingFieldIsRejected)
{
  DocumentParts parts;
  parts.with_output_unit = false;
  expectRejected(documentText(parts), "output.unit");
  const std::string text = documentText(DocumentParts());
  const std::size_t version_end = text.find('\n') + 1;
  expectRejected(text.substr(version_end), "schema_version");
  expectRejected("", "(document)");
}

TEST_F(RuleTableFileTest, UnknownFieldIsRejected)
{
  DocumentParts parts;
  parts.input_extra = "  centers: [0.0, 1.0]\n";
  expectRejected(documentText(parts), "input.centers");
}

TEST_F(RuleTableFileTest, NamesThatAreNotIdentifiersAreRejected)
{
  std::string text = documentText(DocumentParts());
  text.replace(text.find("name: F4"), 8, "name: F 4");
  expectRejected(text, "input.name");
  text = documentText(DocumentParts());
  text.replace(text.find("name: beta"), 10, "name: F4");
  expectRejected(text, "output.name");
  text = documentText(DocumentParts());
  text.replace(text.find("name: beta"), 10, "name: very");
  expectRejected(text, "output.name");
}

TEST_F(RuleTableFileTest, MissingFileIsReportedByName)
{
  const std::string file = path("absent.yaml");
  try
  {
    loadRuleTable(file);
    ADD_FAILURE() << "loaded a missing file";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST_F(RuleTableFileTest, InvalidTableIsRefusedBeforeTheExistingFileIsTouched)
{
  const std::string file = path("yaw.yaml");
  saveRuleTable(*table, file);
  const std::string before = readTextFile(file);
  RuleTable invalid = *table;
  invalid.output.name = "beta angle";
  EXPECT_THROW(saveRuleTable(invalid, file), std::invalid_argument);
  invalid = *table;
  invalid.name.clear();
  EXPECT_THROW(saveRuleTable(invalid, file), std::invalid_argument);
  EXPECT_EQ(readTextFile(file), before);
  EXPECT_EQ(entries(), std::vector<std::string>{ "yaw.yaml" });
}

TEST_F(RuleTableFileTest, FailedSaveLeavesTheTargetAndNoTemporaryFile)
{
  const std::string occupied = path("occupied.yaml");
  fs::create_directory(occupied);
  EXPECT_THROW(saveRuleTable(*table, occupied), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(occupied));
  EXPECT_THROW(saveRuleTable(*table, path("missing/yaw.yaml")), std::runtime_error);
  EXPECT_EQ(entries(), std::vector<std::string>{ "occupied.yaml" });
}

TEST_F(RuleTableFileTest, SaveIntoReadOnlyDirectoryKeepsTheExistingFile)
{
  if (::geteuid() == 0)
    GTEST_SKIP() << "root ignores directory permissions";
  const std::string file = path("yaw.yaml");
  saveRuleTable(*table, file);
  const std::string before = readTextFile(file);
  RuleTable changed = *table;
  changed.table.setOutput(0, changed.table.output(0) + 1.0);
  fs::permissions(directory, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  EXPECT_THROW(saveRuleTable(changed, file), std::runtime_error);
  fs::permissions(directory, fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(readTextFile(file), before);
  EXPECT_EQ(entries(), std::vector<std::string>{ "yaw.yaml" });
}

}  // namespace
}  // namespace io
}  // namespace fuzzy_visual_servo
