// features::FeatureTracker: the square searched near where it was gives the features of a search
// of the whole image, and the whole image is searched again whenever the track cannot be trusted.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "../support/paper_rig.h"

namespace fuzzy_visual_servo
{
namespace
{
class FeatureTrackerTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    rig = test_support::makePaperRig();
  }

  static void expectSameFeatures(const features::QuadFeatures& tracked, const features::QuadFeatures& whole)
  {
    ASSERT_EQ(tracked.valid, whole.valid) << tracked.reason << " / " << whole.reason;
    if (!whole.valid)
      return;
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_LT((tracked.corners[i] - whole.corners[i]).norm(), 0.02) << "corner " << i + 1;
    EXPECT_NEAR(tracked.f3, whole.f3, 2e-4 * whole.f3);
  }

  std::unique_ptr<experiments::ExperimentRig> rig;
};

TEST_F(FeatureTrackerTest, TrackedFeaturesAreThoseOfTheWholeImageAlongAMove)
{
  // The camera flies from A4 to T (a linear move: full speed, then braking); every image is
  // measured both ways.
  const Eigen::Vector3d a4 = rig->scenario().points.test_starts.back();
  rig->placeCamera(a4, 0.0);
  rig->simulator().startLinearMove(rig->scenario().points.target);
  for (int i = 0; i < 40; ++i)
  {
    const experiments::Observation o = rig->observe();
    SCOPED_TRACE("image " + std::to_string(i + 1));
    expectSameFeatures(o.features, rig->extractor().extract(o.sample.image));
  }
  EXPECT_EQ(rig->tracker().counts().full_frame, 1u);  // the first image only
  EXPECT_EQ(rig->tracker().counts().tracked, 39u);
}

TEST_F(FeatureTrackerTest, AJumpALostSquareAndAReplacedImageAreSearchedWhole)
{
  features::FeatureTracker tracker(features::QuadDetectorConfig(), rig->extractor().intrinsics());
  rig->placeCamera(rig->scenario().points.target, 0.0);
  const cv::Mat at_t = rig->simulator().renderImage();
  rig->placeCamera(rig->scenario().points.target + Eigen::Vector3d(0.0, 0.03, 0.0), 0.1);
  const cv::Mat aside = rig->simulator().renderImage();  // the square far from where it was
  const cv::Mat dark(at_t.size(), CV_8UC1, cv::Scalar(20));

  expectSameFeatures(tracker.extract(at_t), rig->extractor().extract(at_t));
  expectSameFeatures(tracker.extract(at_t), rig->extractor().extract(at_t));
  EXPECT_EQ(tracker.counts().tracked, 1u);
  // The square left the window: searched whole, and found.
  expectSameFeatures(tracker.extract(aside), rig->extractor().extract(aside));
  EXPECT_EQ(tracker.counts().full_frame, 2u);
  // No square: not valid, and the next image is searched whole.
  EXPECT_FALSE(tracker.extract(dark).valid);
  expectSameFeatures(tracker.extract(at_t), rig->extractor().extract(at_t));
  EXPECT_EQ(tracker.counts().full_frame, 4u);
  // A second region reaching into the window may be larger outside it: the whole image decides
  // (here: as large as the square, ambiguous).
  cv::Mat two = at_t.clone();
  const features::QuadFeatures f = rig->extractor().extract(at_t);
  const cv::Point c(int(f.centre.x()), int(f.centre.y()));
  const int side = int(std::sqrt(f.f3));
  cv::rectangle(two, cv::Rect(c.x + side / 2 + 8, c.y - side / 2, side, side), cv::Scalar(255), cv::FILLED);
  EXPECT_FALSE(rig->extractor().extract(two).valid);
  expectSameFeatures(tracker.extract(two), rig->extractor().extract(two));
  EXPECT_EQ(tracker.counts().full_frame, 5u);
  // Switched off, every image is searched whole.
  tracker.setEnabled(false);
  tracker.extract(at_t);
  tracker.extract(at_t);
  EXPECT_EQ(tracker.counts().full_frame, 7u);
}

TEST_F(FeatureTrackerTest, ImagesThatAreNotConsecutiveAreSearchedWhole)
{
  // The rule both the nodelet (stamps) and the headless rig (sim times) apply: a time that goes
  // back or stands still, or a gap more than 2.5 times the one before, drops the track.
  features::FeatureTracker tracker(features::QuadDetectorConfig(), rig->extractor().intrinsics());
  rig->placeCamera(rig->scenario().points.target, 0.0);
  const cv::Mat at_t = rig->simulator().renderImage();
  const std::vector<std::pair<double, bool>> times = {
    { 0.16, false }, { 0.32, true }, { 0.48, true }, { 0.80, true },  // one image missed: twice the gap
    { 1.12, true },  { 2.50, false },                                  // a reset's jump
    { 2.66, true },  { 2.66, false },                                  // the same stamp again
    { 2.50, false }, { 2.66, true },                                   // back in time, then on
  };
  for (const auto& [time, tracked] : times)
  {
    const std::size_t before = tracker.counts().tracked;
    ASSERT_TRUE(tracker.extract(at_t, time).valid);
    EXPECT_EQ(tracker.counts().tracked - before, tracked ? 1u : 0u) << "t = " << time;
  }
}

TEST_F(FeatureTrackerTest, NoImageEndsTheTracker)
{
  features::FeatureTracker tracker(features::QuadDetectorConfig(), rig->extractor().intrinsics());
  rig->placeCamera(rig->scenario().points.target, 0.0);
  const cv::Mat at_t = rig->simulator().renderImage();
  ASSERT_TRUE(tracker.extract(at_t).valid);
  for (const cv::Mat& bad : { cv::Mat(), cv::Mat(1, 1, CV_8UC1, cv::Scalar(255)), cv::Mat(3, 5, CV_16UC1),
                              cv::Mat(at_t.rows, at_t.cols, CV_8UC1, cv::Scalar(255)) })
  {
    EXPECT_FALSE(tracker.extract(bad).valid);
    ASSERT_TRUE(tracker.extract(at_t).valid);  // and the track is found again
  }
}

}  // namespace
}  // namespace fuzzy_visual_servo
