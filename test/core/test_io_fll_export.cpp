#include <gtest/gtest.h>

#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/io/fll_export.h"

namespace fuzzy_visual_servo
{
namespace io
{
namespace
{
constexpr double EPS = 1e-9;

class FllExportTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    default_macheps = fl::fuzzylite::macheps();
    std::mt19937 rng(1994);
    std::uniform_real_distribution<double> start(-1.0, 1.0);
    std::uniform_real_distribution<double> gap(0.002, 0.4);
    std::uniform_real_distribution<double> value(-3.0, 3.0);
    for (int n : { 2, 3, 11, 11, 25 })
    {
      std::vector<double> centres{ start(rng) };
      std::vector<double> values{ value(rng) };
      while (static_cast<int>(centres.size()) < n)
      {
        centres.push_back(centres.back() + gap(rng));
        values.push_back(value(rng));
      }
      Provenance provenance;
      provenance.tool = "test_io_fll_export";
      provenance.scenario = "random table, " + std::to_string(n) + " rules # not a comment";
      provenance.date = "2000-01-01";
      tables.push_back(RuleTable{ "table_" + std::to_string(n), { "F3", "px^2" }, { "delta_x3", "m" },
                                  fuzzy::TakagiSugenoTable(centres, values), provenance });

      std::vector<double> x;
      const double span = centres.back() - centres.front();
      std::uniform_real_distribution<double> around(centres.front() - span, centres.back() + span);
      for (int i = 0; i < 1200; ++i)
        x.push_back(around(rng));
      x.insert(x.end(), centres.begin(), centres.end());
      x.push_back(centres.front() - 1e6);
      x.push_back(centres.back() + 1e6);
      inputs.push_back(x);
    }
  }

  void TearDown() override { fl::fuzzylite::setMachEps(default_macheps); }

  static std::unique_ptr<fl::Engine> import(const RuleTable& table)
  {
    std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(formatRuleTableFll(table)));
    std::string status;
    EXPECT_TRUE(engine->isReady(&status)) << status;
    return engine;
  }

  static double infer(fl::Engine* engine, double x)
  {
    engine->getInputVariable(0)->setValue(x);
    engine->process();
    return engine->getOutputVariable(0)->getValue();
  }

  double default_macheps = 0.0;
  std::vector<RuleTable> tables;
  std::vector<std::vector<double>> inputs;
};

TEST_F(FllExportTest, FuzzyliteInfersTheSameOutputsInsideAndOutsideTheRange)
{
  // fuzzylite takes inputs within macheps of a peak as on it; exact comparison is our inference.
  fl::fuzzylite::setMachEps(0.0);
  for (std::size_t k = 0; k < tables.size(); ++k)
  {
    const std::unique_ptr<fl::Engine> engine = import(tables[k]);
    int outside = 0;
    for (double x : inputs[k])
    {
      EXPECT_NEAR(infer(engine.get(), x), tables[k].table.evaluate(x), EPS) << "x = " << x;
      outside += x < tables[k].table.centres().front() || x > tables[k].table.centres().back();
    }
    EXPECT_GT(outside, 100);
  }
}

TEST_F(FllExportTest, ShouldersStayFlatWithoutLockRange)
{
  fl::fuzzylite::setMachEps(0.0);
  for (std::size_t k = 0; k < tables.size(); ++k)
  {
    const std::unique_ptr<fl::Engine> engine = import(tables[k]);
    engine->getInputVariable(0)->setLockValueInRange(false);
    for (double x : inputs[k])
      EXPECT_NEAR(infer(engine.get(), x), tables[k].table.evaluate(x), EPS) << "x = " << x;
  }
}

TEST_F(FllExportTest, NumbersReachFuzzyliteAtFullPrecision)
{
  for (const RuleTable& table : tables)
  {
    const std::unique_ptr<fl::Engine> engine = import(table);
    const fl::InputVariable* input = engine->getInputVariable(table.input.name);
    const fl::OutputVariable* output = engine->getOutputVariable(table.output.name);
    ASSERT_EQ(input->numberOfTerms(), table.table.size());
    ASSERT_EQ(output->numberOfTerms(), table.table.size());
    EXPECT_TRUE(input->isLockValueInRange());
    EXPECT_EQ(input->getMinimum(), table.table.centres().front());
    EXPECT_EQ(input->getMaximum(), table.table.centres().back());
    for (std::size_t i = 0; i < table.table.size(); ++i)
    {
      const auto* triangle = dynamic_cast<const fl::Triangle*>(input->getTerm(i));
      const auto* constant = dynamic_cast<const fl::Constant*>(output->getTerm(i));
      ASSERT_NE(triangle, nullptr);
      ASSERT_NE(constant, nullptr);
      EXPECT_EQ(triangle->getVertexB(), table.table.centres()[i]);
      EXPECT_EQ(constant->getValue(), table.table.output(i));
    }
    EXPECT_EQ(engine->getRuleBlock(0)->numberOfRules(), table.table.size());
  }
}

TEST_F(FllExportTest, DefaultMachEpsMovesOutputsOnlyNearPeaksAndWithinItsBound)
{
  fl::fuzzylite::setMachEps(default_macheps);
  for (std::size_t k = 0; k < tables.size(); ++k)
  {
    const std::vector<double>& c = tables[k].table.centres();
    const std::vector<double>& b = tables[k].table.outputs();
    double min_gap = c[1] - c[0];
    double max_step = 0.0;
    for (std::size_t i = 1; i < c.size(); ++i)
    {
      min_gap = std::min(min_gap, c[i] - c[i - 1]);
      max_step = std::max(max_step, std::abs(b[i] - b[i - 1]));
    }
    const std::unique_ptr<fl::Engine> engine = import(tables[k]);
    for (double x : inputs[k])
      EXPECT_NEAR(infer(engine.get(), x), tables[k].table.evaluate(x), default_macheps / min_gap * max_step + EPS);
  }
}

TEST_F(FllExportTest, InvalidTableIsNotExported)
{
  RuleTable invalid = tables.front();
  invalid.input.name = "then";
  EXPECT_THROW(formatRuleTableFll(invalid), std::invalid_argument);
}

}  // namespace
}  // namespace io
}  // namespace fuzzy_visual_servo

// Debian's libfuzzylite.so exports the main() of the fuzzylite console tool, which the linker
// would otherwise pick over gtest_main's; a main() in this object file always wins.
int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
