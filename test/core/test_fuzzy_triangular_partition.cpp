#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/fuzzy/triangular_partition.h"

namespace fuzzy_visual_servo
{
namespace fuzzy
{
namespace
{
constexpr double EPS = 1e-12;

class TriangularPartitionTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::mt19937 rng(20000);
    std::uniform_int_distribution<int> size(2, 15);
    std::uniform_real_distribution<double> start(-3.0, 3.0);
    std::uniform_real_distribution<double> gap(0.01, 1.5);
    for (int k = 0; k < 20; ++k)
    {
      std::vector<double> centres{ start(rng) };
      const int n = size(rng);
      while (static_cast<int>(centres.size()) < n)
        centres.push_back(centres.back() + gap(rng));
      partitions.emplace_back(centres);
      std::vector<double> inside;
      std::uniform_real_distribution<double> in_range(centres.front(), centres.back());
      for (int i = 0; i < 200; ++i)
        inside.push_back(in_range(rng));
      inside_inputs.push_back(inside);
    }
  }

  // Reference triangle of term i with the shoulders of the first and last terms.
  static double referenceMembership(const std::vector<double>& c, std::size_t i, double x)
  {
    const std::size_t n = c.size();
    const double rising = i == 0 ? 1.0 : (x - c[i - 1]) / (c[i] - c[i - 1]);
    const double falling = i + 1 == n ? 1.0 : (c[i + 1] - x) / (c[i + 1] - c[i]);
    return std::max(0.0, std::min({ 1.0, rising, falling }));
  }

  std::vector<TriangularPartition> partitions;
  std::vector<std::vector<double>> inside_inputs;
};

TEST_F(TriangularPartitionTest, MembershipsSumToOneInsideRange)
{
  for (std::size_t k = 0; k < partitions.size(); ++k)
    for (double x : inside_inputs[k])
    {
      double sum = 0.0;
      for (double phi : partitions[k].memberships(x))
        sum += phi;
      EXPECT_NEAR(sum, 1.0, EPS) << "x = " << x;
    }
}

TEST_F(TriangularPartitionTest, MembershipsMatchTriangularTermsWithShoulders)
{
  for (std::size_t k = 0; k < partitions.size(); ++k)
  {
    const std::vector<double>& c = partitions[k].centres();
    const double span = c.back() - c.front();
    std::vector<double> inputs = inside_inputs[k];
    inputs.push_back(c.front() - 0.5 * span);
    inputs.push_back(c.back() + 0.5 * span);
    for (double x : inputs)
    {
      const std::vector<double> phi = partitions[k].memberships(x);
      ASSERT_EQ(phi.size(), c.size());
      for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_NEAR(phi[i], referenceMembership(c, i, x), EPS) << "term " << i << ", x = " << x;
    }
  }
}

TEST_F(TriangularPartitionTest, AtMostTwoAdjacentMembershipsAreNonZero)
{
  for (std::size_t k = 0; k < partitions.size(); ++k)
    for (double x : inside_inputs[k])
    {
      const std::array<Membership, 2> active = partitions[k].activeMemberships(x);
      EXPECT_EQ(active[1].index, active[0].index + 1);
      const std::vector<double> phi = partitions[k].memberships(x);
      for (std::size_t i = 0; i < phi.size(); ++i)
      {
        if (i == active[0].index)
          EXPECT_EQ(phi[i], active[0].weight);
        else if (i == active[1].index)
          EXPECT_EQ(phi[i], active[1].weight);
        else
          EXPECT_EQ(phi[i], 0.0) << "term " << i << ", x = " << x;
      }
    }
}

TEST_F(TriangularPartitionTest, TermIsExactlyOneAtItsCentreAndZeroElsewhere)
{
  for (const TriangularPartition& partition : partitions)
    for (std::size_t i = 0; i < partition.size(); ++i)
    {
      const std::vector<double> phi = partition.memberships(partition.centre(i));
      for (std::size_t j = 0; j < phi.size(); ++j)
        EXPECT_EQ(phi[j], i == j ? 1.0 : 0.0) << "centre " << i << ", term " << j;
    }
}

TEST_F(TriangularPartitionTest, InputsOutsideRangeAreClampedToTheShoulders)
{
  for (const TriangularPartition& partition : partitions)
  {
    const double span = partition.upperBound() - partition.lowerBound();
    for (double below : { partition.lowerBound() - 1e-9, partition.lowerBound() - span,
                          -std::numeric_limits<double>::infinity() })
      EXPECT_EQ(partition.memberships(below), partition.memberships(partition.lowerBound()));
    for (double above : { partition.upperBound() + 1e-9, partition.upperBound() + span,
                          std::numeric_limits<double>::infinity() })
      EXPECT_EQ(partition.memberships(above), partition.memberships(partition.upperBound()));
  }
}

TEST_F(TriangularPartitionTest, LocateGivesTheIntervalAndPositionOfTheInput)
{
  for (std::size_t k = 0; k < partitions.size(); ++k)
  {
    const std::vector<double>& c = partitions[k].centres();
    for (double x : inside_inputs[k])
    {
      std::size_t lower = 0;
      double t = -1.0;
      partitions[k].locate(x, &lower, &t);
      ASSERT_LT(lower + 1, c.size());
      EXPECT_LE(c[lower], x);
      EXPECT_LE(x, c[lower + 1]);
      EXPECT_GE(t, 0.0);
      EXPECT_LE(t, 1.0);
      EXPECT_NEAR(c[lower] + t * (c[lower + 1] - c[lower]), x, EPS);
    }
  }
}

TEST_F(TriangularPartitionTest, NanInputGivesNanMemberships)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const TriangularPartition& partition : partitions)
  {
    for (double phi : partition.memberships(nan))
      EXPECT_TRUE(std::isnan(phi));
    for (const Membership& m : partition.activeMemberships(nan))
      EXPECT_TRUE(std::isnan(m.weight));
  }
}

void expectRejectedNaming(const std::vector<double>& centres, const std::string& field)
{
  try
  {
    TriangularPartition partition(centres);
    ADD_FAILURE() << "accepted centres, expected an error naming " << field;
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(TriangularPartitionValidation, RejectsFewerThanTwoCentres)
{
  EXPECT_THROW(TriangularPartition({}), std::invalid_argument);
  EXPECT_THROW(TriangularPartition({ 1.0 }), std::invalid_argument);
  expectRejectedNaming({ 1.0 }, "centres");
}

TEST(TriangularPartitionValidation, RejectsCentresThatAreNotStrictlyIncreasing)
{
  EXPECT_THROW(TriangularPartition({ 0.0, 2.0, 1.0 }), std::invalid_argument);
  EXPECT_THROW(TriangularPartition({ 0.0, 1.0, 1.0 }), std::invalid_argument);
  expectRejectedNaming({ 0.0, 2.0, 1.0 }, "centres[2]");
  expectRejectedNaming({ 0.0, 0.0 }, "centres[1]");
}

TEST(TriangularPartitionValidation, RejectsNonFiniteCentres)
{
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(TriangularPartition({ 0.0, std::nan(""), 2.0 }), std::invalid_argument);
  EXPECT_THROW(TriangularPartition({ -inf, 0.0 }), std::invalid_argument);
  expectRejectedNaming({ 0.0, 1.0, inf }, "centres[2]");
}

TEST(TriangularPartitionValidation, RejectsCentresWhoseDistanceOverflows)
{
  const double huge = std::numeric_limits<double>::max();
  EXPECT_THROW(TriangularPartition({ -huge, huge }), std::invalid_argument);
}

}  // namespace
}  // namespace fuzzy
}  // namespace fuzzy_visual_servo
