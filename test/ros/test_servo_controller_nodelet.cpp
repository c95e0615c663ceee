// The ServoController nodelet: it answers every features + estimate pair with a camera_motion
// stamped like the image (zero unless servoing), reports its phase, publishes D->T samples that
// say what the trainer needs, refuses to swap tables in the middle of a servo, and stops the
// robot when the square is lost.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/CameraMotion.h"
#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "../core/render_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
constexpr double EPS = 1e-12;
constexpr double kSamplePeriod = 0.16;  // [s], the visual period of the shipped library
constexpr double kWaitSeconds = 10.0;   // [s] of wall time for one answer

/// What the controller answered to one image.
struct Answer
{
  fvs::CameraMotion::ConstPtr motion;
  fvs::ServoState::ConstPtr state;
  fvs::FeatureTrajectorySample::ConstPtr sample;
};

class ServoControllerNodelet : public ::testing::Test
{
protected:
  static void SetUpTestSuite() { base_stamp_ = ros::Time::now(); }

  void SetUp() override
  {
    ASSERT_TRUE(waitFor([] { return ros::service::exists("servo_controller/start", false); }));
    features_pub_ = nh_.advertise<fvs::ImageFeatures>("features", 10);
    estimate_pub_ = nh_.advertise<fvs::PoseEstimate>("estimate", 10);
    motion_sub_ =
        nh_.subscribe<fvs::CameraMotion>("camera_motion", 10, [this](const auto& m) { motions_.push_back(m); });
    state_sub_ = nh_.subscribe<fvs::ServoState>("servo_state", 10, [this](const auto& m) { states_.push_back(m); });
    sample_sub_ = nh_.subscribe<fvs::FeatureTrajectorySample>("trajectory_samples", 10,
                                                              [this](const auto& m) { samples_.push_back(m); });
    ASSERT_TRUE(waitFor([this] {
      return features_pub_.getNumSubscribers() > 0 && estimate_pub_.getNumSubscribers() > 0 &&
             motion_sub_.getNumPublishers() > 0 && state_sub_.getNumPublishers() > 0 &&
             sample_sub_.getNumPublishers() > 0;
    }));

    const std::string rules = ros::NodeHandle("~").param<std::string>("rules_dir", "");
    tables_ =
        fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(rules));
    k_ = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  }

  template <class Done>
  static bool waitFor(Done done, double seconds = 30.0)
  {
    return fvs::spinUntil(done, seconds, 0.005);
  }

  /// Features of the square straight ahead at `depth` [m], slightly off-centre and turned.
  fvs::features::QuadFeatures squareAt(double depth) const
  {
    fvs::test::SquarePose pose;
    pose.centre = Eigen::Vector3d(0.004, 0.0, depth);
    pose.yaw = 0.02;
    return fvs::features::FeatureExtractor(fvs::features::QuadDetectorConfig(), k_)
        .extract(fvs::test::renderSquare(pose, k_));
  }

  static fvs::features::QuadFeatures lostSquare()
  {
    fvs::features::QuadFeatures f;
    f.valid = false;
    f.reason = "no_blob: test";
    return f;
  }

  /// Publishes features and their estimate for the next image (stamps one visual period
  /// apart) and waits for camera_motion and servo_state with that stamp.
  Answer exchange(const fvs::features::QuadFeatures& features)
  {
    std_msgs::Header header;
    header.stamp = base_stamp_ + ros::Duration(kSamplePeriod * double(++image_count_));
    header.frame_id = "camera_optical_frame";
    const fvs::estimation::FuzzyPoseEstimator estimator(tables_, {});
    const fvs::ImageFeatures features_msg = fvs::toMsg(features, header);
    features_pub_.publish(features_msg);
    estimate_pub_.publish(fvs::toMsg(estimator.estimate(fvs::fromMsg(features_msg)), header));
    Answer answer;
    const auto stamped = [&header](const auto& list) {
      for (const auto& m : list)
        if (m->header.stamp == header.stamp)
          return m;
      return typename std::decay_t<decltype(list)>::value_type();
    };
    waitFor([&] {
      answer.motion = stamped(motions_);
      answer.state = stamped(states_);
      return answer.motion && answer.state;
    }, kWaitSeconds);
    // A sample, if any, goes out just before the state of its image.
    answer.sample = stamped(samples_);
    return answer;
  }

  static bool call(const std::string& service, std::string* message = nullptr)
  {
    std_srvs::Trigger trigger;
    const bool called = ros::service::call(service, trigger);
    if (message)
      *message = trigger.response.message;
    return called && trigger.response.success;
  }

  static double translationNorm(const fvs::CameraMotion& m)
  {
    return std::sqrt(m.translation.x * m.translation.x + m.translation.y * m.translation.y +
                     m.translation.z * m.translation.z);
  }

  static double rotationNorm(const fvs::CameraMotion& m)
  {
    return std::sqrt(m.rotation.x * m.rotation.x + m.rotation.y * m.rotation.y + m.rotation.z * m.rotation.z);
  }

  static ros::Time base_stamp_;
  static unsigned image_count_;

  ros::NodeHandle nh_;
  ros::Publisher features_pub_, estimate_pub_;
  ros::Subscriber motion_sub_, state_sub_, sample_sub_;
  std::vector<fvs::CameraMotion::ConstPtr> motions_;
  std::vector<fvs::ServoState::ConstPtr> states_;
  std::vector<fvs::FeatureTrajectorySample::ConstPtr> samples_;
  std::shared_ptr<const fvs::estimation::EstimatorTables> tables_;
  fvs::CameraIntrinsics k_;
};

ros::Time ServoControllerNodelet::base_stamp_;
unsigned ServoControllerNodelet::image_count_ = 0;

TEST_F(ServoControllerNodelet, IdleControllerAnswersEveryImageWithZeroMotion)
{
  for (int i = 0; i < 2; ++i)
  {
    const Answer a = exchange(squareAt(0.37));
    ASSERT_TRUE(a.motion && a.state) << "no answer to image " << image_count_;
    EXPECT_EQ(a.state->phase, fvs::ServoState::IDLE);
    EXPECT_EQ(a.state->phase_name, "IDLE");
    EXPECT_EQ(translationNorm(*a.motion), 0.0);
    EXPECT_EQ(rotationNorm(*a.motion), 0.0);
    EXPECT_EQ(a.motion->header.frame_id, "camera_optical_frame");
    EXPECT_FALSE(a.sample);
  }
}

TEST_F(ServoControllerNodelet, StartedServoApproachesAlongTheLineOfSightInAToD)
{
  ASSERT_TRUE(call("servo_controller/start"));
  const Answer a = exchange(squareAt(0.37));
  ASSERT_TRUE(a.motion && a.state);
  EXPECT_EQ(a.state->phase, fvs::ServoState::A_TO_D);
  EXPECT_EQ(a.state->phase_name, "A_TO_D");
  EXPECT_GE(a.state->trial, 1u);
  EXPECT_GT(a.motion->translation.z, 0.0);  // toward the square
  EXPECT_LE(std::abs(a.motion->translation.z), 0.011 + EPS);
  EXPECT_FALSE(a.sample) << "trajectory samples are for D->T only";
}

TEST_F(ServoControllerNodelet, LostSquareGivesLostAndStopsTheCameraThenResumes)
{
  // The predictive law (the launch's default) stops the camera where the motion under way
  // leaves it: its first LOST answer takes back what is still to be executed (opposite to the
  // last motion, and no larger), and then nothing is left to take back.
  ASSERT_TRUE(call("servo_controller/start"));
  const Answer moving = exchange(squareAt(0.37));
  ASSERT_TRUE(moving.motion && moving.state);
  ASSERT_GT(translationNorm(*moving.motion), 0.0);
  const Answer lost = exchange(lostSquare());
  ASSERT_TRUE(lost.motion && lost.state);
  EXPECT_EQ(lost.state->phase, fvs::ServoState::LOST);
  const double along = lost.motion->translation.x * moving.motion->translation.x +
                       lost.motion->translation.y * moving.motion->translation.y +
                       lost.motion->translation.z * moving.motion->translation.z;
  EXPECT_LT(along, 0.0) << "the first LOST answer takes back the motion under way";
  EXPECT_LE(translationNorm(*lost.motion), translationNorm(*moving.motion) + EPS);
  const Answer still_lost = exchange(lostSquare());
  ASSERT_TRUE(still_lost.motion && still_lost.state);
  EXPECT_EQ(still_lost.state->phase, fvs::ServoState::LOST);
  EXPECT_LT(translationNorm(*still_lost.motion), 1e-9) << "nothing is left under way";
  EXPECT_LT(rotationNorm(*still_lost.motion), 1e-9);
  const Answer again = exchange(squareAt(0.36));
  ASSERT_TRUE(again.state);
  EXPECT_EQ(again.state->phase, fvs::ServoState::A_TO_D);
}

TEST_F(ServoControllerNodelet, DToTPublishesTheSamplesOfItsDesiredTrajectory)
{
  const fvs::learning::TrajectoryLibrary library =
      fvs::learning::loadTrajectoryLibrary(ros::NodeHandle("~").param<std::string>("trajectory_library_file", ""))
          .library;
  // Just short of D, then one sample past it: D->T begins with the deltaF3 of that sample.
  const double f3_at_d = library.fullSpeedF3AtD();
  const double depth_at_d = k_.fx * 0.04 / std::sqrt(f3_at_d);
  ASSERT_TRUE(call("servo_controller/start"));
  const Answer before = exchange(squareAt(depth_at_d + 0.004));
  ASSERT_TRUE(before.state);
  ASSERT_EQ(before.state->phase, fvs::ServoState::A_TO_D);
  const Answer at_d = exchange(squareAt(depth_at_d - 0.004));
  ASSERT_TRUE(at_d.state);
  ASSERT_EQ(at_d.state->phase, fvs::ServoState::D_TO_T);
  ASSERT_TRUE(at_d.sample) << "no trajectory_samples message at D";
  // The sample is the area at the estimated distance to T (f3_equivalent), and the crossing of
  // F3^D falls between the two images: its time is the fraction of a sample since then.
  EXPECT_EQ(at_d.sample->t, 0u);
  EXPECT_GE(at_d.sample->time_since_d, 0.0);
  EXPECT_LT(at_d.sample->time_since_d, kSamplePeriod);
  EXPECT_EQ(at_d.sample->trial, at_d.state->trial);
  EXPECT_EQ(at_d.sample->f3, at_d.state->f3_equivalent);
  EXPECT_EQ(at_d.sample->delta_f3, at_d.state->delta_f3);
  EXPECT_GT(at_d.sample->delta_f3, 0.0) << "the camera closes in on T";
  EXPECT_EQ(at_d.sample->commanded_dx3, at_d.state->approach_step);
  EXPECT_GT(at_d.sample->commanded_dx3, 0.0);
  const fvs::learning::ClassBracket b = library.bracket(at_d.sample->delta_f3);
  const std::size_t nearest = b.upper_weight >= 0.5 ? b.upper : b.lower;
  EXPECT_EQ(at_d.sample->trajectory_class, nearest);
  const fvs::learning::DesiredTrajectory& desired = library.trajectory(nearest);
  EXPECT_NEAR(at_d.sample->f3_reference, desired.referenceSinceCrossing(at_d.sample->time_since_d / kSamplePeriod),
              1e-9 * at_d.sample->f3_reference);
  EXPECT_EQ(at_d.state->f3_reference, at_d.sample->f3_reference);

  const Answer next = exchange(squareAt(depth_at_d - 0.012));
  ASSERT_TRUE(next.sample);
  EXPECT_EQ(next.sample->t, 1u);
  EXPECT_NEAR(next.sample->time_since_d, at_d.sample->time_since_d + kSamplePeriod, 1e-9);
  EXPECT_NEAR(next.sample->f3_reference, desired.referenceSinceCrossing(next.sample->time_since_d / kSamplePeriod),
              1e-9 * next.sample->f3_reference);
  EXPECT_GT(next.sample->f3_reference, at_d.sample->f3_reference) << "F3^R grows toward F3^T";
  EXPECT_EQ(next.sample->delta_f3, at_d.sample->delta_f3) << "deltaF3 is frozen at D";
}

TEST_F(ServoControllerNodelet, TablesAreNotSwappedDuringAServoNorFromABadFile)
{
  ASSERT_TRUE(call("servo_controller/start"));
  ASSERT_TRUE(exchange(squareAt(0.37)).state);
  std::string message;
  EXPECT_FALSE(call("servo_controller/reload_tables", &message));
  EXPECT_NE(message.find("A_TO_D"), std::string::npos) << message;

  ASSERT_TRUE(call("servo_controller/stop"));
  const Answer stopped = exchange(squareAt(0.36));
  ASSERT_TRUE(stopped.state && stopped.motion);
  EXPECT_EQ(stopped.state->phase, fvs::ServoState::IDLE);
  EXPECT_EQ(translationNorm(*stopped.motion), 0.0);

  ros::NodeHandle controller("servo_controller");
  std::string good;
  ASSERT_TRUE(controller.getParam("fmfnn_file", good));
  const std::string bad = "/tmp/fvs_bad_fmfnn_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(bad) << "schema_version: 1\nname: approach_fmfnn\nnetwork_count: 2\nnetworks:\n  - delta_f3: [";
  controller.setParam("fmfnn_file", bad);
  EXPECT_FALSE(call("servo_controller/reload_tables", &message));
  EXPECT_NE(message.find(bad), std::string::npos) << message;
  controller.setParam("fmfnn_file", good);
  EXPECT_TRUE(call("servo_controller/reload_tables", &message)) << message;
  std::remove(bad.c_str());

  ASSERT_TRUE(call("servo_controller/start"));
  const Answer after = exchange(squareAt(0.37));
  ASSERT_TRUE(after.state);
  EXPECT_EQ(after.state->phase, fvs::ServoState::A_TO_D);
}

TEST_F(ServoControllerNodelet, EstimatesThatComeAfterTheNextFeaturesAreNotTakenAsStale)
{
  // Without the simulator's lockstep (a real camera), the features of the next image often come
  // before the estimate of the last, so that some features are always waiting. For longer than
  // the stale timeout (2 s of wall time) every image is answered as servoed, never as LOST: the
  // staleness is that of the oldest features waiting, not of the first to wait.
  ASSERT_TRUE(call("servo_controller/start"));
  const fvs::estimation::FuzzyPoseEstimator estimator(tables_, {});
  const fvs::features::QuadFeatures square = squareAt(0.37);
  const std::size_t states_before = states_.size();
  std::optional<fvs::ImageFeatures> previous;
  std::size_t images = 0;
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(3.5);
  while (ros::WallTime::now() < until)
  {
    std_msgs::Header header;
    header.stamp = base_stamp_ + ros::Duration(kSamplePeriod * double(++image_count_));
    header.frame_id = "camera_optical_frame";
    const fvs::ImageFeatures features = fvs::toMsg(square, header);
    features_pub_.publish(features);
    waitFor([] { return false; }, 0.03);  // so that these features surely come first
    if (previous)
      estimate_pub_.publish(fvs::toMsg(estimator.estimate(fvs::fromMsg(*previous)), previous->header));
    previous = features;
    ++images;
    waitFor([] { return false; }, 0.07);
  }
  estimate_pub_.publish(fvs::toMsg(estimator.estimate(fvs::fromMsg(*previous)), previous->header));
  ASSERT_TRUE(waitFor([&] { return states_.size() >= states_before + images; }, kWaitSeconds))
      << states_.size() - states_before << " of " << images << " images answered";
  for (std::size_t i = states_before; i < states_.size(); ++i)
    EXPECT_EQ(states_[i]->phase_name, "A_TO_D") << "image of t = " << states_[i]->header.stamp.toSec();
  ASSERT_TRUE(call("servo_controller/stop"));
}

TEST(FeatureTrajectorySampleConversion, RoundTripsEveryFieldExactly)
{
  fvs::learning::TrajectorySample s;
  s.trial = std::numeric_limits<std::size_t>::max() - 3;
  s.trajectory_class = 3;
  s.t = 17;
  s.time_since_d = 17 * 0.16;
  s.f3 = std::nextafter(14751.7, 0.0);
  s.f3_reference = 1.0 / 3.0;
  s.delta_f3_at_d = 616.10123456789012;
  s.commanded_dx3 = 1e-300;
  EXPECT_EQ(fvs::fromMsg(fvs::toMsg(s, std_msgs::Header())), s);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_servo_controller_nodelet");
  // The node started before the suite's SetUpTestSuite reads the clock (a throw there skips
  // every case), in an environment: only when tests run, so --help needs no master.
  struct Node : testing::Environment
  {
    void SetUp() override { nh = std::make_unique<ros::NodeHandle>(); }
    std::unique_ptr<ros::NodeHandle> nh;
  };
  testing::AddGlobalTestEnvironment(new Node);
  return RUN_ALL_TESTS();
}
