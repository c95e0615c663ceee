#include <gtest/gtest.h>

#include <limits>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/learning/desired_trajectory.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
constexpr double EPS = 1e-15;

// Distance to T of an ideal (lag-free) trapezoidal move sampled at whole samples: 3 samples of
// acceleration, `cruise` at 10 mm per sample, then 3 of deceleration and 2 at rest.
std::vector<double> trapezoidDistances(int cruise)
{
  std::vector<double> steps{ 0.002, 0.005, 0.008 };
  steps.insert(steps.end(), static_cast<std::size_t>(cruise), 0.010);
  for (double step : { 0.008, 0.005, 0.002, 0.0, 0.0 })
    steps.push_back(step);
  // Summed from T backwards, so that the last distance is exactly zero.
  std::vector<double> distances{ 0.0 };
  for (auto step = steps.rbegin(); step != steps.rend(); ++step)
    distances.insert(distances.begin(), distances.front() + *step);
  return distances;
}

std::vector<double> areasAt(const std::vector<double>& distances)
{
  std::vector<double> areas;
  for (double d : distances)
    areas.push_back(900.0 / ((0.25 + d) * (0.25 + d)));
  return areas;
}

class DesiredTrajectoryTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    distances = trapezoidDistances(5);
    areas = areasAt(distances);
  }

  DesiredTrajectory valid() const { return DesiredTrajectory::fromLinearMove(areas, distances, 9); }

  void expectInvalid(DesiredTrajectory trajectory, const std::string& field) const
  {
    try
    {
      trajectory.validate();
      ADD_FAILURE() << "accepted a trajectory with a bad " << field;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_EQ(std::string(e.what()).find("DesiredTrajectory: " + field + ":"), 0u) << e.what();
    }
  }

  std::vector<double> distances;
  std::vector<double> areas;
};

TEST_F(DesiredTrajectoryTest, DecelerationStartsAfterTheLastSampleAtTopSpeed)
{
  // Steps 0..2 accelerate, 3..7 cruise, 8 is the first slower one: D is sample 8.
  EXPECT_EQ(findDecelerationStart(distances), 8u);
  for (int cruise : { 1, 2, 7 })
    EXPECT_EQ(findDecelerationStart(trapezoidDistances(cruise)), static_cast<std::size_t>(3 + cruise));
}

TEST_F(DesiredTrajectoryTest, CruiseRippleWithinToleranceIsStillCruise)
{
  std::vector<double> rippled = distances;
  rippled[6] += 0.00005;  // step 5 shorter by 0.5 %, step 6 longer by 0.5 %
  EXPECT_EQ(findDecelerationStart(rippled, 0.01), 8u);
  EXPECT_EQ(findDecelerationStart(rippled, 0.001), 7u);  // step 6 is now the only top speed
}

TEST_F(DesiredTrajectoryTest, ExtractionKeepsTheSamplesFromDOn)
{
  const std::size_t d = findDecelerationStart(distances);
  const DesiredTrajectory trajectory = DesiredTrajectory::fromLinearMove(areas, distances, d);
  EXPECT_EQ(trajectory.f3_at_d, areas[d]);
  EXPECT_EQ(trajectory.delta_f3_at_d, areas[d] - areas[d - 1]);
  EXPECT_EQ(trajectory.f3_at_t, areas.back());
  ASSERT_EQ(trajectory.size(), areas.size() - d);
  for (std::size_t t = 0; t < trajectory.size(); ++t)
  {
    EXPECT_GE(trajectory.f3[t], trajectory.f3_at_d);
    EXPECT_EQ(trajectory.reference(t), areas[d + t]);
  }
  EXPECT_EQ(trajectory.reference(trajectory.size() + 5), areas.back());
  EXPECT_NEAR(trajectory.approachStepAtD(), distances[d] - distances[d + 1], EPS);
  EXPECT_EQ(trajectory.distance_to_target.size(), trajectory.size());
}

TEST_F(DesiredTrajectoryTest, ExtractionStopsWhereTheAreaFallsBelowFThreeD)
{
  // An approach that turns back: the samples after it dropped below F3^D are not kept.
  std::vector<double> turned = areas;
  turned.push_back(areas[9] - 1.0);
  turned.push_back(areas.back());
  const DesiredTrajectory trajectory = DesiredTrajectory::fromLinearMove(turned, {}, 9);
  EXPECT_EQ(trajectory.size(), areas.size() - 9);
  EXPECT_TRUE(trajectory.distance_to_target.empty());
  EXPECT_THROW(trajectory.approachStepAtD(), std::logic_error);
}

TEST_F(DesiredTrajectoryTest, SampleReachingAThresholdIsTheFirstAtOrAboveIt)
{
  EXPECT_EQ(findSampleReaching(areas, areas[6]), 6u);
  EXPECT_EQ(findSampleReaching(areas, 0.5 * (areas[5] + areas[6])), 6u);
  EXPECT_THROW(findSampleReaching(areas, 2.0 * areas.back()), std::invalid_argument);
  EXPECT_THROW(findSampleReaching(areas, areas[0]), std::invalid_argument);
}

TEST_F(DesiredTrajectoryTest, BadMovesAreRejected)
{
  EXPECT_THROW(DesiredTrajectory::fromLinearMove(areas, distances, 0), std::invalid_argument);
  EXPECT_THROW(DesiredTrajectory::fromLinearMove(areas, distances, areas.size() - 1), std::invalid_argument);
  EXPECT_THROW(DesiredTrajectory::fromLinearMove(areas, { 0.1, 0.0 }, 9), std::invalid_argument);
  std::vector<double> receding(areas.rbegin(), areas.rend());
  EXPECT_THROW(DesiredTrajectory::fromLinearMove(receding, {}, 5), std::invalid_argument);
  // At rest from D on: nothing beyond F3^D to learn.
  EXPECT_THROW(DesiredTrajectory::fromLinearMove(areas, distances, areas.size() - 2), std::invalid_argument);
  std::vector<double> broken = areas;
  broken[12] = std::nan("");
  EXPECT_THROW(DesiredTrajectory::fromLinearMove(broken, {}, 9), std::invalid_argument);
  EXPECT_THROW(findDecelerationStart({ 0.1, 0.0 }), std::invalid_argument);
  EXPECT_THROW(findDecelerationStart({ 0.0, 0.0, 0.0 }), std::invalid_argument);
  EXPECT_THROW(findDecelerationStart(distances, 1.0), std::invalid_argument);
  EXPECT_THROW(findDecelerationStart({ 0.2, INFINITY, 0.0 }), std::invalid_argument);
}

TEST_F(DesiredTrajectoryTest, InvalidTrajectoriesNameTheField)
{
  DesiredTrajectory t = valid();
  t.delta_f3_at_d = 0.0;
  expectInvalid(t, "delta_f3_at_d");
  t = valid();
  t.f3_at_d = -1.0;
  expectInvalid(t, "f3_at_d");
  t = valid();
  t.f3_at_t = t.f3_at_d;
  expectInvalid(t, "f3_at_t");
  t = valid();
  t.f3.resize(1);
  t.distance_to_target.resize(1);
  expectInvalid(t, "f3");
  t = valid();
  t.f3[2] = std::nan("");
  expectInvalid(t, "f3[2]");
  t = valid();
  t.distance_to_target.pop_back();
  expectInvalid(t, "distance_to_target");
  t = valid();
  t.distance_to_target[1] = -0.001;
  expectInvalid(t, "distance_to_target[1]");
}

TEST_F(DesiredTrajectoryTest, LibraryBracketsAMeasuredDeltaFThree)
{
  std::vector<DesiredTrajectory> trajectories;
  for (double delta : { 300.0, 500.0, 900.0 })
  {
    DesiredTrajectory t = valid();
    t.delta_f3_at_d = delta;
    trajectories.push_back(t);
  }
  const TrajectoryLibrary library(0.16, trajectories);
  EXPECT_EQ(library.deltaF3Keys(), (std::vector<double>{ 300.0, 500.0, 900.0 }));
  ClassBracket b = library.bracket(600.0);
  EXPECT_EQ(b.lower, 1u);
  EXPECT_EQ(b.upper, 2u);
  EXPECT_DOUBLE_EQ(b.upper_weight, 0.25);
  b = library.bracket(500.0);
  EXPECT_EQ(b.lower, 1u);
  EXPECT_EQ(b.upper_weight, 0.0);
  b = library.bracket(900.0);
  EXPECT_EQ(b.upper, 2u);
  EXPECT_EQ(b.upper_weight, 1.0);
  b = library.bracket(100.0);
  EXPECT_EQ(b.lower, 0u);
  EXPECT_EQ(b.upper_weight, 0.0);
  b = library.bracket(5000.0);
  EXPECT_EQ(b.upper, 2u);
  EXPECT_EQ(b.upper_weight, 1.0);
  EXPECT_TRUE(std::isnan(library.bracket(std::nan("")).upper_weight));

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> delta(300.0, 900.0);
  for (int i = 0; i < 200; ++i)
  {
    const double measured = delta(rng);
    b = library.bracket(measured);
    EXPECT_LE(library.deltaF3Keys()[b.lower], measured);
    EXPECT_GE(library.deltaF3Keys()[b.upper], measured);
    EXPECT_GE(b.upper_weight, 0.0);
    EXPECT_LE(b.upper_weight, 1.0);
  }
  const TrajectoryLibrary single(0.16, { trajectories[0] });
  b = single.bracket(800.0);
  EXPECT_EQ(b.lower, 0u);
  EXPECT_EQ(b.upper, 0u);
}

TEST_F(DesiredTrajectoryTest, LibraryRejectsUnorderedKeysAndBadTrajectoriesNamingThem)
{
  std::vector<DesiredTrajectory> trajectories(2, valid());
  trajectories[1].delta_f3_at_d = trajectories[0].delta_f3_at_d;
  try
  {
    TrajectoryLibrary(0.16, trajectories);
    ADD_FAILURE() << "accepted equal keys";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_EQ(std::string(e.what()).find("TrajectoryLibrary: trajectories[1].delta_f3_at_d:"), 0u) << e.what();
  }
  trajectories[1].delta_f3_at_d += 1.0;
  trajectories[1].f3[3] = -5.0;
  try
  {
    TrajectoryLibrary(0.16, trajectories);
    ADD_FAILURE() << "accepted a negative area";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_EQ(std::string(e.what()).find("TrajectoryLibrary: trajectories[1].f3[3]:"), 0u) << e.what();
  }
  EXPECT_THROW(TrajectoryLibrary(0.16, {}), std::invalid_argument);
  EXPECT_THROW(TrajectoryLibrary(0.0, { valid() }), std::invalid_argument);
  EXPECT_THROW(TrajectoryLibrary(std::nan(""), { valid() }), std::invalid_argument);
}

TEST_F(DesiredTrajectoryTest, DeltaFThreeAtTheCrossingDoesNotDependOnTheSamplingPhase)
{
  // The same approach sampled at other instants: the area change at the crossing of a threshold
  // stays within a fraction of what the raw difference at the first image past it varies by.
  const auto approach = [](double phase) {
    std::vector<double> areas;
    for (int k = 0; k < 12; ++k)
      areas.push_back(900.0 / std::pow(0.40 - 0.01 * (k + phase), 2));  // 10 mm per sample toward the square
    return areas;
  };
  const double threshold = 900.0 / std::pow(0.33, 2);
  std::vector<double> interpolated, raw;
  for (const double phase : { 0.0, 0.25, 0.5, 0.75, 0.999 })
  {
    const std::vector<double> areas = approach(phase);
    const std::size_t k = findSampleReaching(areas, threshold);
    interpolated.push_back(deltaF3AtCrossing(areas, k, threshold));
    raw.push_back(areas[k] - areas[k - 1]);
  }
  const auto spread = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  };
  EXPECT_LT(spread(interpolated), 0.05 * spread(raw));
  // At a sample that is the threshold itself it is the raw difference.
  EXPECT_EQ(deltaF3AtCrossing(areas, 6, areas[6]), areas[6] - areas[5]);
  EXPECT_THROW(deltaF3AtCrossing(areas, 1, 0.5 * (areas[0] + areas[1])), std::invalid_argument);
  EXPECT_THROW(deltaF3AtCrossing(areas, 6, areas[7]), std::invalid_argument);  // not crossed there
}

TEST_F(DesiredTrajectoryTest, AMovePassingAnotherMovesDBeginsThereWithItsCrossingOffset)
{
  const double f3_at_d = 0.5 * (areas[6] + areas[7]);  // between two images of this move
  const DesiredTrajectory t = DesiredTrajectory::fromLinearMovePassing(areas, distances, f3_at_d);
  EXPECT_EQ(t.f3_at_d, f3_at_d);
  EXPECT_EQ(t.f3.front(), areas[7]);
  EXPECT_NEAR(t.crossing_offset, 0.5, 1e-12);
  EXPECT_EQ(t.delta_f3_at_d, deltaF3AtCrossing(areas, 7, f3_at_d));
  EXPECT_EQ(t.distance_to_target.front(), distances[7]);
  // Its own D, as fromLinearMove() cuts it, has offset 0.
  EXPECT_EQ(DesiredTrajectory::fromLinearMovePassing(areas, distances, areas[7]).crossing_offset, 0.0);
  EXPECT_THROW(DesiredTrajectory::fromLinearMovePassing(areas, distances, areas[1]), std::invalid_argument);
  EXPECT_THROW(DesiredTrajectory::fromLinearMovePassing(areas, distances, 2.0 * areas.back()), std::invalid_argument);
}

TEST_F(DesiredTrajectoryTest, TheReferenceSinceTheCrossingRunsThroughFThreeDAndTheSamples)
{
  DesiredTrajectory t = DesiredTrajectory::fromLinearMovePassing(areas, distances, 0.5 * (areas[6] + areas[7]));
  EXPECT_EQ(t.referenceSinceCrossing(0.0), t.f3_at_d);
  EXPECT_NEAR(t.referenceSinceCrossing(t.crossing_offset), t.f3[0], 1e-9);
  EXPECT_NEAR(t.referenceSinceCrossing(t.crossing_offset + 1.0), t.f3[1], 1e-9);
  EXPECT_NEAR(t.referenceSinceCrossing(t.crossing_offset + 1.5), 0.5 * (t.f3[1] + t.f3[2]), 1e-9);
  EXPECT_EQ(t.referenceSinceCrossing(100.0), t.f3.back());
  // Far beyond any size_t (fuzz_bag: a damaged bag's sample time; the cast was undefined).
  EXPECT_EQ(t.referenceSinceCrossing(2.3e229), t.f3.back());
  EXPECT_EQ(t.referenceSinceCrossing(std::numeric_limits<double>::infinity()), t.f3.back());
  for (double tau = 0.0; tau < 12.0; tau += 0.25)
    EXPECT_LE(t.referenceSinceCrossing(tau), t.referenceSinceCrossing(tau + 0.25));
}


/// A linear move toward T sampled every `period`: a trapezoidal reference (top speed v, ramps of
/// `ramp` s) through a first-order lag of pole `pole`, from `length` m before T; F3 = k / z^2 with
/// z the distance to the square (T at 0.247 m). `at_rest` leading images are taken before the
/// camera starts; the plan's clock is 0 at the first image.
LinearMoveSeries generatedMove(double length, double v, double ramp, double pole, double period, std::size_t at_rest)
{
  LinearMoveSeries m;
  m.name = "move of " + std::to_string(length) + " m";
  const double a = v / ramp;
  const double cruise = std::max(0.0, length / v - ramp);
  const double peak = cruise > 0.0 ? v : std::sqrt(length * a);
  const double up = peak / a, duration = 2.0 * up + cruise;
  const auto reference = [&](double t) {  // distance covered [m]
    if (t <= 0.0)
      return 0.0;
    if (t < up)
      return 0.5 * a * t * t;
    if (t < up + cruise)
      return 0.5 * a * up * up + peak * (t - up);
    if (t < duration)
      return length - 0.5 * a * (duration - t) * (duration - t);
    return length;
  };
  m.deceleration_start_time = static_cast<double>(at_rest) * period + up + cruise;
  m.images_before_motion = at_rest;
  double y = 0.0;
  const double dt = period / 40.0;
  for (std::size_t k = 0; k < at_rest + std::size_t(std::ceil((duration + 3.0) / period)); ++k)
  {
    const double t = static_cast<double>(k) * period;
    m.time.push_back(t);
    const double distance = length - y;
    m.distance_to_target.push_back(distance);
    m.f3.push_back(14750.0 * std::pow(0.247 / (0.247 + distance), 2));
    for (int i = 0; i < 40; ++i)
    {
      // On the move's own clock, so that the samples after the rest are those of a move without it.
      const double tau = (static_cast<double>(k) - static_cast<double>(at_rest)) * period + i * dt;
      y += dt * pole * (reference(tau) - y);
    }
  }
  return m;
}

TEST(CutDesiredTrajectories, OneDForAllMovesTakenWhereTheFirstDeceleratesAndLeadingImagesAtRestChangeNothing)
{
  std::mt19937 random(11);
  std::uniform_real_distribution<double> pole(2.5, 9.0), ramp(0.8, 1.4), first(0.11, 0.14);
  for (int trial = 0; trial < 20; ++trial)
  {
    const double p = pole(random), r = ramp(random), l1 = first(random);
    // L_1 the longest, at top speed at D; the others start nearer, reaching D slower.
    const std::vector<double> lengths{ l1, l1 - 0.02, l1 - 0.04, l1 - 0.06 };
    std::vector<LinearMoveSeries> moving, resting;
    for (double length : lengths)
    {
      moving.push_back(generatedMove(length, 0.06875, r, p, 0.16, 0));
      resting.push_back(generatedMove(length, 0.06875, r, p, 0.16, 1 + trial % 3));
    }
    const std::vector<CutLinearMove> a = cutDesiredTrajectories(moving, 0.16);
    const std::vector<CutLinearMove> b = cutDesiredTrajectories(resting, 0.16);
    ASSERT_EQ(a.size(), lengths.size());
    const LinearMoveSeries& l = moving.front();
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", move " + std::to_string(i));
      // One F3^D, reached by every move at its D, from the move before D at speed.
      EXPECT_EQ(a[i].trajectory.f3_at_d, a[0].trajectory.f3_at_d);
      EXPECT_GE(moving[i].f3[a[i].index_of_d], a[0].trajectory.f3_at_d);
      EXPECT_LT(moving[i].f3[a[i].index_of_d - 1], a[0].trajectory.f3_at_d);
      EXPECT_GE(a[i].index_of_d, 3u);
      EXPECT_GT(a[i].speed_at_d, 0.0);
      // The same moves recorded from rest: the same trajectories, D as many images later.
      EXPECT_TRUE(a[i].trajectory == b[i].trajectory);
      EXPECT_EQ(b[i].index_of_d, a[i].index_of_d + resting[i].images_before_motion);
    }
    // The first move's D is its image nearest its t_D, unless a move started past it.
    std::size_t nearest = 0;
    for (std::size_t k = 0; k < l.time.size(); ++k)
      if (std::abs(l.time[k] - l.deceleration_start_time) < std::abs(l.time[nearest] - l.deceleration_start_time))
        nearest = k;
    EXPECT_GE(a[0].index_of_d, nearest);
    // The move at top speed is the fastest at D, and the key tells the moves apart.
    for (std::size_t i = 1; i < a.size(); ++i)
      EXPECT_LE(a[i].speed_at_d, a[0].speed_at_d + 1e-9);
  }
}

TEST(CutDesiredTrajectories, SeriesThatDoNotBelongTogetherAreRefusedNamingTheMove)
{
  std::vector<LinearMoveSeries> moves{ generatedMove(0.12, 0.06875, 1.1, 6.5, 0.16, 0),
                                       generatedMove(0.10, 0.06875, 1.1, 6.5, 0.16, 0) };
  moves[1].time.pop_back();
  try
  {
    cutDesiredTrajectories(moves, 0.16);
    FAIL() << "series of unequal sizes accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find(moves[1].name), std::string::npos) << e.what();
  }
  EXPECT_THROW(cutDesiredTrajectories({ moves[0] }, 0.0), std::invalid_argument);
  // A move that starts past the first move's D (1 cm before T) moves D on along the first move,
  // to where it too has taken three images in motion before it.
  const std::vector<LinearMoveSeries> past{ generatedMove(0.12, 0.06875, 1.1, 6.5, 0.16, 0),
                                            generatedMove(0.01, 0.06875, 1.1, 6.5, 0.16, 2) };
  const std::vector<CutLinearMove> moved = cutDesiredTrajectories(past, 0.16);
  const std::vector<CutLinearMove> alone = cutDesiredTrajectories({ past[0] }, 0.16);
  EXPECT_GT(moved[0].index_of_d, alone[0].index_of_d);
  EXPECT_GE(moved[1].index_of_d, 3u + past[1].images_before_motion);
  EXPECT_GT(moved[0].trajectory.f3_at_d, alone[0].trajectory.f3_at_d);
  EXPECT_TRUE(cutDesiredTrajectories({}, 0.16).empty());
}
}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
