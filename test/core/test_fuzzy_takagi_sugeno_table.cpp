#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "fuzzy_visual_servo/fuzzy/takagi_sugeno_table.h"

namespace fuzzy_visual_servo
{
namespace fuzzy
{
namespace
{
constexpr double EPS = 1e-12;

class TakagiSugenoTableTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::mt19937 rng(2000);
    std::uniform_int_distribution<int> size(2, 15);
    std::uniform_real_distribution<double> start(-2.0, 2.0);
    std::uniform_real_distribution<double> gap(0.005, 1.0);
    std::uniform_real_distribution<double> value(-5.0, 5.0);
    std::uniform_real_distribution<double> step(0.0, 2.0);
    std::bernoulli_distribution flat(0.25);
    for (int k = 0; k < 30; ++k)
    {
      const int n = size(rng);
      std::vector<double> centres{ start(rng) };
      while (static_cast<int>(centres.size()) < n)
        centres.push_back(centres.back() + gap(rng));
      std::vector<double> free_outputs;
      std::vector<double> increasing{ value(rng) };
      for (int i = 0; i < n; ++i)
        free_outputs.push_back(value(rng));
      while (static_cast<int>(increasing.size()) < n)
        // Equal neighbours included: monotone need not be strict.
        increasing.push_back(increasing.back() + (flat(rng) ? 0.0 : step(rng)));
      std::vector<double> decreasing(increasing.rbegin(), increasing.rend());
      for (double& b : decreasing)
        b = -b + 0.3;
      tables.emplace_back(centres, free_outputs);
      monotone_tables.emplace_back(centres, increasing);
      monotone_tables.emplace_back(centres, decreasing);

      std::vector<double> inputs;
      const double span = centres.back() - centres.front();
      std::uniform_real_distribution<double> around(centres.front() - 0.5 * span, centres.back() + 0.5 * span);
      for (int i = 0; i < 300; ++i)
        inputs.push_back(around(rng));
      table_inputs.push_back(inputs);
    }
  }

  std::vector<TakagiSugenoTable> tables;
  std::vector<TakagiSugenoTable> monotone_tables;
  std::vector<std::vector<double>> table_inputs;
};

TEST_F(TakagiSugenoTableTest, OutputIsExactlyTheRuleOutputAtEachCentre)
{
  for (const TakagiSugenoTable& table : tables)
    for (std::size_t i = 0; i < table.size(); ++i)
      EXPECT_EQ(table.evaluate(table.centres()[i]), table.output(i)) << "rule " << i;
}

TEST_F(TakagiSugenoTableTest, OutputIsTheNearestEndOutputOutsideTheRange)
{
  for (const TakagiSugenoTable& table : tables)
  {
    const double lo = table.centres().front();
    const double hi = table.centres().back();
    const double span = hi - lo;
    for (double x : { lo - 1e-12, lo - span, lo - 1e6, -std::numeric_limits<double>::infinity() })
      EXPECT_EQ(table.evaluate(x), table.outputs().front()) << "x = " << x;
    for (double x : { hi + 1e-12, hi + span, hi + 1e6, std::numeric_limits<double>::infinity() })
      EXPECT_EQ(table.evaluate(x), table.outputs().back()) << "x = " << x;
  }
}

TEST_F(TakagiSugenoTableTest, OutputIsTheMembershipWeightedSumOfRuleOutputs)
{
  for (std::size_t k = 0; k < tables.size(); ++k)
    for (double x : table_inputs[k])
    {
      const std::vector<double> phi = tables[k].memberships(x);
      double weighted = 0.0;
      double weights = 0.0;
      for (std::size_t i = 0; i < phi.size(); ++i)
      {
        weighted += phi[i] * tables[k].output(i);
        weights += phi[i];
      }
      EXPECT_NEAR(tables[k].evaluate(x), weighted / weights, EPS * 10.0) << "x = " << x;
    }
}

TEST_F(TakagiSugenoTableTest, MembershipsAreTheGradientWithRespectToRuleOutputs)
{
  const double h = 0.125;
  for (std::size_t k = 0; k < tables.size(); ++k)
    for (std::size_t i = 0; i < tables[k].size(); ++i)
    {
      TakagiSugenoTable nudged = tables[k];
      nudged.setOutput(i, tables[k].output(i) + h);
      for (double x : table_inputs[k])
        EXPECT_NEAR((nudged.evaluate(x) - tables[k].evaluate(x)) / h, tables[k].memberships(x)[i], 1e-9)
            << "rule " << i << ", x = " << x;
    }
}

TEST_F(TakagiSugenoTableTest, MonotoneOutputsGiveMonotoneEvaluationWithoutRounding)
{
  for (const TakagiSugenoTable& table : monotone_tables)
  {
    const bool increasing = table.outputs().back() >= table.outputs().front();
    const double lo = table.centres().front();
    const double hi = table.centres().back();
    const double span = hi - lo;
    std::vector<double> inputs;
    const int steps = 20000;
    for (int s = 0; s <= steps; ++s)
      inputs.push_back(lo - 0.1 * span + 1.2 * span * s / steps);
    // The neighbourhood of each centre, where rounding could break monotonicity.
    for (double c : table.centres())
    {
      double below = c;
      double above = c;
      for (int s = 0; s < 8; ++s)
      {
        below = std::nextafter(below, -std::numeric_limits<double>::infinity());
        above = std::nextafter(above, std::numeric_limits<double>::infinity());
        inputs.push_back(below);
        inputs.push_back(above);
      }
      inputs.push_back(c);
    }
    std::sort(inputs.begin(), inputs.end());
    for (std::size_t s = 1; s < inputs.size(); ++s)
    {
      const double previous = table.evaluate(inputs[s - 1]);
      const double current = table.evaluate(inputs[s]);
      if (increasing)
        ASSERT_GE(current, previous) << "between x = " << inputs[s - 1] << " and " << inputs[s];
      else
        ASSERT_LE(current, previous) << "between x = " << inputs[s - 1] << " and " << inputs[s];
    }
  }
}

TEST_F(TakagiSugenoTableTest, OutputStaysBetweenTheOutputsOfTheFiringRules)
{
  for (std::size_t k = 0; k < tables.size(); ++k)
    for (double x : table_inputs[k])
    {
      const std::array<Membership, 2> active = tables[k].activeMemberships(x);
      const double a = tables[k].output(active[0].index);
      const double b = tables[k].output(active[1].index);
      const double y = tables[k].evaluate(x);
      EXPECT_GE(y, std::min(a, b));
      EXPECT_LE(y, std::max(a, b));
    }
}

TEST_F(TakagiSugenoTableTest, NanInputGivesNanOutput)
{
  for (const TakagiSugenoTable& table : tables)
    EXPECT_TRUE(std::isnan(table.evaluate(std::numeric_limits<double>::quiet_NaN())));
}

TEST_F(TakagiSugenoTableTest, RejectedOutputUpdateLeavesTableUnchanged)
{
  TakagiSugenoTable table = tables.front();
  const TakagiSugenoTable before = table;
  EXPECT_THROW(table.setOutput(0, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(table.setOutput(table.size(), 1.0), std::out_of_range);
  std::vector<double> with_inf = table.outputs();
  with_inf.back() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(table.setOutputs(with_inf), std::invalid_argument);
  EXPECT_THROW(table.setOutputs(std::vector<double>(table.size() + 1, 0.0)), std::invalid_argument);
  EXPECT_EQ(table, before);
}

TEST(TakagiSugenoTableValidation, RejectsOutputCountDifferentFromCentreCount)
{
  EXPECT_THROW(TakagiSugenoTable({ 0.0, 1.0, 2.0 }, { 0.0, 1.0 }), std::invalid_argument);
  EXPECT_THROW(TakagiSugenoTable({ 0.0, 1.0 }, { 0.0, 1.0, 2.0 }), std::invalid_argument);
  try
  {
    TakagiSugenoTable({ 0.0, 1.0, 2.0 }, { 0.0, 1.0 });
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("outputs"), std::string::npos) << e.what();
  }
}

TEST(TakagiSugenoTableValidation, RejectsNonFiniteOutputsNamingTheRule)
{
  try
  {
    TakagiSugenoTable({ 0.0, 1.0, 2.0 }, { 0.0, std::nan(""), 1.0 });
    ADD_FAILURE() << "accepted a NaN output";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("outputs[1]"), std::string::npos) << e.what();
  }
}

TEST(TakagiSugenoTableValidation, RejectsInvalidCentres)
{
  EXPECT_THROW(TakagiSugenoTable({ 1.0 }, { 1.0 }), std::invalid_argument);
  EXPECT_THROW(TakagiSugenoTable({ 1.0, 0.0 }, { 1.0, 2.0 }), std::invalid_argument);
}

}  // namespace
}  // namespace fuzzy
}  // namespace fuzzy_visual_servo
