// Load (issue 13): the FeatureExtractor nodelet in its manager gets images far faster than the
// camera's 6.25 Hz (default 1 kHz, for `seconds`, test/ros/feature_extractor_load.test). It must
// stay up, keep answering with the newest images (its queue is bounded: latest image wins), and
// keep the manager's memory flat. Prints the figures the README reports; asserts the
// properties, not a speed.
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <XmlRpcClient.h>
#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <image_transport/image_transport.h>
#include <ros/network.h>
#include <ros/ros.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/spin_until.h"
#include "../core/render_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
/// The process id of a node, from its own XML-RPC server (getPid of the ROS slave API); 0 when
/// it cannot be asked.
int nodePid(const std::string& node)
{
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false) || result.size() < 3 ||
      result[0].getType() != XmlRpc::XmlRpcValue::TypeInt || static_cast<int>(result[0]) != 1)
    return 0;
  const std::string uri = result[2];
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(uri, host, port))
    return 0;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue call, answer;
  call[0] = ros::this_node::getName();
  if (!client.execute("getPid", call, answer) || answer.size() < 3 || answer[2].getType() != XmlRpc::XmlRpcValue::TypeInt)
    return 0;
  return static_cast<int>(answer[2]);
}

/// Now on the wall clock, as a stamp.
ros::Time wallStamp()
{
  ros::Time t;
  t.fromNSec(ros::WallTime::now().toNSec());
  return t;
}

/// Resident memory of a process [kB], -1 when it is gone.
long residentKb(int pid)
{
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0)
      return std::stol(line.substr(6));
  return -1;
}
}  // namespace

TEST(FeatureExtractorLoad, ImagesFarFasterThanTheCameraNeitherKillNorGrowTheManager)
{
  ros::NodeHandle nh, pnh("~");
  const double rate = pnh.param("rate", 1000.0);       // [Hz]
  const double seconds = pnh.param("seconds", 30.0);   // [s] of wall time
  const std::string manager = pnh.param<std::string>("manager", "/manager");
  const int pid = nodePid(manager);
  ASSERT_GT(pid, 0) << "cannot find the process of " << manager;

  std::atomic<std::size_t> answered{ 0 }, valid{ 0 };
  ros::Time newest_answer;
  auto sub = nh.subscribe<fvs::ImageFeatures>("features", 10, [&](const fvs::ImageFeatures::ConstPtr& m) {
    ++answered;
    valid += m->valid ? 1 : 0;
    newest_answer = std::max(newest_answer, m->header.stamp);
  });
  image_transport::ImageTransport it(nh);
  image_transport::CameraPublisher camera = it.advertiseCamera("camera/image_raw", 10);
  ASSERT_TRUE(fvs::spinUntil([&] { return camera.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }, 20.0));

  // A few frames of the square at T with noise, sent round-robin.
  const fvs::CameraIntrinsics k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  std::vector<sensor_msgs::ImagePtr> frames;
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
  {
    fvs::test::RenderOptions options;
    options.noise_sigma = 2.0;
    options.seed = seed;
    fvs::test::SquarePose pose;
    pose.centre = Eigen::Vector3d(0.004 * static_cast<double>(seed), 0.0, 0.247);
    frames.push_back(cv_bridge::CvImage(std_msgs::Header(), "mono8", fvs::test::renderSquare(pose, k)).toImageMsg());
  }
  sensor_msgs::CameraInfo info = fvs::cameraInfoFromIntrinsics(k);

  std::vector<long> rss;  // [kB], one per second
  std::size_t published = 0;
  const ros::WallTime start = ros::WallTime::now();
  ros::WallTime next_sample = start;
  ros::WallRate pace(rate);
  ros::Time last_published;
  while ((ros::WallTime::now() - start).toSec() < seconds)
  {
    // Stamps on the wall clock, so that the newest answer says how recent the images answered are.
    std_msgs::Header header;
    header.stamp = wallStamp();
    header.frame_id = "camera_optical_frame";
    sensor_msgs::Image image = *frames[published % frames.size()];
    image.header = header;
    info.header = header;
    camera.publish(image, info);
    last_published = header.stamp;
    ++published;
    ros::spinOnce();
    if (ros::WallTime::now() >= next_sample)
    {
      rss.push_back(residentKb(pid));
      ASSERT_GE(rss.back(), 0) << manager << " (pid " << pid << ") died under load after " << published << " images";
      next_sample += ros::WallDuration(1.0);
    }
    pace.sleep();
  }
  const double elapsed = (ros::WallTime::now() - start).toSec();
  // The last images are answered, and then nothing more: nothing was queued without bound.
  ros::WallDuration(0.5).sleep();
  ros::spinOnce();
  const std::size_t answered_at_end = answered;
  const double newest_age = (last_published - newest_answer).toSec();
  ros::WallDuration(1.0).sleep();
  ros::spinOnce();
  const std::size_t answered_later = answered - answered_at_end;

  ASSERT_GE(rss.size(), 3u);
  const long at_start = rss.front();  // sampled with the first image
  const long peak = *std::max_element(rss.begin(), rss.end());
  std::printf("load: %zu images in %.1f s (%.0f Hz asked, %.0f Hz sent), %zu answered (%.0f Hz, %zu valid), newest answer "
              "%.3f s before the last image, %zu answers after the last image\n",
              published, elapsed, rate, published / elapsed, static_cast<std::size_t>(answered_at_end),
              answered_at_end / elapsed, static_cast<std::size_t>(valid), newest_age, answered_later);
  std::printf("load: manager %s resident memory at the start %ld kB, after 1 s %ld kB, at the end %ld kB, peak %ld kB\n",
              manager.c_str(), at_start, rss[1], rss.back(), peak);

  EXPECT_GE(residentKb(pid), 0) << manager << " died";
  EXPECT_GT(answered_at_end, 0u);
  EXPECT_EQ(valid, static_cast<std::size_t>(answered)) << "a well-formed image gave invalid features";
  // Latest image wins: what is answered is recent, not an ever older backlog.
  EXPECT_LT(newest_age, 0.5);
  // Memory flat: no more than 16 MB over what it held when the load began (a queue of 300 kB
  // images without bound grows by that within a tenth of a second at 1 kHz; it did, to 744 MB,
  // with the nodelet's queue size set to 0, unbounded).
  EXPECT_LT(peak - at_start, 16 * 1024) << "resident memory grew from " << at_start << " to " << peak << " kB";
  // ... and the manager still answers an image afterwards.
  const std::size_t before = answered;
  ASSERT_TRUE(fvs::spinUntil(
      [&] {
        std_msgs::Header header;
        header.stamp = wallStamp();
        sensor_msgs::Image image = *frames.front();
        image.header = header;
        info.header = header;
        camera.publish(image, info);
        return answered > before;
      },
      10.0));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_feature_extractor_load");
  return RUN_ALL_TESTS();
}
