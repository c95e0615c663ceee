// Fuzzy pose estimation (paper §2, §4): tables calibrated by the paper's sweeps on rendered
// views, then estimates on other, noisy views against the truth.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "fuzzy_visual_servo/estimation/calibration.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "render_support.h"

namespace fvs = fuzzy_visual_servo;
using fvs::estimation::FuzzyPoseEstimator;
using fvs::test::SquarePose;

namespace
{
constexpr double kDeg = M_PI / 180.0;
constexpr double kTargetDistance = 0.247;  // T is 24.7 cm in front of the square

class EstimationTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    const fvs::features::FeatureExtractor extractor(fvs::features::QuadDetectorConfig(), k_);
    const auto view = [extractor](const SquarePose& pose) { return extractor.extract(fvs::test::renderSquare(pose, k_)); };
    fvs::io::Provenance provenance;
    provenance.tool = "test_estimation";
    provenance.scenario = "rendered views";
    provenance.date = "2000-01-01";
    fvs::estimation::AngleSweep sweep;
    sweep.frames = 1;
    fvs::estimation::RangeSweep range;
    range.frames = 1;
    range.sample_step = 0.005;
    auto yaw = fvs::estimation::calibrateYawTable(
        [&](double yaw) {
          SquarePose p;
          p.centre.z() = kTargetDistance;
          p.yaw = yaw;
          return view(p);
        },
        sweep, provenance);
    auto pitch = fvs::estimation::calibratePitchTable(
        [&](double pitch) {
          SquarePose p;
          p.centre.z() = kTargetDistance;
          p.pitch = pitch;
          return view(p);
        },
        sweep, provenance);
    auto range_table = fvs::estimation::calibrateRangeTable(
        [&](double z) {
          SquarePose p;
          p.centre.z() = z;
          return view(p);
        },
        range, provenance);
    tables_ = std::make_shared<fvs::estimation::EstimatorTables>(
        fvs::estimation::EstimatorTables{ std::move(yaw), std::move(pitch), std::move(range_table) });
  }

  static fvs::CameraIntrinsics k_;
  static std::shared_ptr<const fvs::estimation::EstimatorTables> tables_;
  FuzzyPoseEstimator estimator_{ tables_, fvs::estimation::EstimatorParameters() };
  fvs::features::FeatureExtractor extractor_{ fvs::features::QuadDetectorConfig(), k_ };
};
fvs::CameraIntrinsics EstimationTest::k_ = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
std::shared_ptr<const fvs::estimation::EstimatorTables> EstimationTest::tables_;

double median(std::vector<double> v)
{
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST_F(EstimationTest, YawSweepGivesThePapersElevenRules)
{
  EXPECT_EQ(tables_->yaw.table.size(), 11u);
  EXPECT_EQ(tables_->pitch.table.size(), 11u);
  EXPECT_EQ(tables_->range.table.size(), std::size_t(fvs::estimation::RangeSweep().rules));
}

TEST_F(EstimationTest, EstimatesMeetAccuracyGoalsOnNoisyOffAxisViews)
{
  std::mt19937 rng(3);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<double> yaw_errors, range_errors;
  for (int i = 0; i < 80; ++i)
  {
    SquarePose pose;
    const double z = uniform(0.15, 0.35);
    pose.centre = Eigen::Vector3d(uniform(-0.15, 0.15) * z, uniform(-0.1, 0.1) * z, z);
    pose.yaw = uniform(-20.0, 20.0) * kDeg;
    fvs::test::RenderOptions o;
    o.noise_sigma = 2.0;
    o.seed = 10 + i;
    const auto e = estimator_.estimate(extractor_.extract(fvs::test::renderSquare(pose, k_, o)));
    ASSERT_TRUE(e.valid) << e.reason;
    yaw_errors.push_back(std::abs(e.beta - pose.yaw));
    range_errors.push_back(std::abs(e.z / z - 1.0));
  }
  EXPECT_LE(median(yaw_errors), 0.5 * kDeg);
  EXPECT_LE(median(range_errors), 0.01);
}

TEST_F(EstimationTest, GazeAnglesAreTheAnglesToTheCentre)
{
  SquarePose pose;
  pose.centre = Eigen::Vector3d(0.03, -0.02, 0.25);
  const auto e = estimator_.estimate(extractor_.extract(fvs::test::renderSquare(pose, k_)));
  ASSERT_TRUE(e.valid);
  // Eq. (14), (15): the angles of the line of sight to the square's centre.
  EXPECT_NEAR(e.g_beta, std::atan(0.03 / 0.25), 1e-3);
  EXPECT_NEAR(e.g_alpha, std::atan(-0.02 / 0.25), 1e-3);
}

TEST_F(EstimationTest, SizeCorrectionUndoesForeshortening)
{
  SquarePose straight, yawed;
  straight.centre.z() = yawed.centre.z() = 0.25;
  yawed.yaw = 20 * kDeg;
  const auto a = estimator_.estimate(extractor_.extract(fvs::test::renderSquare(straight, k_)));
  const auto b = estimator_.estimate(extractor_.extract(fvs::test::renderSquare(yawed, k_)));
  ASSERT_TRUE(a.valid && b.valid);
  // Eq. (17): F3 falls with cos(beta); F3_hat does not.
  EXPECT_NEAR(b.f3_hat / a.f3_hat, 1.0, 0.01);
  EXPECT_NEAR(b.z, a.z, 0.0025);
}

TEST_F(EstimationTest, InvalidFeaturesGiveInvalidEstimate)
{
  fvs::features::QuadFeatures f;
  f.reason = "no_blob: dark";
  const auto e = estimator_.estimate(f);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.reason, "no_blob: dark");
}

TEST_F(EstimationTest, TablesWithWrongVariablesAreRefused)
{
  auto swapped = std::make_shared<fvs::estimation::EstimatorTables>(*tables_);
  std::swap(swapped->yaw, swapped->pitch);
  EXPECT_THROW(FuzzyPoseEstimator(swapped, fvs::estimation::EstimatorParameters()), std::invalid_argument);
}

TEST_F(EstimationTest, TablesOutsideTheirPhysicalRangeAreRefusedNamingTheField)
{
  // A yaw table whose outputs parse but are no angle (+-1e308) used to be accepted.
  const auto refusal = [&](const std::function<void(fvs::estimation::EstimatorTables&)>& edit) {
    fvs::estimation::EstimatorTables t = *tables_;
    edit(t);
    try
    {
      fvs::estimation::checkEstimatorTables(t, "tables");
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  const auto message = refusal([](auto& t) { t.yaw.table.setOutput(3, 1e308); });
  EXPECT_NE(message.find("(yaw): output.values[3]"), std::string::npos) << message;
  EXPECT_NE(refusal([](auto& t) { t.pitch.table.setOutput(0, -2.0); }).find("(pitch): output.values[0]"),
            std::string::npos);
  EXPECT_NE(refusal([](auto& t) { t.range.table.setOutput(1, 50.0); }).find("(range): output.values[1]"),
            std::string::npos);
  // A range table whose distance does not fall as the area grows cannot be inverted.
  const std::string flat = refusal([](auto& t) { t.range.table.setOutput(1, t.range.table.outputs()[0]); });
  EXPECT_NE(flat.find("must fall strictly"), std::string::npos) << flat;
  EXPECT_EQ(refusal([](auto&) {}), "");
}

TEST(Calibration, NonMonotoneFeatureIsRejectedNamingTheAngle)
{
  fvs::features::QuadFeatures flat;
  flat.valid = true;
  flat.f4 = 1000.0;  // the same input at every angle: no table can invert it
  fvs::estimation::AngleSweep sweep;
  sweep.frames = 1;
  EXPECT_THROW(fvs::estimation::calibrateYawTable([&](double) { return flat; }, sweep, {}), std::runtime_error);
}

}  // namespace
