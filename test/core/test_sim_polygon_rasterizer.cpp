#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "fuzzy_visual_servo/sim/polygon_rasterizer.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr double EPS = 1e-5;

using Polygon = std::vector<Eigen::Vector2d>;

class PolygonRasterizerTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> centre_x(12.0, 52.0);
    std::uniform_real_distribution<double> centre_y(12.0, 36.0);
    std::uniform_real_distribution<double> radius(1.5, 10.0);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
    std::uniform_int_distribution<int> corners(3, 8);
    // Vertices at increasing angles on an ellipse form a convex polygon.
    for (int i = 0; i < 40; ++i)
    {
      const Eigen::Vector2d c(centre_x(rng), centre_y(rng));
      const double rx = radius(rng), ry = radius(rng), phase = angle(rng);
      const int n = corners(rng);
      std::vector<double> angles;
      for (int k = 0; k < n; ++k)
        angles.push_back(angle(rng));
      std::sort(angles.begin(), angles.end());
      Polygon p;
      for (double a : angles)
        p.emplace_back(c.x() + rx * std::cos(a + phase), c.y() + ry * std::sin(a + phase));
      if (polygonArea(p) > 0.5)
        polygons_.push_back(p);
    }
  }

  static cv::Mat blank() { return cv::Mat::zeros(48, 64, CV_32FC1); }

  /// Coverage of one pixel by midpoint sampling on an n x n grid; independent of the clipper.
  static double sampledCoverage(const Polygon& p, int u, int v, int n)
  {
    int inside = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
      {
        const Eigen::Vector2d q(u - 0.5 + (i + 0.5) / n, v - 0.5 + (j + 0.5) / n);
        bool positive = false, negative = false;
        for (std::size_t k = 0; k < p.size(); ++k)
        {
          const Eigen::Vector2d e = p[(k + 1) % p.size()] - p[k];
          const Eigen::Vector2d r = q - p[k];
          const double cross = e.x() * r.y() - e.y() * r.x();
          positive |= cross > 0.0;
          negative |= cross < 0.0;
        }
        inside += positive && negative ? 0 : 1;
      }
    return static_cast<double>(inside) / (n * n);
  }

  std::vector<Polygon> polygons_;
};

TEST_F(PolygonRasterizerTest, CoverageSumsToPolygonArea)
{
  ASSERT_GT(polygons_.size(), 20u);
  for (const auto& p : polygons_)
  {
    cv::Mat image = blank();
    addConvexPolygonCoverage(p, 1.0f, image);
    EXPECT_NEAR(cv::sum(image)[0], polygonArea(p), 1e-4 * polygonArea(p));
  }
}

TEST_F(PolygonRasterizerTest, CoverageLiesBetweenZeroAndOne)
{
  for (const auto& p : polygons_)
  {
    cv::Mat image = blank();
    addConvexPolygonCoverage(p, 1.0f, image);
    double lo, hi;
    cv::minMaxLoc(image, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0 + EPS);
  }
}

TEST_F(PolygonRasterizerTest, CoverageMatchesSupersampledIntegration)
{
  constexpr int kSamples = 100;
  for (std::size_t i = 0; i < 5; ++i)
  {
    const Polygon& p = polygons_[i];
    cv::Mat image = blank();
    addConvexPolygonCoverage(p, 1.0f, image);
    // Outside the bounding box the coverage is zero, which CoverageSumsToPolygonArea covers.
    double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
    for (const auto& q : p)
    {
      x_min = std::min(x_min, q.x());
      x_max = std::max(x_max, q.x());
      y_min = std::min(y_min, q.y());
      y_max = std::max(y_max, q.y());
    }
    for (int v = static_cast<int>(std::floor(y_min)); v <= static_cast<int>(std::ceil(y_max)); ++v)
      for (int u = static_cast<int>(std::floor(x_min)); u <= static_cast<int>(std::ceil(x_max)); ++u)
        // Midpoint sampling of a straight edge errs by at most about one sample row per edge.
        ASSERT_NEAR(image.at<float>(v, u), sampledCoverage(p, u, v, kSamples), 3.0 / kSamples)
            << "pixel " << u << "," << v;
  }
}

TEST_F(PolygonRasterizerTest, OrientationDoesNotMatter)
{
  for (const auto& p : polygons_)
  {
    cv::Mat forward = blank(), backward = blank();
    addConvexPolygonCoverage(p, 1.0f, forward);
    addConvexPolygonCoverage(Polygon(p.rbegin(), p.rend()), 1.0f, backward);
    EXPECT_LT(cv::norm(forward, backward, cv::NORM_INF), EPS);
  }
}

TEST_F(PolygonRasterizerTest, AxisAlignedSquareHasExactFractionalEdges)
{
  // Rectangle [10.25, 20.75] x [5, 8]: columns 10 and 21 are a quarter covered, rows 5 and 8
  // half covered, the rest is full.
  const Polygon square{ { 10.25, 5.0 }, { 20.75, 5.0 }, { 20.75, 8.0 }, { 10.25, 8.0 } };
  cv::Mat image = blank();
  addConvexPolygonCoverage(square, 2.0f, image);
  EXPECT_NEAR(image.at<float>(6, 10), 2.0 * 0.25, EPS);
  EXPECT_NEAR(image.at<float>(6, 21), 2.0 * 0.25, EPS);
  EXPECT_NEAR(image.at<float>(6, 20), 2.0, EPS);
  EXPECT_NEAR(image.at<float>(5, 15), 2.0 * 0.5, EPS);
  EXPECT_NEAR(image.at<float>(8, 15), 2.0 * 0.5, EPS);
  EXPECT_NEAR(image.at<float>(6, 15), 2.0, EPS);
  EXPECT_NEAR(image.at<float>(5, 10), 2.0 * 0.125, EPS);
  EXPECT_EQ(image.at<float>(9, 15), 0.0f);
  EXPECT_EQ(image.at<float>(6, 9), 0.0f);
}

TEST_F(PolygonRasterizerTest, PolygonIsClippedAtTheImageBorder)
{
  cv::Mat image = blank();
  const Polygon huge{ { -1e6, -1e6 }, { 1e6, -1e6 }, { 1e6, 1e6 }, { -1e6, 1e6 } };
  addConvexPolygonCoverage(huge, 1.0f, image);
  double lo, hi;
  cv::minMaxLoc(image, &lo, &hi);
  EXPECT_NEAR(lo, 1.0, EPS);
  EXPECT_NEAR(hi, 1.0, EPS);

  cv::Mat corner = blank();
  // Only [-0.5, 9.5] x [-0.5, 4.5] of this rectangle is inside the image.
  const Polygon overlapping{ { -30.0, -20.0 }, { 9.5, -20.0 }, { 9.5, 4.5 }, { -30.0, 4.5 } };
  addConvexPolygonCoverage(overlapping, 1.0f, corner);
  EXPECT_NEAR(cv::sum(corner)[0], 10.0 * 5.0, EPS);
}

TEST_F(PolygonRasterizerTest, CoverageAddsToExistingValues)
{
  cv::Mat once = blank(), twice = blank();
  addConvexPolygonCoverage(polygons_[0], 1.0f, once);
  twice.setTo(3.0f);
  addConvexPolygonCoverage(polygons_[0], 1.0f, twice);
  EXPECT_LT(cv::norm(twice - 3.0f, once, cv::NORM_INF), EPS);
}

TEST_F(PolygonRasterizerTest, RegionOfInterestIsTreatedAsItsOwnImage)
{
  cv::Mat whole = blank();
  cv::Mat roi = whole(cv::Rect(20, 10, 16, 12));
  const Polygon square{ { 2.0, 2.0 }, { 30.0, 2.0 }, { 30.0, 30.0 }, { 2.0, 30.0 } };
  addConvexPolygonCoverage(square, 1.0f, roi);
  EXPECT_NEAR(cv::sum(whole)[0], (16.0 - 2.5) * (12.0 - 2.5), EPS);
  EXPECT_EQ(whole.at<float>(9, 25), 0.0f);
}

TEST_F(PolygonRasterizerTest, DegeneratePolygonsAddNothing)
{
  cv::Mat image = blank();
  addConvexPolygonCoverage({}, 1.0f, image);
  addConvexPolygonCoverage({ { 1.0, 1.0 }, { 5.0, 5.0 } }, 1.0f, image);
  addConvexPolygonCoverage({ { 1.0, 1.0 }, { 5.0, 5.0 }, { 9.0, 9.0 } }, 1.0f, image);
  EXPECT_EQ(cv::countNonZero(image), 0);
}

TEST_F(PolygonRasterizerTest, RejectsWrongImageTypeAndNonFiniteVertices)
{
  cv::Mat bytes = cv::Mat::zeros(8, 8, CV_8UC1);
  EXPECT_THROW(addConvexPolygonCoverage(polygons_[0], 1.0f, bytes), std::invalid_argument);
  cv::Mat image = blank();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(addConvexPolygonCoverage({ { 1.0, 1.0 }, { nan, 5.0 }, { 9.0, 1.0 } }, 1.0f, image),
               std::invalid_argument);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(addConvexPolygonCoverage({ { 1.0, 1.0 }, { 5.0, inf }, { 9.0, 1.0 } }, 1.0f, image),
               std::invalid_argument);
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
