// The pipeline ScaraSim -> FeatureExtractor -> FuzzyEstimator on a camera with fx != fy and an
// off-centre principal point (test/ros/scenario_anisotropic_camera.yaml): the FeatureExtractor
// measures the features in the pixels of the camera the tables were calibrated with (issue 23),
// the estimate matches the simulator's ground truth, and the corners of this camera's image
// taken for that camera's pixels do not (so the check can fail).
#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/ResetCamera.h"
#include "fuzzy_visual_servo/SetObjectMotion.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
/// A view: the camera at rest at `camera` with heading `camera_yaw`, the square at its scenario
/// centre turned by `object_yaw` and `object_pitch`.
struct View
{
  Eigen::Vector3d camera;
  double camera_yaw;
  double object_yaw;
  double object_pitch;
};

/// How far an estimate is from the truth.
struct Errors
{
  double position = 0.0;  ///< of the square's centre in the camera frame [m]
  double yaw = 0.0;       ///< relative yaw beta [rad]
  double pitch = 0.0;     ///< relative pitch alpha [rad]
};

/// What the estimator's beta, alpha and the centre are, from the ground truth: the square's
/// centre in the optical frame, and its normal n = (-sin b cos a, -sin a, cos b cos a) there.
Errors errorsOf(const fvs::estimation::FuzzyEstimate& e, const Eigen::Isometry3d& camera, const Eigen::Isometry3d& object)
{
  const Eigen::Isometry3d in_camera = camera.inverse() * object;
  const Eigen::Vector3d n = in_camera.linear() * Eigen::Vector3d::UnitZ();
  Errors errors;
  errors.position = (fvs::estimation::objectPoseInCamera(e).translation() - in_camera.translation()).norm();
  errors.yaw = std::abs(e.beta - std::atan2(-n.x(), n.z()));
  errors.pitch = std::abs(e.alpha - std::asin(-n.y()));
  return errors;
}

class AnisotropicCamera : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ros::NodeHandle pnh("~");
    scenario_ = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
    tables_ = fvs::estimation::loadEstimatorTables(
        fvs::estimation::EstimatorTablePaths::inDirectory(pnh.param<std::string>("rules_dir", "")));
    features_sub_ = nh_.subscribe<fvs::ImageFeatures>(
        "features", 100, [this](const fvs::ImageFeatures::ConstPtr& m) { features_[m->header.stamp] = m; });
    estimate_sub_ = nh_.subscribe<fvs::PoseEstimate>(
        "estimate", 100, [this](const fvs::PoseEstimate::ConstPtr& m) { estimates_[m->header.stamp] = m; });
    camera_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
        "ground_truth/camera_pose", 10000, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
          cameras_[m->header.stamp] = m;
        });
    object_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
        "ground_truth/object_pose", 10000, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
          objects_[m->header.stamp] = m;
        });
    for (const char* s : { "scara_sim/reset", "scara_sim/pause_physics", "scara_sim/unpause_physics", "scara_sim/set_object_motion" })
      ASSERT_TRUE(ros::service::waitForService(s, ros::Duration(30.0))) << s;
    // The pipeline's lazy subscriptions connect as this test's do: wait until an estimate with
    // its features has come through at all (on a loaded machine the first view once found none
    // within 30 s).
    std_srvs::Empty empty;
    ros::service::call("scara_sim/unpause_physics", empty);
    ASSERT_TRUE(fvs::spinUntil(
        [&] {
          for (const auto& e : estimates_)
            if (features_.count(e.first))
              return true;
          return false;
        },
        120.0))
        << "no estimate came through the pipeline";
  }

  /// Shows the view and returns the first image's features and estimate after it, with the
  /// ground truth at that image.
  void look(const View& v, fvs::ImageFeatures::ConstPtr* features, fvs::PoseEstimate::ConstPtr* estimate,
            Eigen::Isometry3d* camera, Eigen::Isometry3d* object)
  {
    std_srvs::Empty empty;
    ASSERT_TRUE(ros::service::call("scara_sim/pause_physics", empty));
    fvs::ResetCamera reset;
    reset.request.position.x = v.camera.x();
    reset.request.position.y = v.camera.y();
    reset.request.position.z = v.camera.z();
    reset.request.yaw = v.camera_yaw;
    ASSERT_TRUE(ros::service::call("scara_sim/reset", reset) && reset.response.success) << reset.response.message;
    fvs::SetObjectMotion place;
    place.request.start.x = place.request.end.x = scenario_.object.centre.x();
    place.request.start.y = place.request.end.y = scenario_.object.centre.y();
    place.request.start.z = place.request.end.z = scenario_.object.centre.z();
    place.request.yaw = v.object_yaw;
    place.request.pitch = v.object_pitch;
    ASSERT_TRUE(ros::service::call("scara_sim/set_object_motion", place) && place.response.success) << place.response.message;
    const ros::Time start = reset.response.start_time;
    ASSERT_TRUE(ros::service::call("scara_sim/unpause_physics", empty));
    // The first estimate after the reset whose features and ground truth have come too. The
    // truth is published at every physics step (2 kHz here): on a loaded machine the queue
    // drops some, so the first estimate's own truth may never come (CI once waited 30 s for it).
    const auto complete = [&] {
      for (auto e = estimates_.upper_bound(start); e != estimates_.end(); ++e)
        if (features_.count(e->first) && cameras_.count(e->first) && objects_.count(e->first))
          return e;
      return estimates_.end();
    };
    ASSERT_TRUE(fvs::spinUntil([&] { return complete() != estimates_.end(); }, 30.0))
        << "no estimate of the view with its features and ground truth";
    const auto e = complete();
    *estimate = e->second;
    *features = features_.at(e->first);
    tf2::fromMsg(cameras_.at(e->first)->pose, *camera);
    tf2::fromMsg(objects_.at(e->first)->pose, *object);
  }

  ros::NodeHandle nh_;
  fvs::sim::Scenario scenario_;
  std::shared_ptr<const fvs::estimation::EstimatorTables> tables_;
  ros::Subscriber features_sub_, estimate_sub_, camera_sub_, object_sub_;
  std::map<ros::Time, fvs::ImageFeatures::ConstPtr> features_;
  std::map<ros::Time, fvs::PoseEstimate::ConstPtr> estimates_;
  std::map<ros::Time, geometry_msgs::PoseStamped::ConstPtr> cameras_, objects_;
};

TEST_F(AnisotropicCamera, EstimatesMatchTheTruthMeasuredInTheTablesCamera)
{
  const fvs::CameraIntrinsics k = scenario_.camera.intrinsics();
  ASSERT_GT(std::abs(k.fx - k.fy), 50.0) << "the scenario's camera should have fx != fy";
  ASSERT_GT(std::abs(k.cx - 0.5 * (k.width - 1)), 10.0) << "and its principal point off centre";
  // The tables' camera (the paper's), in whose pixels the FeatureExtractor measures the features.
  const fvs::CameraIntrinsics paper = fvs::estimation::calibratedCamera(tables_->range, "range.yaml");
  ASSERT_NE(paper, k);
  const fvs::estimation::FuzzyPoseEstimator estimator(tables_, fvs::estimation::EstimatorParameters());

  const Eigen::Vector3d t = scenario_.points.target;
  const std::vector<View> views = { { t, 0.0, 0.0, 0.0 },
                                    { t, 0.0, 0.15, 0.0 },
                                    { t, 0.03, -0.1, 0.0 },
                                    { t, 0.0, 0.0, 0.1 },
                                    { Eigen::Vector3d(0.20, 0.575, 0.115), 0.05, 0.0, 0.0 },
                                    { scenario_.points.test_starts.at(1), 0.0, 0.1, 0.0 } };
  Errors worst, worst_paper;
  for (std::size_t i = 0; i < views.size(); ++i)
  {
    SCOPED_TRACE("view " + std::to_string(i));
    fvs::ImageFeatures::ConstPtr features;
    fvs::PoseEstimate::ConstPtr estimate;
    Eigen::Isometry3d camera, object;
    look(views[i], &features, &estimate, &camera, &object);
    ASSERT_TRUE(estimate && estimate->valid) << (estimate ? estimate->reason : "no estimate");
    // The features are measured in the tables' camera's pixels, and say so.
    EXPECT_EQ(features->fx, paper.fx);
    EXPECT_EQ(features->fy, paper.fy);
    EXPECT_EQ(features->cx, paper.cx);
    EXPECT_EQ(features->cy, paper.cy);
    const Errors errors = errorsOf(fvs::fromMsg(*estimate), camera, object);
    // What a pipeline that took this camera's pixels for the tables' camera's would make of the
    // corners it found in the image.
    const fvs::features::QuadCorners in_image =
        fvs::features::toReferencePixels(fvs::fromMsg(*features).corners, paper, k);
    const Errors paper_errors =
        errorsOf(estimator.estimate(fvs::features::computeImageFeatures(in_image, paper)), camera, object);
    EXPECT_LT(errors.position, 1.0e-3);
    EXPECT_LT(errors.yaw, 0.01);
    EXPECT_LT(errors.pitch, 0.01);
    worst.position = std::max(worst.position, errors.position);
    worst.yaw = std::max(worst.yaw, errors.yaw);
    worst_paper.position = std::max(worst_paper.position, paper_errors.position);
    worst_paper.yaw = std::max(worst_paper.yaw, paper_errors.yaw);
  }
  RecordProperty("worst_position_error_um", int(std::lround(worst.position * 1e6)));
  RecordProperty("worst_position_error_with_paper_camera_um", int(std::lround(worst_paper.position * 1e6)));
  // The check can fail: with one focal length and a centred principal point the same corners
  // are several times farther off.
  EXPECT_GT(worst_paper.position, 3.0 * worst.position);
  EXPECT_GT(worst_paper.position, 1.0e-3);
  EXPECT_GT(worst_paper.yaw, worst.yaw);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_anisotropic_camera");
  return RUN_ALL_TESTS();
}
