// The running pipeline (ScaraSim, FeatureExtractor, FuzzyEstimator, ServoController in one
// manager) against inputs it cannot use: degenerate images (0x0, 1x1, 3x5, 100000x1, a wrong
// encoding, a wrong step, too little data, an unusable camera_info), features and estimates
// that say valid with nothing usable in them, non-finite motions. Every bad image is answered
// with features that are not valid and say why; nothing dies; and a servo from A1 afterwards
// still arrives at T.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/CameraMotion.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include <dynamic_reconfigure/Reconfigure.h>
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/ros_servo_runner.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// An image message as a hostile publisher may send it.
sensor_msgs::Image image(std::uint32_t width, std::uint32_t height, const std::string& encoding, std::uint32_t step,
                         std::size_t bytes)
{
  sensor_msgs::Image m;
  m.width = width;
  m.height = height;
  m.encoding = encoding;
  m.step = step;
  m.data.assign(bytes, 200);
  return m;
}

class HostileInputs : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ros::NodeHandle pnh("~");
    scenario_ = fvs::sim::loadScenario(pnh.param<std::string>("scenario_file", ""));
    features_sub_ = nh_.subscribe<fvs::ImageFeatures>(
        "features", 1000, [this](const fvs::ImageFeatures::ConstPtr& m) { features_[m->header.stamp] = m; });
    motion_sub_ = nh_.subscribe<fvs::CameraMotion>(
        "camera_motion", 1000, [this](const fvs::CameraMotion::ConstPtr& m) { motions_[m->header.stamp] = m; });
  }

  /// A runner of at most `max_samples` per servo once the pipeline is up (null, with a
  /// failure recorded, when it does not come up).
  std::unique_ptr<fvs::RosServoRunner> readyRunner(std::size_t max_samples)
  {
    fvs::RosServoOptions options;
    options.wall_timeout = 120.0;
    options.max_samples = max_samples;
    auto runner = std::make_unique<fvs::RosServoRunner>(nh_, scenario_, options);
    const std::string failure = runner->waitForPipeline();
    if (!failure.empty())
    {
      ADD_FAILURE() << failure;
      return nullptr;
    }
    return runner;
  }

  /// A stamp none of the simulator's images has: after its last, off its 40 ms grid.
  ros::Time freshStamp()
  {
    last_ = std::max(last_, ros::Time::now()) + ros::Duration(0.0007);
    return last_;
  }

  ros::NodeHandle nh_;
  fvs::sim::Scenario scenario_;
  ros::Subscriber features_sub_, motion_sub_;
  std::map<ros::Time, fvs::ImageFeatures::ConstPtr> features_;
  std::map<ros::Time, fvs::CameraMotion::ConstPtr> motions_;
  ros::Time last_;
};

TEST_F(HostileInputs, BadInputsAreAnsweredAndTheServoStillArrives)
{
  fvs::RosServoOptions options;
  options.wall_timeout = 120.0;
  fvs::RosServoRunner runner(nh_, scenario_, options);
  ASSERT_EQ(runner.waitForPipeline(), "");
  ASSERT_TRUE(runner.pause());  // the simulator's own images stop; ours go on

  image_transport::ImageTransport it(nh_);
  image_transport::CameraPublisher camera = it.advertiseCamera("camera/image_raw", 100);
  ASSERT_TRUE(fvs::spinUntil([&] { return camera.getNumSubscribers() > 0; }, 20.0));
  const sensor_msgs::CameraInfo good_info = fvs::cameraInfoFromIntrinsics(scenario_.camera.intrinsics());
  sensor_msgs::CameraInfo no_focal = good_info, nan_centre = good_info;
  no_focal.K[0] = 0.0;
  nan_centre.K[2] = kNaN;
  struct Case
  {
    const char* what;
    sensor_msgs::Image image;
    sensor_msgs::CameraInfo info;
  };
  const std::vector<Case> cases = {
    { "0x0", image(0, 0, "mono8", 0, 0), good_info },
    { "1x1", image(1, 1, "mono8", 1, 1), good_info },
    { "3x5", image(3, 5, "mono8", 3, 15), good_info },
    { "100000x1", image(100000, 1, "mono8", 100000, 100000), good_info },
    { "1x100000", image(1, 100000, "mono8", 1, 100000), good_info },
    { "float encoding", image(64, 48, "32FC1", 64 * 4, 64 * 48 * 4), good_info },
    { "unknown encoding", image(64, 48, "no_such_encoding", 64, 64 * 48), good_info },
    { "step below the width", image(640, 480, "mono8", 100, 100 * 480), good_info },
    { "data shorter than step x height", image(640, 480, "mono8", 640, 1000), good_info },
    { "bgr8 with a mono8 step", image(640, 480, "bgr8", 640, 640 * 480), good_info },
    { "camera_info without focal length", image(640, 480, "mono8", 640, 640 * 480), no_focal },
    { "camera_info with a NaN centre", image(640, 480, "mono8", 640, 640 * 480), nan_centre },
  };
  std::vector<ros::Time> stamps;
  for (const Case& c : cases)
  {
    // One at a time, sent again (with a new stamp) until answered: the extractor's queue keeps
    // only the newest images, as it should under load, and the first camera_info may go out
    // before its subscriber is connected. A case never answered fails below.
    sensor_msgs::Image m = c.image;
    sensor_msgs::CameraInfo info = c.info;
    for (int attempt = 0; attempt < 5; ++attempt)
    {
      m.header.stamp = info.header.stamp = freshStamp();
      m.header.frame_id = info.header.frame_id = "camera_optical_frame";
      camera.publish(m, info);
      if (fvs::spinUntil([&] { return features_.count(m.header.stamp) > 0; }, 2.0))
        break;
    }
    stamps.push_back(m.header.stamp);
  }
  ASSERT_TRUE(fvs::spinUntil(
      [&] {
        for (const ros::Time& s : stamps)
          if (!features_.count(s))
            return false;
        return true;
      },
      20.0))
      << "not every bad image was answered with features";
  for (std::size_t i = 0; i < cases.size(); ++i)
  {
    SCOPED_TRACE(cases[i].what);
    const fvs::ImageFeatures& f = *features_.at(stamps[i]);
    EXPECT_FALSE(f.valid);
    EXPECT_FALSE(f.reason.empty());
  }

  // Features and estimates that say valid with nothing usable in them, paired by stamp: the
  // controller answers each, with no motion.
  ros::Publisher features_pub = nh_.advertise<fvs::ImageFeatures>("features", 100);
  ros::Publisher estimate_pub = nh_.advertise<fvs::PoseEstimate>("estimate", 100);
  ros::Publisher motion_pub = nh_.advertise<fvs::CameraMotion>("camera_motion", 100);
  ASSERT_TRUE(fvs::spinUntil(
      [&] { return features_pub.getNumSubscribers() > 0 && estimate_pub.getNumSubscribers() > 0; }, 20.0));
  const auto malformed = [&](double value) {
    fvs::ImageFeatures f;
    fvs::PoseEstimate e;
    f.header.stamp = e.header.stamp = freshStamp();
    f.valid = e.valid = true;
    f.f1 = f.f2 = f.f3 = f.f4 = f.f5 = f.f6 = value;
    f.fx = f.fy = value;
    e.z = e.alpha = e.beta = e.gamma = e.g_alpha = e.g_beta = e.f3_hat = value;
    features_pub.publish(f);
    estimate_pub.publish(e);
    return f.header.stamp;
  };
  // Each sent again (with a new stamp) until answered, as the images above: a subscriber counted
  // may not have its connection up for the first message.
  std::vector<ros::Time> paired;
  for (double value : { kNaN, std::numeric_limits<double>::infinity(), -1.0, 0.0, 1e300 })
  {
    ros::Time stamp;
    for (int attempt = 0; attempt < 5; ++attempt)
    {
      stamp = malformed(value);
      if (fvs::spinUntil([&] { return motions_.count(stamp) > 0; }, 2.0))
        break;
    }
    paired.push_back(stamp);
  }
  ASSERT_TRUE(fvs::spinUntil(
      [&] {
        for (const ros::Time& s : paired)
          if (!motions_.count(s))
            return false;
        return true;
      },
      20.0))
      << "not every malformed pair was answered";
  for (const ros::Time& s : paired)
  {
    const fvs::CameraMotion& m = *motions_.at(s);
    for (double v : { m.translation.x, m.translation.y, m.translation.z, m.rotation.x, m.rotation.y, m.rotation.z })
      EXPECT_EQ(v, 0.0);
  }

  // Non-finite motions: refused by the simulator, which holds the robot still.
  ASSERT_TRUE(fvs::spinUntil([&] { return motion_pub.getNumSubscribers() > 0; }, 20.0));
  for (double value : { kNaN, std::numeric_limits<double>::infinity() })
  {
    fvs::CameraMotion bad;
    bad.header.stamp = freshStamp();
    bad.translation.x = bad.rotation.y = value;
    motion_pub.publish(bad);
  }
  ros::WallDuration(0.2).sleep();

  // Afterwards, a servo from A1 arrives.
  const fvs::RosServoRun run = runner.servoFrom(scenario_.points.test_starts.at(0));
  ASSERT_EQ(run.failure, "");
  ASSERT_FALSE(run.samples.empty());
  EXPECT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Arrived);
  EXPECT_LT(run.samples.back().positionError(), 1e-3);
  // The whole pipeline is still there.
  for (const char* service : { "scara_sim/reset", "scara_sim/pause_physics", "servo_controller/start", "fuzzy_estimator/reload_tables" })
    EXPECT_TRUE(ros::service::exists(service, false)) << service;
}

/// Sets ScaraSim's camera faults through its dynamic_reconfigure service (the others keep their values).
bool setFaults(double drop, int occlusion_start, int occlusion_samples, int delay_samples = 0)
{
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::DoubleParameter d;
  d.name = "drop_probability";
  d.value = drop;
  srv.request.config.doubles.push_back(d);
  for (const auto& [name, value] : { std::pair<const char*, int>{ "occlusion_start", occlusion_start },
                                     { "occlusion_samples", occlusion_samples }, { "fault_seed", 3 },
                                     { "delay_samples", delay_samples } })
  {
    dynamic_reconfigure::IntParameter i;
    i.name = name;
    i.value = value;
    srv.request.config.ints.push_back(i);
  }
  return ros::service::call("scara_sim/set_parameters", srv);
}

TEST_F(HostileInputs, UnderCameraFaultsTheServoArrivesOrStopsAndSaysLost)
{
  const auto ready = readyRunner(60);
  ASSERT_TRUE(ready);
  fvs::RosServoRunner& runner = *ready;
  const double period = scenario_.timing.visual_period;

  // 10 % of the images never published: the servo arrives, and images were missing.
  ASSERT_TRUE(setFaults(0.1, 0, 1));
  fvs::RosServoRun run = runner.servoFrom(scenario_.points.test_starts.at(0));
  ASSERT_EQ(run.failure, "");
  ASSERT_GT(run.samples.size(), 2u);
  EXPECT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Arrived);
  EXPECT_LT(run.samples.back().positionError(), 5e-4);
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < run.samples.size(); ++i)
    gaps += run.samples[i].time - run.samples[i - 1].time > 1.5 * period ? 1 : 0;
  EXPECT_GT(gaps, 0u) << "no image was dropped: the fault did not reach the pipeline";

  // The square hidden for good from the 8th image: LOST, and the camera stops.
  ASSERT_TRUE(setFaults(0.0, 8, -1));
  run = runner.servoFrom(scenario_.points.test_starts.at(0));
  ASSERT_TRUE(setFaults(0.0, 0, 1));
  ASSERT_GT(run.samples.size(), 12u) << run.failure;
  EXPECT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Lost);
  const auto& samples = run.samples;
  EXPECT_LT((samples.back().camera.position - samples[samples.size() - 4].camera.position).norm(), 1e-5)
      << "the camera still moves with the square gone";
}

TEST_F(HostileInputs, ImagesPublishedLateAreActedOnAsLate)
{
  // Issue 22: every image published one visual sample late, stamped with its exposure. The
  // controller reads the age from the stamp (~image_age_from_stamp) and plans over it: the
  // servo arrives within 0.5 mm, where it overshot by 4.5-6.9 mm and half the starts failed.
  const auto ready = readyRunner(120);
  ASSERT_TRUE(ready);
  fvs::RosServoRunner& runner = *ready;
  ASSERT_TRUE(setFaults(0.0, 0, 1, 1));
  // Two of `experiment benchmark`'s seeded starts (seed 1, starts 2 and 3) from which the servo,
  // taking every image as fresh, ended 5.7 and 3.7 mm from T after 300 samples, cycling there.
  std::vector<fvs::RosServoRun> runs;
  for (const auto& [start, yaw] : { std::pair<Eigen::Vector3d, double>{ { 0.14605353822948525, 0.5043267347986793,
                                                                          0.12343085832285661 },
                                                                        -0.1301154798233111 },
                                    { { 0.13146459968884994, 0.5139879008318962, 0.10610265931270599 },
                                      0.12947520638259596 } })
    runs.push_back(runner.servoFrom(start, yaw));
  ASSERT_TRUE(setFaults(0.0, 0, 1, 0));
  for (const fvs::RosServoRun& run : runs)
  {
    ASSERT_EQ(run.failure, "");
    ASSERT_FALSE(run.samples.empty());
    EXPECT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Arrived);
    EXPECT_LT(run.samples.back().positionError(), 5e-4);
  }
}

/// Calls a Trigger service from its own thread; the answer, or "no answer" after `timeout` [s].
std::pair<bool, std::string> triggerWithin(const std::string& service, double timeout)
{
  auto call = std::async(std::launch::async, [service] {
    std_srvs::Trigger srv;
    const bool called = ros::service::call(service, srv);
    return std::make_pair(called && srv.response.success, srv.response.message);
  });
  if (call.wait_for(std::chrono::duration<double>(timeout)) != std::future_status::ready)
  {
    call.wait();  // the call cannot be abandoned; the test has failed by then
    return { false, "no answer within " + std::to_string(timeout) + " s" };
  }
  return call.get();
}

TEST_F(HostileInputs, ReloadingFromAFifoOrADirectoryIsRefusedAtOnceAndNeverStallsTheImages)
{
  // Issue 26: a table parameter naming a FIFO made reload_tables block for ever on the callback
  // that serves the images, and the pipeline with it. Now such a file is refused at once, on the
  // service's own thread, with a message saying what it is, and the images flow meanwhile.
  const std::string dir = "/tmp/fvs_reload_" + std::to_string(::getpid());
  const std::string fifo = dir + "/table.yaml";
  ASSERT_EQ(::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ros::NodeHandle nh;
  std::string yaw_table, fmfnn_file;
  ASSERT_TRUE(nh.getParam("fuzzy_estimator/yaw_table", yaw_table));
  ASSERT_TRUE(nh.getParam("servo_controller/fmfnn_file", fmfnn_file));

  const auto ready = readyRunner(300);
  ASSERT_TRUE(ready);
  fvs::RosServoRunner& runner = *ready;
  // The estimator reloads in any phase: during a servo, from a FIFO and from a directory.
  std::vector<std::pair<bool, std::string>> replies;
  auto reloads = std::async(std::launch::async, [&] {
    for (const std::string& path : { fifo, dir })
    {
      nh.setParam("fuzzy_estimator/yaw_table", path);
      replies.push_back(triggerWithin("fuzzy_estimator/reload_tables", 5.0));
      ros::WallDuration(0.3).sleep();
    }
  });
  const fvs::RosServoRun run = runner.servoFrom(scenario_.points.test_starts.at(0));
  reloads.wait();
  nh.setParam("fuzzy_estimator/yaw_table", yaw_table);
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_FALSE(replies[0].first);
  EXPECT_NE(replies[0].second.find("a FIFO"), std::string::npos) << replies[0].second;
  EXPECT_FALSE(replies[1].first);
  EXPECT_NE(replies[1].second.find("a directory"), std::string::npos) << replies[1].second;
  // Every image of the servo was answered, one visual period apart, and it arrived on the old tables.
  ASSERT_EQ(run.failure, "");
  ASSERT_GT(run.samples.size(), 2u);
  for (std::size_t i = 1; i < run.samples.size(); ++i)
    EXPECT_LE(run.samples[i].time - run.samples[i - 1].time, 2.0 * scenario_.timing.visual_period + 1e-6)
        << "sample " << i;
  EXPECT_EQ(run.samples.back().status.phase, fvs::control::ServoPhase::Arrived);
  // The controller reloads when idle (arrived now): refused at once too.
  nh.setParam("servo_controller/fmfnn_file", fifo);
  const auto controller = triggerWithin("servo_controller/reload_tables", 5.0);
  nh.setParam("servo_controller/fmfnn_file", fmfnn_file);
  EXPECT_FALSE(controller.first);
  EXPECT_NE(controller.second.find("a FIFO"), std::string::npos) << controller.second;
  // Both still serve afterwards from their own files.
  EXPECT_TRUE(triggerWithin("fuzzy_estimator/reload_tables", 5.0).first);
  EXPECT_TRUE(triggerWithin("servo_controller/reload_tables", 5.0).first);
  ASSERT_EQ(::system(("rm -rf " + dir).c_str()), 0);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_hostile_inputs");
  return RUN_ALL_TESTS();
}
