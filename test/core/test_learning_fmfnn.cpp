#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "fuzzy_visual_servo/learning/fmfnn.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
constexpr double EPS = 1e-12;  // [m], rounding of a blend of steps of about 1e-2 m

class FmfnnTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> jitter(-0.002, 0.002);
    // Three classes of one approach, each network a perturbed initial network so that they differ.
    for (double delta : { 400.0, 650.0, 823.0 })
    {
      Fmfnn network = Fmfnn::initial(f3_at_d, f3_at_t, 0.011 * delta / 823.0, FmfnnLayout{});
      for (std::size_t i = 0; i < network.size(); ++i)
        network.addToWeight(i, jitter(rng));
      keys.push_back(delta);
      networks.push_back(network);
    }
    std::uniform_real_distribution<double> area(0.9 * f3_at_d, 1.1 * f3_at_t);
    for (int i = 0; i < 200; ++i)
      areas.push_back(area(rng));
  }

  double f3_at_d = 11224.0;
  double f3_at_t = 14732.0;
  std::vector<double> keys;
  std::vector<Fmfnn> networks;
  std::vector<double> areas;
};

TEST_F(FmfnnTest, CentresSpanTheApproachAndGetDenserTowardTheSetPoint)
{
  const FmfnnLayout layout;
  const std::vector<double> centres = denseCentres(f3_at_d, f3_at_t, layout);
  ASSERT_EQ(centres.size(), layout.rule_count);
  EXPECT_DOUBLE_EQ(centres.front(), f3_at_d * (1.0 - layout.lower_margin));
  EXPECT_EQ(centres[centres.size() - 2], f3_at_t);
  EXPECT_DOUBLE_EQ(centres.back(), f3_at_t * (1.0 + layout.upper_margin));
  for (std::size_t j = 2; j + 1 < centres.size(); ++j)
  {
    const double gap = centres[j] - centres[j - 1];
    const double before = centres[j - 1] - centres[j - 2];
    EXPECT_NEAR(gap / before, layout.spacing_ratio, 1e-9) << "gap " << j;
  }
}

TEST_F(FmfnnTest, EvenSpacingAndFewRulesAreAccepted)
{
  FmfnnLayout layout;
  layout.spacing_ratio = 1.0;
  layout.rule_count = 3;
  const std::vector<double> centres = denseCentres(f3_at_d, f3_at_t, layout);
  ASSERT_EQ(centres.size(), 3u);
  EXPECT_EQ(centres[1], f3_at_t);
}

TEST_F(FmfnnTest, InitialNetworkFollowsEquationThreeFromLargeStepToSmall)
{
  FmfnnLayout layout;
  const double step_at_d = 0.0108;
  const double slope = 2.0;
  const Fmfnn network = Fmfnn::initial(f3_at_d, f3_at_t, step_at_d, layout, slope);
  EXPECT_EQ(network.slope(), slope);
  const double f = layout.set_point_step_fraction;
  for (std::size_t j = 0; j + 1 < network.size(); ++j)
  {
    const double to_go = std::min(1.0, (f3_at_t - network.centres()[j]) / (f3_at_t - f3_at_d));
    EXPECT_NEAR(network.step(network.centres()[j]), step_at_d * (f + (1.0 - f) * to_go), EPS) << "centre " << j;
  }
  EXPECT_NEAR(network.step(0.5 * f3_at_d), step_at_d, EPS);  // F3 Small -> Large
  EXPECT_NEAR(network.step(0.5 * (f3_at_d + f3_at_t)), step_at_d * (1.0 + layout.set_point_step_fraction) / 2.0,
              EPS);  // Medium -> Medium
  EXPECT_NEAR(network.step(f3_at_t), layout.set_point_step_fraction * step_at_d, EPS);  // Large -> Small
  EXPECT_LT(network.step(2.0 * f3_at_t), 0.0);  // backs off beyond the set point
  double previous = network.step(0.0);
  for (double f3 = 0.8 * f3_at_d; f3 < 1.2 * f3_at_t; f3 += 10.0)
  {
    EXPECT_LE(network.step(f3), previous) << "F3 " << f3;
    previous = network.step(f3);
  }
  layout.set_point_step_fraction = 0.0;
  EXPECT_EQ(Fmfnn::initial(f3_at_d, f3_at_t, step_at_d, layout).step(f3_at_t), 0.0);
}

TEST_F(FmfnnTest, StepIsSlopeTimesWeightedSumOfMemberships)
{
  const Fmfnn network(fuzzy::TakagiSugenoTable({ 1.0, 2.0, 4.0 }, { 0.01, 0.004, 0.0 }), 1.5);
  for (double f3 : { 0.0, 1.0, 1.25, 3.0, 4.0, 9.0 })
  {
    const std::vector<double> phi = network.table().memberships(f3);
    double sum = 0.0;
    for (std::size_t i = 0; i < phi.size(); ++i)
      sum += network.weights()[i] * phi[i];
    EXPECT_NEAR(network.step(f3), 1.5 * sum, EPS) << "F3 " << f3;
  }
  EXPECT_TRUE(std::isnan(network.step(std::nan(""))));
}

TEST_F(FmfnnTest, BlendEqualsTheClassNetworkAtItsKey)
{
  const FmfnnSet set(keys, networks);
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (double f3 : areas)
      ASSERT_EQ(set.step(f3, keys[i]), networks[i].step(f3)) << "class " << i << " F3 " << f3;
}

TEST_F(FmfnnTest, BlendWeightsSumToOneAndStayBetweenTheTwoNetworks)
{
  const FmfnnSet set(keys, networks);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> delta(keys.front(), keys.back());
  for (int n = 0; n < 500; ++n)
  {
    const double measured = delta(rng);
    const double f3 = areas[static_cast<std::size_t>(n) % areas.size()];
    const ClassBracket b = set.bracket(measured);
    ASSERT_EQ(b.upper, b.lower + 1);
    EXPECT_LE(keys[b.lower], measured);
    EXPECT_GE(keys[b.upper], measured);
    // The weights of Eq. (12) with |δF3^{i+1} − δF3^i| as denominator.
    const double w_lower = std::abs(keys[b.upper] - measured) / std::abs(keys[b.upper] - keys[b.lower]);
    const double w_upper = std::abs(keys[b.lower] - measured) / std::abs(keys[b.upper] - keys[b.lower]);
    EXPECT_NEAR(w_lower + w_upper, 1.0, 1e-15);
    EXPECT_NEAR(b.upper_weight, w_upper, 1e-15);
    const double g_lower = networks[b.lower].step(f3);
    const double g_upper = networks[b.upper].step(f3);
    EXPECT_NEAR(set.step(f3, measured), w_lower * g_lower + w_upper * g_upper, EPS);
    EXPECT_GE(set.step(f3, measured), std::min(g_lower, g_upper) - EPS);
    EXPECT_LE(set.step(f3, measured), std::max(g_lower, g_upper) + EPS);
  }
}

TEST_F(FmfnnTest, BlendIsContinuousInDeltaF3)
{
  // No jump anywhere, also across the keys: over a small δF3 increment the command changes at
  // most by the increment times the largest slope |G_{i+1} − G_i| / (δF3^{i+1} − δF3^i).
  const FmfnnSet set(keys, networks);
  const double increment = 1e-3;
  for (double f3 : { f3_at_d, 0.5 * (f3_at_d + f3_at_t), f3_at_t, 14000.0 })
  {
    double slope_bound = 0.0;
    for (std::size_t i = 1; i < keys.size(); ++i)
      slope_bound = std::max(slope_bound, std::abs(networks[i].step(f3) - networks[i - 1].step(f3)) /
                                              (keys[i] - keys[i - 1]));
    double previous = set.step(f3, keys.front() - 10.0);
    for (double delta = keys.front() - 10.0; delta <= keys.back() + 10.0; delta += increment)
    {
      const double now = set.step(f3, delta);
      ASSERT_LE(std::abs(now - previous), slope_bound * increment * 1.001 + EPS) << "δF3 " << delta;
      previous = now;
    }
  }
}

TEST_F(FmfnnTest, OutsideTheKeysTheNearestNetworkIsUsed)
{
  const FmfnnSet set(keys, networks);
  for (double f3 : areas)
  {
    EXPECT_EQ(set.step(f3, 0.5 * keys.front()), networks.front().step(f3));
    EXPECT_EQ(set.step(f3, 2.0 * keys.back()), networks.back().step(f3));
  }
  const FmfnnSet single({ keys[1] }, { networks[1] });
  for (double delta : { 1.0, keys[1], 1e6 })
    EXPECT_EQ(single.step(areas[0], delta), networks[1].step(areas[0]));
  EXPECT_TRUE(std::isnan(set.step(areas[0], std::nan(""))));
  EXPECT_TRUE(std::isnan(set.step(std::nan(""), keys[0])));
}

TEST_F(FmfnnTest, ReplacedNetworkIsUsed)
{
  FmfnnSet set(keys, networks);
  set.replaceNetwork(0, networks[2]);
  EXPECT_EQ(set.step(areas[0], keys[0]), networks[2].step(areas[0]));
  EXPECT_THROW(set.replaceNetwork(3, networks[0]), std::out_of_range);
}

TEST_F(FmfnnTest, InvalidConstructionIsRejected)
{
  EXPECT_THROW(FmfnnSet({}, {}), std::invalid_argument);
  EXPECT_THROW(FmfnnSet({ 400.0, 400.0, 823.0 }, networks), std::invalid_argument);
  EXPECT_THROW(FmfnnSet({ 823.0, 650.0, 400.0 }, networks), std::invalid_argument);
  EXPECT_THROW(FmfnnSet({ -1.0, 650.0, 823.0 }, networks), std::invalid_argument);
  EXPECT_THROW(FmfnnSet({ 400.0, std::nan(""), 823.0 }, networks), std::invalid_argument);
  EXPECT_THROW(FmfnnSet({ 400.0, 650.0 }, networks), std::invalid_argument);
  const fuzzy::TakagiSugenoTable table({ 1.0, 2.0 }, { 0.0, 0.0 });
  EXPECT_THROW(Fmfnn(table, 0.0), std::invalid_argument);
  EXPECT_THROW(Fmfnn(table, -1.0), std::invalid_argument);
  EXPECT_THROW(Fmfnn(table, INFINITY), std::invalid_argument);

  FmfnnLayout layout;
  EXPECT_THROW(denseCentres(f3_at_t, f3_at_d, layout), std::invalid_argument);
  EXPECT_THROW(denseCentres(0.0, f3_at_t, layout), std::invalid_argument);
  layout.rule_count = 2;
  EXPECT_THROW(denseCentres(f3_at_d, f3_at_t, layout), std::invalid_argument);
  layout = FmfnnLayout();
  layout.spacing_ratio = 0.0;
  EXPECT_THROW(denseCentres(f3_at_d, f3_at_t, layout), std::invalid_argument);
  layout.spacing_ratio = 1.5;
  EXPECT_THROW(denseCentres(f3_at_d, f3_at_t, layout), std::invalid_argument);
  layout = FmfnnLayout();
  layout.spacing_ratio = 1e-3;
  layout.rule_count = 200;
  EXPECT_THROW(denseCentres(f3_at_d, f3_at_t, layout), std::invalid_argument);
  layout = FmfnnLayout();
  layout.upper_margin = 0.0;
  EXPECT_THROW(denseCentres(f3_at_d, f3_at_t, layout), std::invalid_argument);
  layout = FmfnnLayout();
  layout.lower_margin = 1.0;
  EXPECT_THROW(denseCentres(f3_at_d, f3_at_t, layout), std::invalid_argument);
  layout = FmfnnLayout();
  layout.set_point_step_fraction = 1.0;
  EXPECT_THROW(Fmfnn::initial(f3_at_d, f3_at_t, 0.01, layout), std::invalid_argument);
  EXPECT_THROW(Fmfnn::initial(f3_at_d, f3_at_t, 0.0, FmfnnLayout()), std::invalid_argument);
  EXPECT_THROW(Fmfnn::initial(f3_at_d, f3_at_t, 0.01, FmfnnLayout(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
