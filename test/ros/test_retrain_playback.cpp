// Playback of the committed recording test/data/retrain_playback.bag (rosbag play --clock under
// /use_sim_time, only its features) into the FuzzyEstimator and ServoController nodelets: their
// estimate, camera_motion, servo_state and trajectory_samples must be what the bag recorded of
// the run, and the D->T samples they publish must retrain to the same table as the recorded
// ones.
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/query.h>
#include <rosbag/view.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/CameraMotion.h"
#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/spin_until.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
constexpr double EPS = 1e-12;  // default tolerance [m, rad, px^2]: the same computation on the same input

template <class Message>
std::map<ros::Time, typename Message::ConstPtr> readRecorded(const rosbag::Bag& bag, const std::string& topic)
{
  std::map<ros::Time, typename Message::ConstPtr> by_stamp;
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  for (const rosbag::MessageInstance& m : view)
  {
    typename Message::ConstPtr msg = m.instantiate<Message>();
    if (msg)
      by_stamp[msg->header.stamp] = msg;
  }
  return by_stamp;
}

class RetrainPlayback : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ros::NodeHandle pnh("~");
    bag_path_ = pnh.param<std::string>("bag", "");
    tolerance_ = pnh.param("tolerance", EPS);
    player_ = pnh.param<std::string>("player", "player");
    controller_ = pnh.param<std::string>("controller", "servo_controller");
    table_ = pnh.param<std::string>("fmfnn_file", "");

    rosbag::Bag bag;
    bag.open(bag_path_, rosbag::bagmode::Read);
    recorded_features_ = readRecorded<fvs::ImageFeatures>(bag, "/features");
    recorded_estimates_ = readRecorded<fvs::PoseEstimate>(bag, "/estimate");
    recorded_motions_ = readRecorded<fvs::CameraMotion>(bag, "/camera_motion");
    recorded_states_ = readRecorded<fvs::ServoState>(bag, "/servo_state");
    recorded_samples_ = readRecorded<fvs::FeatureTrajectorySample>(bag, "/trajectory_samples");
    ASSERT_FALSE(recorded_features_.empty());
    ASSERT_FALSE(recorded_samples_.empty());

    estimate_sub_ = nh_.subscribe<fvs::PoseEstimate>("estimate", 1000, [this](const auto& m) { estimates_[m->header.stamp] = m; });
    motion_sub_ = nh_.subscribe<fvs::CameraMotion>("camera_motion", 1000, [this](const auto& m) { motions_[m->header.stamp] = m; });
    state_sub_ = nh_.subscribe<fvs::ServoState>("servo_state", 1000, [this](const auto& m) { states_[m->header.stamp] = m; });
    sample_sub_ = nh_.subscribe<fvs::FeatureTrajectorySample>("trajectory_samples", 1000,
                                                              [this](const auto& m) { samples_[m->header.stamp] = m; });
  }

  template <class Done>
  static bool waitFor(Done done, double seconds)
  {
    return fvs::spinUntil(done, seconds, 0.005);
  }

  /// Whether the master lists `node` among the subscribers of `topic`.
  static bool subscribes(const std::string& node, const std::string& topic)
  {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    if (!ros::master::execute("getSystemState", args, result, payload, true))
      return false;
    XmlRpc::XmlRpcValue& subscribers = payload[1];
    for (int i = 0; i < subscribers.size(); ++i)
      if (std::string(subscribers[i][0]) == topic)
        for (int j = 0; j < subscribers[i][1].size(); ++j)
          if (std::string(subscribers[i][1][j]) == node)
            return true;
    return false;
  }

  /// Starts the controller, then the paused player, and waits for the answer to the last image.
  void play()
  {
    ASSERT_TRUE(waitFor([&] { return ros::service::exists(controller_ + "/start", false); }, 30.0));
    ASSERT_TRUE(waitFor([&] { return ros::service::exists(player_ + "/pause_playback", false); }, 30.0));
    ASSERT_TRUE(waitFor([&] {
      return estimate_sub_.getNumPublishers() > 0 && motion_sub_.getNumPublishers() > 0 &&
             state_sub_.getNumPublishers() > 0 && sample_sub_.getNumPublishers() > 0;
    }, 30.0));
    // The nodelets (in /manager) subscribe the played features; the player connects to them
    // only after the master has told it, so an image played before that is lost (seen once in
    // a clean clone's first run: 25 estimates of 28). Registered, then a second for the
    // connection.
    ASSERT_TRUE(waitFor([&] { return subscribes("/manager", "/features"); }, 30.0))
        << "the nodelets never subscribed /features";
    ros::WallDuration(1.0).sleep();
    std_srvs::Trigger start;
    ASSERT_TRUE(ros::service::call(controller_ + "/start", start));
    ASSERT_TRUE(start.response.success) << start.response.message;
    std_srvs::SetBool resume;
    resume.request.data = false;
    ASSERT_TRUE(ros::service::call(player_ + "/pause_playback", resume));
    ASSERT_TRUE(resume.response.success) << resume.response.message;
    const ros::Time last = recorded_features_.rbegin()->first;
    EXPECT_TRUE(waitFor([&] { return motions_.count(last) && states_.count(last); }, 60.0))
        << motions_.size() << " of " << recorded_features_.size() << " images answered";
  }

  std::string bag_path_, player_, controller_, table_;
  double tolerance_ = EPS;
  ros::NodeHandle nh_;
  std::map<ros::Time, fvs::ImageFeatures::ConstPtr> recorded_features_;
  std::map<ros::Time, fvs::PoseEstimate::ConstPtr> recorded_estimates_, estimates_;
  std::map<ros::Time, fvs::CameraMotion::ConstPtr> recorded_motions_, motions_;
  std::map<ros::Time, fvs::ServoState::ConstPtr> recorded_states_, states_;
  std::map<ros::Time, fvs::FeatureTrajectorySample::ConstPtr> recorded_samples_, samples_;
  ros::Subscriber estimate_sub_, motion_sub_, state_sub_, sample_sub_;
};

// One test: the player plays the bag once.
TEST_F(RetrainPlayback, PlayedRecordingGivesTheRecordedOutputsAndRetrainsAlike)
{
  play();

  ASSERT_EQ(estimates_.size(), recorded_estimates_.size());
  for (const auto& [stamp, recorded] : recorded_estimates_)
  {
    ASSERT_TRUE(estimates_.count(stamp)) << "no estimate at t = " << stamp.toSec();
    const fvs::PoseEstimate& live = *estimates_.at(stamp);
    EXPECT_EQ(live.valid, recorded->valid);
    EXPECT_NEAR(live.beta, recorded->beta, tolerance_) << "t = " << stamp.toSec();
    EXPECT_NEAR(live.z, recorded->z, tolerance_) << "t = " << stamp.toSec();
    EXPECT_NEAR(live.g_beta, recorded->g_beta, tolerance_) << "t = " << stamp.toSec();
    EXPECT_NEAR(live.f3_hat, recorded->f3_hat, tolerance_ * recorded->f3_hat) << "t = " << stamp.toSec();
  }

  ASSERT_EQ(motions_.size(), recorded_motions_.size());
  for (const auto& [stamp, recorded] : recorded_motions_)
  {
    const fvs::CameraMotion& live = *motions_.at(stamp);
    EXPECT_NEAR(live.translation.x, recorded->translation.x, tolerance_) << "t = " << stamp.toSec();
    EXPECT_NEAR(live.translation.y, recorded->translation.y, tolerance_) << "t = " << stamp.toSec();
    EXPECT_NEAR(live.translation.z, recorded->translation.z, tolerance_) << "t = " << stamp.toSec();
    EXPECT_NEAR(live.rotation.y, recorded->rotation.y, tolerance_) << "t = " << stamp.toSec();
  }

  ASSERT_EQ(states_.size(), recorded_states_.size());
  for (const auto& [stamp, recorded] : recorded_states_)
  {
    const fvs::ServoState& live = *states_.at(stamp);
    EXPECT_EQ(live.phase_name, recorded->phase_name) << "t = " << stamp.toSec();
    EXPECT_EQ(live.trial, recorded->trial);
    EXPECT_NEAR(live.f3_reference, recorded->f3_reference, tolerance_ * recorded->f3_reference);
  }
  EXPECT_EQ(recorded_states_.rbegin()->second->phase_name, "ARRIVED");

  ASSERT_EQ(samples_.size(), recorded_samples_.size());
  for (const auto& [stamp, recorded] : recorded_samples_)
  {
    const fvs::FeatureTrajectorySample& live = *samples_.at(stamp);
    EXPECT_EQ(live.trial, recorded->trial);
    EXPECT_EQ(live.trajectory_class, recorded->trajectory_class);
    EXPECT_EQ(live.t, recorded->t);
    EXPECT_NEAR(live.f3, recorded->f3, tolerance_ * recorded->f3);
    EXPECT_EQ(live.f3_reference, recorded->f3_reference);
    EXPECT_NEAR(live.commanded_dx3, recorded->commanded_dx3, tolerance_);
  }

  // What the nodelets published retrains to the same table as what the bag recorded.
  std::vector<fvs::learning::TrajectorySample> live, recorded;
  for (const auto& [stamp, m] : samples_)
    live.push_back(fvs::fromMsg(*m));
  for (const auto& [stamp, m] : recorded_samples_)
    recorded.push_back(fvs::fromMsg(*m));

  fvs::bag_io::BagRequirements requirements;
  requirements.reference_trajectories = true;
  const fvs::bag_io::RetrainingInput input = fvs::bag_io::readRetrainingBags({ bag_path_ }, requirements);
  ASSERT_TRUE(input.library);
  const fvs::learning::FmfnnSetFile table = fvs::learning::loadFmfnnSet(table_);
  const fvs::learning::LearningParameters learning =
      fvs::learning::recordedLearningParameters(table.provenance, fvs::learning::LearningParameters(), table_);
  const auto from_live = fvs::learning::retrainOpenLoop(table.set, input.library->library,
                                                        fvs::learning::splitIntoSegments(live, "live"), learning);
  const auto from_bag = fvs::learning::retrainOpenLoop(table.set, input.library->library,
                                                       fvs::learning::splitIntoSegments(recorded, "bag"), learning);
  EXPECT_EQ(from_live.summary.samples, from_bag.summary.samples);
  for (std::size_t c = 0; c < table.set.size(); ++c)
    for (std::size_t i = 0; i < table.set.network(c).size(); ++i)
      EXPECT_NEAR(from_live.networks.network(c).weights()[i], from_bag.networks.network(c).weights()[i], tolerance_);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_retrain_playback");
  return RUN_ALL_TESTS();
}
