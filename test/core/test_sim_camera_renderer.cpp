#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/features/quad_detector.h"
#include "fuzzy_visual_servo/sim/camera_renderer.h"
#include "fuzzy_visual_servo/sim/polygon_rasterizer.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr double EPS = 0.05;  ///< corner tolerance [px]

struct SquareView
{
  Eigen::Matrix3d rotation;     ///< square frame -> optical frame
  Eigen::Vector3d centre;       ///< [m], optical frame
  double side = 0.04;           ///< [m]

  /// Corners in the square's own frame, cyclic order.
  std::vector<Eigen::Vector3d> local() const
  {
    const double h = 0.5 * side;
    return { { -h, -h, 0.0 }, { h, -h, 0.0 }, { h, h, 0.0 }, { -h, h, 0.0 } };
  }
  std::vector<Eigen::Vector3d> inCamera() const
  {
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : local())
      out.push_back(rotation * p + centre);
    return out;
  }
};

class CameraRendererTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    intrinsics_ = CameraIntrinsics::fromSensor(0.0075, 0.0064, 0.0048, 640, 480);
    clean_.noise_sigma = 0.0;
    const auto view = [](double yaw, double pitch, double roll, Eigen::Vector3d centre) {
      SquareView v;
      v.rotation = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                       .toRotationMatrix();
      v.centre = centre;
      return v;
    };
    views_.push_back(view(0.35, 0.17, 0.26, { 0.01, -0.005, 0.25 }));
    views_.push_back(view(-0.4, -0.2, -0.5, { -0.03, 0.02, 0.20 }));
    views_.push_back(view(0.1, 0.3, 0.7, { 0.02, 0.01, 0.35 }));
  }

  /// Reference projection of a view's corners with OpenCV, independent of the renderer.
  std::vector<Eigen::Vector2d> projectWithOpenCv(const SquareView& view) const
  {
    std::vector<cv::Point3d> object;
    for (const auto& p : view.local())
      object.emplace_back(p.x(), p.y(), p.z());
    cv::Mat r, rvec;
    cv::eigen2cv(view.rotation, r);
    cv::Rodrigues(r, rvec);
    const cv::Mat tvec = (cv::Mat_<double>(3, 1) << view.centre.x(), view.centre.y(), view.centre.z());
    const cv::Mat k = (cv::Mat_<double>(3, 3) << intrinsics_.fx, 0, intrinsics_.cx, 0, intrinsics_.fy,
                       intrinsics_.cy, 0, 0, 1);
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, rvec, tvec, k, cv::noArray(), image);
    std::vector<Eigen::Vector2d> out;
    for (const auto& p : image)
      out.emplace_back(p.x, p.y);
    return out;
  }

  /// Coverage fraction per pixel recovered from a noise-free image.
  cv::Mat coverageOf(const cv::Mat& image) const
  {
    cv::Mat c;
    image.convertTo(c, CV_64FC1, 1.0 / (clean_.foreground - clean_.background),
                    -clean_.background / (clean_.foreground - clean_.background));
    return c;
  }

  /// Fits each edge as a line through sub-pixel edge positions measured from the image alone and
  /// intersects neighbouring edges. In one pixel row (or column) the covered area inside a short
  /// window straddling a straight edge is the window's far end minus the edge position at the
  /// row centre, so each row gives an exact edge sample. `guess` only picks the windows.
  std::vector<Eigen::Vector2d> cornersFromImage(const cv::Mat& coverage, const std::vector<Eigen::Vector2d>& guess) const
  {
    constexpr int kHalfWindow = 3;
    constexpr double kCornerMargin = 6.0;
    const std::size_t n = guess.size();
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& g : guess)
      centroid += g / n;
    std::vector<Eigen::Vector3d> lines;  // a x + b y + c = 0
    for (std::size_t i = 0; i < n; ++i)
    {
      const Eigen::Vector2d a = guess[i], b = guess[(i + 1) % n], d = b - a;
      const bool steep = std::fabs(d.y()) > std::fabs(d.x());
      // Along the edge's major axis t, the edge position s(t) along the minor axis.
      const double t0 = steep ? std::min(a.y(), b.y()) : std::min(a.x(), b.x());
      const double t1 = steep ? std::max(a.y(), b.y()) : std::max(a.x(), b.x());
      Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
      Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
      for (int t = static_cast<int>(std::ceil(t0 + kCornerMargin)); t <= static_cast<int>(t1 - kCornerMargin); ++t)
      {
        const double s_guess = steep ? a.x() + (t - a.y()) / d.y() * d.x() : a.y() + (t - a.x()) / d.x() * d.y();
        const int lo = static_cast<int>(std::lround(s_guess)) - kHalfWindow;
        const int hi = lo + 2 * kHalfWindow;
        double covered = 0.0;
        for (int s = lo; s <= hi; ++s)
          covered += steep ? coverage.at<double>(t, s) : coverage.at<double>(s, t);
        const bool inside_above = (steep ? centroid.x() : centroid.y()) > s_guess;
        const double s_edge = inside_above ? (hi + 0.5) - covered : (lo - 0.5) + covered;
        // Least squares s = p + q t.
        normal += (Eigen::Matrix2d() << 1.0, t, t, double(t) * t).finished();
        rhs += Eigen::Vector2d(s_edge, s_edge * t);
      }
      const Eigen::Vector2d pq = normal.ldlt().solve(rhs);
      // steep: x = p + q y  ->  x - q y - p = 0;  shallow: y = p + q x  ->  q x - y + p = 0.
      lines.push_back(steep ? Eigen::Vector3d(1.0, -pq.y(), -pq.x()) : Eigen::Vector3d(pq.y(), -1.0, pq.x()));
    }
    std::vector<Eigen::Vector2d> corners;
    for (std::size_t i = 0; i < n; ++i)
    {
      const Eigen::Vector3d p = lines[(i + n - 1) % n].cross(lines[i]);
      corners.emplace_back(p.x() / p.z(), p.y() / p.z());
    }
    return corners;
  }

  CameraIntrinsics intrinsics_;
  RenderSettings clean_;
  std::vector<SquareView> views_;
};

TEST_F(CameraRendererTest, RenderedCornersMatchProjectPoints)
{
  CameraRenderer renderer(intrinsics_, clean_, 1);
  for (const auto& view : views_)
  {
    const auto expected = projectWithOpenCv(view);
    const auto found = cornersFromImage(coverageOf(renderer.render(view.inCamera())), expected);
    for (std::size_t i = 0; i < expected.size(); ++i)
      EXPECT_LT((found[i] - expected[i]).norm(), EPS) << "corner " << i;
  }
}

TEST_F(CameraRendererTest, ADistortedRenderUndistortedAtTheCornersIsThePinholeRender)
{
  // Issue 23: a lens with k1 = -0.3 (config/scenario_distorted_camera.yaml) bows the square's
  // edges; the detector told the lens fits them straight in the pinhole's pixels, and its
  // corners, undistorted, are the pinhole render's to 0.05 px, on the views of the test and one
  // far off-centre. Without the lens they are pixels away, and with the corners alone undistorted
  // more than 0.1 px (the metric can fail).
  LensDistortion lens;
  lens.coefficients = { -0.3, 0.0, 0.0, 0.0, 0.0 };
  CameraRenderer pinhole(intrinsics_, clean_, 1);
  CameraRenderer through_lens(intrinsics_, clean_, 1, lens);
  const features::QuadDetector detector;
  const std::optional<Lens> model = lensOf(intrinsics_, lens);
  ASSERT_TRUE(model);
  features::QuadDetector lens_detector;
  lens_detector.setLens(model);
  std::vector<SquareView> views = views_;
  SquareView corner_view = views_.front();
  corner_view.centre = Eigen::Vector3d(0.075, 0.05, 0.3);  // towards the image's bottom-right corner
  views.push_back(corner_view);
  double largest_raw = 0.0, largest_corners_only = 0.0;
  for (std::size_t v = 0; v < views.size(); ++v)
  {
    const features::QuadDetection ideal = detector.detect(pinhole.render(views[v].inCamera()));
    const cv::Mat image = through_lens.render(views[v].inCamera());
    const features::QuadDetection bowed = lens_detector.detect(image);
    const features::QuadDetection straight = detector.detect(image);  // edges fitted as if straight
    ASSERT_TRUE(ideal.ok()) << "view " << v << ": " << ideal.reason;
    ASSERT_TRUE(bowed.ok()) << "view " << v << ": " << bowed.reason;
    ASSERT_TRUE(straight.ok()) << "view " << v << ": " << straight.reason;
    const std::vector<Eigen::Vector2d> undistorted =
        model->undistort(std::vector<Eigen::Vector2d>(bowed.corners.begin(), bowed.corners.end()));
    const std::vector<Eigen::Vector2d> corners_only =
        model->undistort(std::vector<Eigen::Vector2d>(straight.corners.begin(), straight.corners.end()));
    for (std::size_t i = 0; i < 4; ++i)
    {
      largest_corners_only = std::max(largest_corners_only, (corners_only[i] - ideal.corners[i]).norm());
      EXPECT_LT((undistorted[i] - ideal.corners[i]).norm(), EPS) << "view " << v << ", corner " << i << ": "
                                                                  << (undistorted[i] - ideal.corners[i]).transpose();
      largest_raw = std::max(largest_raw, (bowed.corners[i] - ideal.corners[i]).norm());
    }
  }
  EXPECT_GT(largest_raw, 1.0) << "the lens must move the corners for the test to mean anything";
  // Undistorting the corners of edges fitted straight is not enough: the bow biases the fit.
  EXPECT_GT(largest_corners_only, 0.1);
  EXPECT_FALSE(lensOf(intrinsics_, LensDistortion()));  // a pinhole: no lens
}

TEST(LensUndistortion, IsOpenCvsUndistortPointsAndDistortIsItsInverse)
{
  // Lens::undistort writes out cv::undistortPoints' fixed point for speed (docs: bench_features);
  // on a grid over a raw 640 x 480 camera with every coefficient set and P != K, it is OpenCV's
  // (iterated to 1e-12) within 1e-6 px, and distort() takes it back to the raw pixel.
  CameraIntrinsics raw = CameraIntrinsics::fromSensor(0.0075, 0.0064, 0.0048, 640, 480);
  raw.fx = 800.0;
  raw.fy = 790.0;
  raw.cx = 330.0;
  CameraIntrinsics rectified = CameraIntrinsics::fromSensor(0.0075, 0.0064, 0.0048, 640, 480);
  LensDistortion d;
  d.coefficients = { -0.3, 0.1, 0.001, -0.001, 0.02 };
  const Lens lens(raw, d, rectified);
  std::vector<Eigen::Vector2d> grid;
  std::vector<cv::Point2d> in, out;
  for (int v = 0; v < 480; v += 40)
    for (int u = 0; u < 640; u += 40)
    {
      grid.emplace_back(u, v);
      in.emplace_back(u, v);
    }
  const cv::Matx33d k(raw.fx, 0.0, raw.cx, 0.0, raw.fy, raw.cy, 0.0, 0.0, 1.0);
  const cv::Matx33d p(rectified.fx, 0.0, rectified.cx, 0.0, rectified.fy, rectified.cy, 0.0, 0.0, 1.0);
  cv::undistortPoints(in, out, k, std::vector<double>(d.coefficients.begin(), d.coefficients.end()), cv::noArray(), p,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15));
  const std::vector<Eigen::Vector2d> ours = lens.undistort(grid);
  ASSERT_EQ(ours.size(), grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i)
  {
    EXPECT_LT((ours[i] - Eigen::Vector2d(out[i].x, out[i].y)).norm(), 1e-6) << grid[i].transpose();
    EXPECT_LT((lens.distort(ours[i]) - grid[i]).norm(), 1e-6) << grid[i].transpose();
  }
}

TEST_F(CameraRendererTest, ALensThatFoldsTheImageIsRefused)
{
  LensDistortion lens;
  lens.coefficients = { -1.5, 0.0, 0.0, 0.0, 0.0 };  // r (1 - 1.5 r^2) turns back at r = 0.47
  try
  {
    CameraRenderer renderer(intrinsics_, clean_, 1, lens);
    FAIL() << "a lens that folds the image was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("k1 -1.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("folds"), std::string::npos) << e.what();
  }
  lens.coefficients = { 0.0, 0.0, std::nan(""), 0.0, 0.0 };
  EXPECT_THROW(CameraRenderer(intrinsics_, clean_, 1, lens), std::invalid_argument);
}

TEST_F(CameraRendererTest, CoverageAreaAndCentroidMatchTheExactPolygon)
{
  CameraRenderer renderer(intrinsics_, clean_, 1);
  for (const auto& view : views_)
  {
    const auto corners = projectWithOpenCv(view);
    const cv::Mat coverage = coverageOf(renderer.render(view.inCamera()));
    double area = 0.0;
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();
    for (int v = 0; v < coverage.rows; ++v)
      for (int u = 0; u < coverage.cols; ++u)
      {
        area += coverage.at<double>(v, u);
        moment += coverage.at<double>(v, u) * Eigen::Vector2d(u, v);
      }
    // Polygon centroid from the shoelace decomposition.
    double twice_area = 0.0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < corners.size(); ++i)
    {
      const Eigen::Vector2d& a = corners[i];
      const Eigen::Vector2d& b = corners[(i + 1) % corners.size()];
      const double cross = a.x() * b.y() - b.x() * a.y();
      twice_area += cross;
      centroid += (a + b) * cross;
    }
    centroid /= 3.0 * twice_area;
    EXPECT_NEAR(area, polygonArea(corners), 1e-3 * area);
    EXPECT_LT((moment / area - centroid).norm(), 0.01);
  }
}

TEST_F(CameraRendererTest, AreaScalesWithInverseSquareOfDepth)
{
  CameraRenderer renderer(intrinsics_, clean_, 1);
  SquareView near_view;
  near_view.rotation.setIdentity();
  near_view.centre = Eigen::Vector3d(0.0, 0.0, 0.2);
  SquareView far_view = near_view;
  far_view.centre.z() = 0.4;
  const double near_area = cv::sum(coverageOf(renderer.render(near_view.inCamera())))[0];
  const double far_area = cv::sum(coverageOf(renderer.render(far_view.inCamera())))[0];
  EXPECT_NEAR(near_area / far_area, 4.0, 4.0 * 1e-3);
}

TEST_F(CameraRendererTest, SameSeedGivesIdenticalImages)
{
  CameraRenderer first(intrinsics_, RenderSettings(), 42);
  CameraRenderer second(intrinsics_, RenderSettings(), 42);
  CameraRenderer other(intrinsics_, RenderSettings(), 43);
  for (const auto& view : views_)
  {
    const cv::Mat a = first.render(view.inCamera());
    const cv::Mat b = second.render(view.inCamera());
    const cv::Mat c = other.render(view.inCamera());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  }
}

TEST_F(CameraRendererTest, ReseedRestartsTheNoiseSequence)
{
  CameraRenderer renderer(intrinsics_, RenderSettings(), 5);
  const cv::Mat first = renderer.render(views_[0].inCamera());
  renderer.render(views_[1].inCamera());
  renderer.reseed(9);
  renderer.render(views_[1].inCamera());
  renderer.reseed(5);
  const cv::Mat again = renderer.render(views_[0].inCamera());
  EXPECT_EQ(cv::norm(first, again, cv::NORM_INF), 0.0);
}

TEST_F(CameraRendererTest, ConsecutiveFramesGetDifferentNoise)
{
  CameraRenderer renderer(intrinsics_, RenderSettings(), 5);
  const cv::Mat a = renderer.render(views_[0].inCamera());
  const cv::Mat b = renderer.render(views_[0].inCamera());
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1) / a.total(), 0.5);
}

TEST_F(CameraRendererTest, NothingIsDrawnBehindTheCamera)
{
  CameraRenderer clean(intrinsics_, clean_, 1);
  SquareView behind = views_[0];
  behind.centre.z() = -0.25;
  const cv::Mat image = clean.render(behind.inCamera());
  EXPECT_EQ(cv::countNonZero(image != static_cast<int>(clean_.background)), 0);

  CameraRenderer noisy(intrinsics_, RenderSettings(), 3);
  CameraRenderer twin(intrinsics_, RenderSettings(), 3);
  EXPECT_EQ(cv::norm(noisy.render(behind.inCamera()), twin.render({}), cv::NORM_INF), 0.0);
}

TEST_F(CameraRendererTest, PolygonCrossingTheCameraPlaneIsClippedAtTheNearPlane)
{
  CameraRenderer renderer(intrinsics_, clean_, 1);
  // A floor-like quad below the camera that runs from behind it to 1 m ahead.
  const std::vector<Eigen::Vector3d> corners{ { -0.1, 0.05, -0.5 }, { 0.1, 0.05, -0.5 }, { 0.1, 0.05, 1.0 },
                                              { -0.1, 0.05, 1.0 } };
  const auto clipped = renderer.projectClipped(corners);
  ASSERT_GE(clipped.size(), 4u);
  const cv::Mat coverage = coverageOf(renderer.render(corners));
  EXPECT_GT(cv::sum(coverage)[0], 1000.0);
  // The near image of the quad fills the bottom rows; nothing appears above the horizon.
  EXPECT_EQ(cv::countNonZero(coverage.rowRange(0, 240) > 1e-3), 0);
}

TEST_F(CameraRendererTest, NoiseHasTheRequestedStandardDeviation)
{
  RenderSettings settings;
  settings.noise_sigma = 4.0;
  CameraRenderer renderer(intrinsics_, settings, 11);
  cv::Scalar mean, stddev;
  cv::meanStdDev(renderer.render({}), mean, stddev);
  EXPECT_NEAR(mean[0], settings.background, 0.05);
  // Rounding to grey levels adds a variance of 1/12.
  EXPECT_NEAR(stddev[0], std::sqrt(16.0 + 1.0 / 12.0), 0.05 * settings.noise_sigma);
}

TEST_F(CameraRendererTest, BlurKeepsTheTotalIntensity)
{
  RenderSettings blurred = clean_;
  blurred.blur_sigma = 1.5;
  CameraRenderer sharp_renderer(intrinsics_, clean_, 1);
  CameraRenderer blur_renderer(intrinsics_, blurred, 1);
  const double sharp = cv::sum(coverageOf(sharp_renderer.render(views_[0].inCamera())))[0];
  const double soft = cv::sum(coverageOf(blur_renderer.render(views_[0].inCamera())))[0];
  EXPECT_NEAR(soft, sharp, 2e-3 * sharp);
}

// Issue 23, item 4: vignetting darkens toward the corners as 1 - k (r / r_corner)^2, for random
// strengths and principal points; none at the principal point.
TEST_F(CameraRendererTest, VignettingFallsOffWithTheSquaredDistanceToTheFarthestCorner)
{
  std::mt19937_64 random(23);
  std::uniform_real_distribution<double> strength(0.05, 0.9), offset(-40.0, 40.0);
  for (int i = 0; i < 8; ++i)
  {
    RenderSettings settings;
    settings.noise_sigma = 0.0;
    settings.background = 200.0;
    settings.vignetting = strength(random);
    CameraIntrinsics k = intrinsics_;
    k.cx = std::round(k.cx + offset(random));
    k.cy = std::round(k.cy + offset(random));
    CameraRenderer renderer(k, settings, 3);
    const cv::Mat image = renderer.render({});
    const double w = k.width - 1.0, h = k.height - 1.0;
    const double corner2 = std::max(std::max(k.cx * k.cx + k.cy * k.cy, (w - k.cx) * (w - k.cx) + k.cy * k.cy),
                                    std::max(k.cx * k.cx + (h - k.cy) * (h - k.cy),
                                             (w - k.cx) * (w - k.cx) + (h - k.cy) * (h - k.cy)));
    for (int trial = 0; trial < 200; ++trial)
    {
      const int u = int(random() % k.width), v = int(random() % k.height);
      const double r2 = (u - k.cx) * (u - k.cx) + (v - k.cy) * (v - k.cy);
      EXPECT_NEAR(image.at<std::uint8_t>(v, u), 200.0 * (1.0 - settings.vignetting * r2 / corner2), 0.51)
          << "k " << settings.vignetting << " at (" << u << ", " << v << ")";
    }
    EXPECT_EQ(image.at<std::uint8_t>(int(k.cy), int(k.cx)), 200);
  }
}

// Shot noise grows with the grey level as sqrt(I 255 / full_well): on flat fields of random
// levels and full wells, without read noise, the measured std dev is that (rounding adds 1/12).
TEST_F(CameraRendererTest, ShotNoiseHasTheStandardDeviationOfItsGreyLevel)
{
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> level(40.0, 220.0), well(500.0, 8000.0);
  for (int i = 0; i < 6; ++i)
  {
    RenderSettings settings;
    settings.noise_sigma = 0.0;
    settings.background = std::round(level(random));
    settings.full_well = well(random);
    CameraRenderer renderer(intrinsics_, settings, 17 + i);
    cv::Scalar mean, stddev;
    cv::meanStdDev(renderer.render({}), mean, stddev);
    const double expected = std::sqrt(settings.background * 255.0 / settings.full_well);
    EXPECT_NEAR(mean[0], settings.background, 0.1);
    EXPECT_NEAR(stddev[0], std::sqrt(expected * expected + 1.0 / 12.0), 0.03 * expected)
        << "level " << settings.background << ", full well " << settings.full_well;
  }
  // Independent of the read noise: the variances add.
  RenderSettings both;
  both.background = 100.0;
  both.noise_sigma = 3.0;
  both.full_well = 2550.0;  // shot std dev sqrt(10)
  CameraRenderer renderer(intrinsics_, both, 2);
  cv::Scalar mean, stddev;
  cv::meanStdDev(renderer.render({}), mean, stddev);
  EXPECT_NEAR(stddev[0], std::sqrt(9.0 + 10.0 + 1.0 / 12.0), 0.03 * std::sqrt(19.0));
}

TEST_F(CameraRendererTest, VignettingAndFullWellOutOfRangeAreRefused)
{
  for (double k : { -0.1, 1.0, 2.0, std::numeric_limits<double>::quiet_NaN() })
  {
    RenderSettings bad;
    bad.vignetting = k;
    EXPECT_THROW(CameraRenderer(intrinsics_, bad, 1), std::invalid_argument) << k;
  }
  for (double w : { -1.0, 0.5, 2e9, std::numeric_limits<double>::infinity() })
  {
    RenderSettings bad;
    bad.full_well = w;
    EXPECT_THROW(CameraRenderer(intrinsics_, bad, 1), std::invalid_argument) << w;
  }
}

// Issue 23, item 4: an exposure is the mean of its views. Views that agree give the instant's
// image; views of a square moving sideways keep its total light and smear its edges.
TEST_F(CameraRendererTest, AnExposureIsTheMeanOfItsViews)
{
  RenderSettings settings = clean_;
  CameraRenderer instant(intrinsics_, settings, 1), exposed(intrinsics_, settings, 1);
  const std::vector<Eigen::Vector3d> view = views_[0].inCamera();
  const cv::Mat one = instant.render(view);
  const cv::Mat same = exposed.renderExposure(std::vector<std::vector<Eigen::Vector3d>>(8, view));
  cv::Mat difference;
  cv::absdiff(one, same, difference);
  double largest = 0.0;
  cv::minMaxLoc(difference, nullptr, &largest);
  EXPECT_LE(largest, 1.0) << "eight equal views are the one view, up to rounding";

  std::vector<std::vector<Eigen::Vector3d>> moving;
  for (int k = 0; k < 8; ++k)
  {
    std::vector<Eigen::Vector3d> shifted = view;
    for (Eigen::Vector3d& c : shifted)
      c.x() += 0.0004 * k;  // 0.4 mm per view: about 1.5 px at this depth
    moving.push_back(shifted);
  }
  const cv::Mat smeared = exposed.renderExposure(moving);
  double mean_of_views = 0.0;  // the light of each view alone, averaged
  for (const std::vector<Eigen::Vector3d>& v : moving)
    mean_of_views += cv::sum(coverageOf(instant.render(v)))[0] / double(moving.size());
  EXPECT_NEAR(cv::sum(coverageOf(smeared))[0], mean_of_views, 1e-3 * mean_of_views);
  const auto partial = [&](const cv::Mat& image) {
    return cv::countNonZero((image > settings.background + 2.0) & (image < settings.foreground - 2.0));
  };
  EXPECT_GT(partial(smeared), 2 * partial(one)) << "the moving square's edges are not smeared";
  EXPECT_THROW(exposed.renderExposure({}), std::invalid_argument);
  RenderSettings bad = settings;
  bad.exposure_time = -0.001;
  EXPECT_THROW(exposed.setSettings(bad), std::invalid_argument);
}

TEST_F(CameraRendererTest, RejectsBadSettingsAndNonFiniteCorners)
{
  RenderSettings bad;
  bad.noise_sigma = -1.0;
  EXPECT_THROW(CameraRenderer(intrinsics_, bad, 1), std::invalid_argument);
  bad = RenderSettings();
  bad.blur_sigma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CameraRenderer(intrinsics_, bad, 1), std::invalid_argument);
  CameraIntrinsics empty = intrinsics_;
  empty.width = 0;
  EXPECT_THROW(CameraRenderer(empty, RenderSettings(), 1), std::invalid_argument);

  CameraRenderer renderer(intrinsics_, RenderSettings(), 1);
  bad = RenderSettings();
  bad.background = std::numeric_limits<double>::infinity();
  EXPECT_THROW(renderer.setSettings(bad), std::invalid_argument);
  auto corners = views_[0].inCamera();
  corners[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(renderer.render(corners), std::invalid_argument);
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
