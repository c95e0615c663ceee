// Properties of quad detection and the features of Eq. (1) on rendered squares of known pose.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "render_support.h"

namespace fvs = fuzzy_visual_servo;
using fvs::features::FeatureExtractor;
using fvs::features::QuadDetectorConfig;
using fvs::features::QuadFeatures;
using fvs::test::renderSquare;
using fvs::test::SquarePose;

namespace
{
constexpr double kDeg = M_PI / 180.0;

class FeaturesTest : public ::testing::Test
{
protected:
  fvs::CameraIntrinsics k_ = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  FeatureExtractor extractor_{ fvs::features::QuadDetectorConfig(), k_ };
  std::mt19937 rng_{ 42 };

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

  /// A pose with the whole square in view: lateral offset, depth, yaw, pitch and roll drawn
  /// within the ranges the servo meets.
  SquarePose randomPose()
  {
    SquarePose p;
    const double z = uniform(0.15, 0.35);
    p.centre = Eigen::Vector3d(uniform(-0.2, 0.2) * z, uniform(-0.15, 0.15) * z, z);
    p.yaw = uniform(-20, 20) * kDeg;
    p.pitch = uniform(-15, 15) * kDeg;
    p.roll = uniform(-20, 20) * kDeg;
    return p;
  }

  QuadFeatures extract(const SquarePose& pose, double noise = 0.0, std::uint64_t seed = 1)
  {
    fvs::test::RenderOptions o;
    o.noise_sigma = noise;
    o.seed = seed;
    return extractor_.extract(renderSquare(pose, k_, o));
  }
};

TEST_F(FeaturesTest, CentreWithinTenthOfPixelOfProjectedCentre)
{
  for (int i = 0; i < 50; ++i)
  {
    const SquarePose pose = randomPose();
    const QuadFeatures f = extract(pose);
    ASSERT_TRUE(f.valid) << f.reason;
    const Eigen::Vector2d truth = fvs::test::projectCentre(pose, k_);
    EXPECT_NEAR(f.f1, truth.x() - k_.cx, 0.1) << "pose " << i;
    EXPECT_NEAR(f.f2, truth.y() - k_.cy, 0.1) << "pose " << i;
  }
}

TEST_F(FeaturesTest, AreaScalesWithInverseSquareOfDepth)
{
  SquarePose pose;
  pose.centre = Eigen::Vector3d(0.0, 0.0, 0.15);
  const double reference = extract(pose).f3 * 0.15 * 0.15;
  for (double z = 0.16; z <= 0.35; z += 0.01)
  {
    pose.centre.z() = z;
    const QuadFeatures f = extract(pose);
    ASSERT_TRUE(f.valid) << f.reason;
    EXPECT_NEAR(f.f3 * z * z / reference, 1.0, 0.01) << "z = " << z;
  }
}

TEST_F(FeaturesTest, AreaIsTheProjectedQuadrangleArea)
{
  for (int i = 0; i < 20; ++i)
  {
    const SquarePose pose = randomPose();
    const auto c = fvs::test::projectCorners(pose, k_);
    const std::vector<cv::Point2f> outline{ { float(c[0].x()), float(c[0].y()) }, { float(c[1].x()), float(c[1].y()) },
                                            { float(c[3].x()), float(c[3].y()) }, { float(c[2].x()), float(c[2].y()) } };
    const QuadFeatures f = extract(pose);
    ASSERT_TRUE(f.valid) << f.reason;
    EXPECT_NEAR(f.f3 / cv::contourArea(outline), 1.0, 0.005);
  }
}

TEST_F(FeaturesTest, RollFeatureEqualsRollWithinFifthOfDegree)
{
  SquarePose pose;
  for (double roll = -40.0; roll <= 40.0; roll += 4.0)
  {
    pose.roll = roll * kDeg;
    const QuadFeatures f = extract(pose);
    ASSERT_TRUE(f.valid) << f.reason;
    EXPECT_NEAR(f.f6, pose.roll, 0.2 * kDeg) << "roll " << roll;
  }
}

TEST_F(FeaturesTest, YawFeatureSignFollowsYawSign)
{
  for (int i = 0; i < 40; ++i)
  {
    SquarePose pose = randomPose();
    pose.yaw = (i % 2 ? 1.0 : -1.0) * uniform(2.0, 30.0) * kDeg;
    const QuadFeatures f = extract(pose);
    ASSERT_TRUE(f.valid) << f.reason;
    EXPECT_EQ(f.f4 > 0.0, pose.yaw > 0.0) << "yaw " << pose.yaw / kDeg << " F4 " << f.f4;
    EXPECT_EQ(f.f4_inverse > 0.0, pose.yaw > 0.0);
  }
}

TEST_F(FeaturesTest, YawFeatureDoesNotInteractWithDistance)
{
  // The paper's central claim for F4: the vanishing point of the horizontal edges depends on the
  // yaw, not on how far the square is.
  for (double yaw : { -30.0, -20.0, -10.0, -5.0, 5.0, 10.0, 20.0, 30.0 })
  {
    SquarePose near_pose, far_pose;
    near_pose.yaw = far_pose.yaw = yaw * kDeg;
    near_pose.centre.z() = 0.15;
    far_pose.centre.z() = 0.30;
    const QuadFeatures near_f = extract(near_pose), far_f = extract(far_pose);
    ASSERT_TRUE(near_f.valid && far_f.valid);
    EXPECT_LT(std::abs(near_f.f4 / far_f.f4 - 1.0), 0.02) << "yaw " << yaw;
  }
}

TEST_F(FeaturesTest, PitchFeatureSignFollowsPitchSign)
{
  for (double pitch : { -25.0, -10.0, -3.0, 3.0, 10.0, 25.0 })
  {
    SquarePose pose;
    pose.pitch = pitch * kDeg;
    const QuadFeatures f = extract(pose);
    ASSERT_TRUE(f.valid) << f.reason;
    EXPECT_EQ(f.f5 > 0.0, pitch > 0.0) << "pitch " << pitch << " F5 " << f.f5;
  }
}

TEST_F(FeaturesTest, ParallelEdgesGiveSentinelAndZeroInverse)
{
  fvs::features::QuadCorners square{ Eigen::Vector2d(100, 100), Eigen::Vector2d(200, 100), Eigen::Vector2d(100, 200),
                                     Eigen::Vector2d(200, 200) };
  const QuadFeatures f = fvs::features::computeImageFeatures(square, k_);
  ASSERT_TRUE(f.valid);
  EXPECT_EQ(std::abs(f.f4), fvs::features::kParallelEdgesSentinel);
  EXPECT_EQ(std::abs(f.f5), fvs::features::kParallelEdgesSentinel);
  EXPECT_EQ(f.f4_inverse, 0.0);
  EXPECT_EQ(f.f5_inverse, 0.0);
  EXPECT_EQ(f.vanishing_point_12_34.z(), 0.0);
  EXPECT_NEAR(f.f3, 100.0 * 100.0, 1e-9);
}

TEST_F(FeaturesTest, InverseYawFeatureIsContinuousThroughZero)
{
  double previous = -1.0;
  for (double yaw = -2.0; yaw <= 2.0; yaw += 0.25)
  {
    SquarePose pose;
    pose.yaw = yaw * kDeg;
    const QuadFeatures f = extract(pose);
    ASSERT_TRUE(f.valid);
    EXPECT_TRUE(std::isfinite(f.f4_inverse));
    EXPECT_GT(f.f4_inverse, previous) << "yaw " << yaw;
    EXPECT_NEAR(f.f4_inverse, std::tan(pose.yaw), 0.01);
    previous = f.f4_inverse;
  }
}

TEST_F(FeaturesTest, NoisyImageStillGivesCornersWithinHalfPixel)
{
  for (int i = 0; i < 30; ++i)
  {
    const SquarePose pose = randomPose();
    const QuadFeatures f = extract(pose, 5.0, 100 + i);
    ASSERT_TRUE(f.valid) << f.reason;
    const auto truth = fvs::test::projectCorners(pose, k_);
    for (std::size_t c = 0; c < 4; ++c)
      EXPECT_LT((f.corners[c] - truth[c]).norm(), 0.5) << "pose " << i << " corner " << c + 1;
  }
}

TEST_F(FeaturesTest, ColourImageGivesSameFeaturesAsMono)
{
  const SquarePose pose = randomPose();
  const cv::Mat mono = renderSquare(pose, k_);
  cv::Mat bgr;
  cv::cvtColor(mono, bgr, cv::COLOR_GRAY2BGR);
  const QuadFeatures a = extractor_.extract(mono), b = extractor_.extract(bgr);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_DOUBLE_EQ(a.f1, b.f1);
  EXPECT_DOUBLE_EQ(a.f3, b.f3);
  EXPECT_DOUBLE_EQ(a.f6, b.f6);
}

TEST(CornerOrder, AnyPermutationGivesFig2Order)
{
  const fvs::features::QuadCorners upright{ Eigen::Vector2d(10, 10), Eigen::Vector2d(50, 12), Eigen::Vector2d(9, 48),
                                            Eigen::Vector2d(52, 51) };
  std::array<int, 4> perm{ 0, 1, 2, 3 };
  do
  {
    fvs::features::QuadCorners shuffled;
    for (std::size_t i = 0; i < 4; ++i)
      shuffled[i] = upright[perm[i]];
    const auto ordered = fvs::features::orderCorners(shuffled);
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_EQ(ordered[i], upright[i]);
  } while (std::next_permutation(perm.begin(), perm.end()));
}

class InvalidImageTest : public FeaturesTest
{
protected:
  void expectInvalid(const cv::Mat& image, const std::string& reason)
  {
    const QuadFeatures f = extractor_.extract(image);
    EXPECT_FALSE(f.valid);
    EXPECT_EQ(f.reason.rfind(reason, 0), 0u) << f.reason;
    for (double v : { f.f1, f.f2, f.f3, f.f4, f.f5, f.f6, f.f4_inverse, f.f5_inverse })
      EXPECT_FALSE(std::isnan(v));
  }
  cv::Mat dark() const { return cv::Mat(k_.height, k_.width, CV_8UC1, cv::Scalar(20)); }
};

TEST_F(InvalidImageTest, DarkImageHasNoBlob)
{
  expectInvalid(dark(), "no_blob");
}

TEST_F(InvalidImageTest, EmptyImageIsRejected)
{
  expectInvalid(cv::Mat(), "empty_image");
  expectInvalid(cv::Mat(480, 640, CV_16UC1, cv::Scalar(0)), "empty_image");
}

TEST_F(InvalidImageTest, ImagesTooSmallOrTooThinForASquareAreNoBlobAndNeverThrow)
{
  // Smaller than the decimation, a line, a column, a few pixels: no view of a square, and no
  // exception out of OpenCV (a 1 x 1 image used to end the process in cv::resize).
  for (const cv::Size size : { cv::Size(1, 1), cv::Size(2, 2), cv::Size(3, 5), cv::Size(5, 3), cv::Size(100000, 1),
                               cv::Size(1, 100000), cv::Size(7, 7), cv::Size(15, 11) })
  {
    SCOPED_TRACE(std::to_string(size.width) + " x " + std::to_string(size.height));
    cv::Mat bright(size, CV_8UC1, cv::Scalar(20));
    bright(cv::Rect(size.width / 3, size.height / 3, std::max(1, size.width / 3), std::max(1, size.height / 3))) = 235;
    EXPECT_NO_THROW(expectInvalid(bright, "no_blob"));
  }
  // With a decimation larger than the image, a square it can hold is still found.
  QuadDetectorConfig coarse;
  coarse.decimation = 8;
  coarse.min_area = 20.0;
  cv::Mat small(30, 30, CV_8UC1, cv::Scalar(20));
  small(cv::Rect(10, 10, 10, 10)) = 235;
  const QuadFeatures f = FeatureExtractor(coarse, k_).extract(small);
  EXPECT_TRUE(f.valid) << f.reason;
}

TEST_F(InvalidImageTest, SquareCutByBorder)
{
  SquarePose pose;
  pose.centre = Eigen::Vector3d(0.115, 0.0, 0.25);  // right edge beyond the image
  expectInvalid(renderSquare(pose, k_), "cut_by_border");
}

TEST_F(InvalidImageTest, DiscAndTriangleAreNotQuadrilaterals)
{
  cv::Mat disc = dark();
  cv::circle(disc, cv::Point(320, 240), 60, cv::Scalar(235), cv::FILLED, cv::LINE_AA);
  expectInvalid(disc, "not_quadrilateral");
  cv::Mat triangle = dark();
  const std::vector<cv::Point> t{ { 250, 300 }, { 390, 300 }, { 320, 170 } };
  cv::fillConvexPoly(triangle, t, cv::Scalar(235), cv::LINE_AA);
  expectInvalid(triangle, "not_quadrilateral");
}

TEST_F(InvalidImageTest, TwoSimilarSquaresAreAmbiguous)
{
  cv::Mat two = dark();
  cv::rectangle(two, cv::Rect(100, 150, 100, 100), cv::Scalar(235), cv::FILLED);
  cv::rectangle(two, cv::Rect(400, 150, 90, 90), cv::Scalar(235), cv::FILLED);
  expectInvalid(two, "ambiguous");
}

TEST_F(InvalidImageTest, SmallSpeckBesideTheSquareIsIgnored)
{
  cv::Mat image = renderSquare(SquarePose(), k_);
  cv::rectangle(image, cv::Rect(30, 30, 6, 6), cv::Scalar(235), cv::FILLED);
  EXPECT_TRUE(extractor_.extract(image).valid);
}

}  // namespace

TEST_F(FeaturesTest, AnotherCameraMeasuredInTheReferenceCamerasPixelsGivesTheReferenceFeatures)
{
  // Issue 23: the same view through cameras of 600 and 1000 px, fx != fy and an off-centre
  // principal point, measured in the pixels of the paper's camera (the tables'), gives the
  // features the paper's camera measures, within the detector's subpixel noise scaled by the
  // cameras' resolution; and the features record the reference intrinsics.
  const auto other = [](double fx, double fy, double cx, double cy, int w, int h) {
    fvs::CameraIntrinsics k;
    k.fx = fx;
    k.fy = fy;
    k.cx = cx;
    k.cy = cy;
    k.width = w;
    k.height = h;
    return k;
  };
  for (const fvs::CameraIntrinsics& camera : { other(600, 600, 319.5, 239.5, 640, 480), other(1000, 1000, 639.5, 359.5, 1280, 720),
                                               other(750, 800, 300.0, 260.0, 640, 480) })
  {
    const FeatureExtractor rescaled(fvs::features::QuadDetectorConfig(), camera, k_);
    for (int i = 0; i < 20; ++i)
    {
      SquarePose pose = randomPose();
      pose.centre *= 1.25;  // farther, so that the 1000 px camera sees the square whole too
      const QuadFeatures reference = extract(pose);
      const QuadFeatures f = rescaled.extract(renderSquare(pose, camera));
      ASSERT_TRUE(reference.valid && f.valid) << reference.reason << f.reason;
      EXPECT_EQ(f.fx, k_.fx);
      EXPECT_EQ(f.cy, k_.cy);
      EXPECT_NEAR(f.f1, reference.f1, 0.15) << "fx " << camera.fx << " pose " << i;
      EXPECT_NEAR(f.f2, reference.f2, 0.15) << "fx " << camera.fx << " pose " << i;
      EXPECT_NEAR(f.f3, reference.f3, 0.01 * reference.f3) << "fx " << camera.fx << " pose " << i;
      EXPECT_NEAR(f.f6, reference.f6, 0.2 * kDeg);
      EXPECT_NEAR(f.f4_inverse, reference.f4_inverse, 0.02);
    }
  }
  // The metric can fail: the same corners measured in the camera's own pixels differ.
  const fvs::CameraIntrinsics wide = other(600, 600, 319.5, 239.5, 640, 480);
  const SquarePose pose = randomPose();
  const QuadFeatures own = FeatureExtractor(fvs::features::QuadDetectorConfig(), wide).extract(renderSquare(pose, wide));
  EXPECT_GT(std::abs(own.f3 - extract(pose).f3), 0.2 * extract(pose).f3);
}

TEST_F(FeaturesTest, ACameraTooCoarseForTheTablesIsRefusedNamingBoth)
{
  fvs::CameraIntrinsics coarse = k_;
  coarse.fx = coarse.fy = 350.0;
  try
  {
    FeatureExtractor(fvs::features::QuadDetectorConfig(), coarse, k_);
    ADD_FAILURE() << "a camera of 350 px accepted for tables of 750 px";
  }
  catch (const std::invalid_argument& e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("fx 350"), std::string::npos) << m;
    EXPECT_NE(m.find("fx 750"), std::string::npos) << m;
    EXPECT_NE(m.find("too coarse"), std::string::npos) << m;
  }
  coarse.fx = coarse.fy = 380.0;  // just above half
  EXPECT_NO_THROW(FeatureExtractor(fvs::features::QuadDetectorConfig(), coarse, k_));
  // Corners there and back are where they were.
  const fvs::features::QuadCorners c = { Eigen::Vector2d(10, 20), Eigen::Vector2d(300, 25), Eigen::Vector2d(12, 400),
                                         Eigen::Vector2d(610, 470) };
  const fvs::features::QuadCorners back =
      fvs::features::toReferencePixels(fvs::features::toReferencePixels(c, coarse, k_), k_, coarse);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_LT((back[i] - c[i]).norm(), 1e-9);
}
