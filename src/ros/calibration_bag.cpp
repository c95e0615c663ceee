#include "fuzzy_visual_servo/ros/calibration_bag.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "fuzzy_visual_servo/IdentificationCommand.h"
#include "fuzzy_visual_servo/SweepView.h"
#include "fuzzy_visual_servo/estimation/square_pnp.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/ros/camera_input.h"

namespace fuzzy_visual_servo
{
namespace
{
std::string at(const std::string& path, const std::string& topic, const ros::Time& stamp)
{
  return path + ": " + topic + " at t = " + std::to_string(stamp.toSec()) + " s";
}

/// The messages of `topic` (under any of its recorded spellings) by their header's stamp.
template <typename Message>
std::map<ros::Time, typename Message::ConstPtr> stampedMessages(const rosbag::Bag& bag, const std::string& topic)
{
  std::map<ros::Time, typename Message::ConstPtr> messages;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topic))))
    if (const auto i = m.instantiate<Message>())
      messages[i->header.stamp] = i;
  return messages;
}

/// The features of a recorded camera's images, as the FeatureExtractor nodelet measures them on a
/// raw image with that camera_info.
class RecordedCamera
{
public:
  RecordedCamera(const sensor_msgs::CameraInfo& info, const features::QuadDetectorConfig& detector)
    : info_(info), input_(cameraInput(info, false)), extractor_(detector, input_.intrinsics)
  {
    if (input_.edge_lens)
      extractor_.setLens(input_.edge_lens);
    else
      extractor_.setLens(input_.lens);
  }

  const sensor_msgs::CameraInfo& info() const { return info_; }
  const CameraIntrinsics& intrinsics() const { return input_.intrinsics; }

  features::QuadFeatures measure(const sensor_msgs::Image::ConstPtr& image)
  {
    const cv_bridge::CvImageConstPtr cv = cv_bridge::toCvShare(image, image->encoding == "bgr8" ? "bgr8" : "mono8");
    return extractor_.extract(cv->image);
  }

private:
  sensor_msgs::CameraInfo info_;
  CameraInput input_;
  features::FeatureExtractor extractor_;
};
}  // namespace

CalibrationRecording readCalibrationBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                        const CalibrationBagTopics& topics)
{
  CalibrationRecording out;
  bag_io::readCheckedBag(path, [&](const rosbag::Bag& bag) {
    std::vector<SweepView::ConstPtr> views;
    // Every transform of the recording, for the square's pose in the image's frame at each view.
    ros::Duration span(1.0);
    {
      rosbag::View all(bag);
      if (all.size() > 0)
        span = all.getEndTime() - all.getBeginTime() + ros::Duration(10.0);
    }
    tf2::BufferCore tf(span);
    std::vector<std::string> tf_topics = bag_io::topicNames("tf");
    for (const std::string& t : bag_io::topicNames("tf_static"))
      tf_topics.push_back(t);
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(tf_topics)))
      if (const auto t = m.instantiate<tf2_msgs::TFMessage>())
        for (const geometry_msgs::TransformStamped& x : t->transforms)
          tf.setTransform(x, path, m.getTopic().find("static") != std::string::npos);
    const auto images = stampedMessages<sensor_msgs::Image>(bag, topics.image);
    const auto infos = stampedMessages<sensor_msgs::CameraInfo>(bag, topics.camera_info);
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.views))))
      if (const auto v = m.instantiate<SweepView>())
        views.push_back(v);
    if (views.empty())
      throw std::runtime_error(path + ": no " + topics.views +
                               " message: not a recording of the calibration sweeps (launch/record_sweep.launch)");

    std::optional<RecordedCamera> camera;
    for (const SweepView::ConstPtr& v : views)
    {
      const ros::Time stamp = v->header.stamp;
      const std::optional<estimation::SweepKind> kind = estimation::parseSweepKind(v->sweep);
      if (!kind)
        throw std::runtime_error(at(path, topics.views, stamp) + ": sweep '" + v->sweep + "' is none of yaw, pitch, range");
      const auto image = images.find(stamp);
      if (image == images.end())
        throw std::runtime_error(at(path, topics.views, stamp) + ": no image of that stamp on " + topics.image);
      const auto info = infos.find(stamp);
      if (info == infos.end())
        throw std::runtime_error(at(path, topics.views, stamp) + ": no camera_info of that stamp on " + topics.camera_info);
      if (!camera)
      {
        camera.emplace(*info->second, detector);
        out.camera = camera->intrinsics();
      }
      else if (!sameCamera(*info->second, camera->info()))
        throw std::runtime_error(at(path, topics.camera_info, stamp) +
                                 ": another camera than the recording's first view: one camera per calibration");
      // The square's pose in the image's frame from TF, against the view's setting.
      const estimation::SweepView view{ *kind, v->setting };
      Eigen::Isometry3d camera_to_object;
      try
      {
        camera_to_object =
            tf2::transformToEigen(tf.lookupTransform(image->second->header.frame_id, topics.object_frame, stamp));
      }
      catch (const tf2::TransformException& e)
      {
        throw std::runtime_error(at(path, topics.views, stamp) + ": no TF " + image->second->header.frame_id + " -> " +
                                 topics.object_frame + " at the view's stamp: " + e.what());
      }
      const estimation::ViewError error = estimation::viewError(view, camera_to_object, topics.target_distance);
      if (!(error.angle <= topics.angle_tolerance) || !(error.distance <= topics.distance_tolerance))
        throw std::runtime_error(at(path, topics.views, stamp) + ": TF puts the square of the view " + v->sweep + " = " +
                                 std::to_string(v->setting) + (*kind == estimation::SweepKind::Range ? " m" : " rad") +
                                 " " + std::to_string(error.angle) + " rad and " + std::to_string(error.distance) +
                                 " m off the view's relative pose, beyond " + std::to_string(topics.angle_tolerance) +
                                 " rad or " + std::to_string(topics.distance_tolerance) +
                                 " m: the camera, or the square, was not where the view says");
      out.worst_angle_error = std::max(out.worst_angle_error, error.angle);
      out.worst_distance_error = std::max(out.worst_distance_error, error.distance);
      const features::QuadFeatures f = camera->measure(image->second);
      if (!f.valid)
        throw std::runtime_error(at(path, topics.image, stamp) + ": no square in the view " + v->sweep + " = " +
                                 std::to_string(v->setting) + ": " + f.reason);
      out.views.add(view, f);
    }
  });
  return out;
}

bool holdsIdentificationMoves(const std::string& path, const IdentificationBagTopics& topics)
{
  bool holds = false;
  bag_io::readCheckedBag(path, [&](const rosbag::Bag& bag) {
    holds = rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.commands))).size() > 0;
  });
  return holds;
}

IdentificationRecording readIdentificationBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                              const IdentificationBagTopics& topics)
{
  IdentificationRecording out;
  bag_io::readCheckedBag(path, [&](const rosbag::Bag& bag) {
    const auto images = stampedMessages<sensor_msgs::Image>(bag, topics.image);
    const auto infos = stampedMessages<sensor_msgs::CameraInfo>(bag, topics.camera_info);
    // The commands by move, in the order recorded.
    std::map<std::uint32_t, std::vector<IdentificationCommand::ConstPtr>> moves;
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.commands))))
      if (const auto c = m.instantiate<IdentificationCommand>())
        moves[c->run].push_back(c);
    if (moves.empty())
      throw std::runtime_error(path + ": no " + topics.commands +
                               " message: not a recording of identification moves (launch/record_sweep.launch "
                               "identification_samples:=N)");
    // First what needs no image: each move whole, its images one period apart.
    std::vector<double> periods;
    for (const auto& [run, commands] : moves)
      for (std::size_t k = 0; k < commands.size(); ++k)
      {
        const IdentificationCommand& c = *commands[k];
        if (c.sample != k)
          throw std::runtime_error(at(path, topics.commands, c.header.stamp) + ": move " + std::to_string(run) +
                                   " sample " + std::to_string(c.sample) + " where sample " + std::to_string(k) +
                                   " was due: a move's images must be recorded one after the other, none lost");
        if (!std::isfinite(c.command))
          throw std::runtime_error(at(path, topics.commands, c.header.stamp) + ": command is not finite");
        if (k > 0)
          periods.push_back((c.header.stamp - commands[k - 1]->header.stamp).toSec());
      }
    if (periods.empty())
      throw std::runtime_error(path + ": " + topics.commands + ": no move of two images or more");
    std::vector<double> sorted = periods;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    out.visual_period = sorted[sorted.size() / 2];
    for (const double period : periods)
      if (!(std::abs(period - out.visual_period) <= 0.1 * out.visual_period))
        throw std::runtime_error(path + ": " + topics.commands + ": two images of a move " + std::to_string(period) +
                                 " s apart where the median is " + std::to_string(out.visual_period) +
                                 " s: the moves' images must be one visual period apart");
    // Then each image's distance to the square, from the image alone.
    std::optional<RecordedCamera> camera;
    for (const auto& [run, commands] : moves)
    {
      learning::IdentificationRun samples;
      for (const IdentificationCommand::ConstPtr& c : commands)
      {
        const ros::Time stamp = c->header.stamp;
        const auto image = images.find(stamp);
        if (image == images.end())
          throw std::runtime_error(at(path, topics.commands, stamp) + ": no image of that stamp on " + topics.image);
        const auto info = infos.find(stamp);
        if (info == infos.end())
          throw std::runtime_error(at(path, topics.commands, stamp) + ": no camera_info of that stamp on " +
                                   topics.camera_info);
        if (!camera)
          camera.emplace(*info->second, detector);
        else if (!sameCamera(*info->second, camera->info()))
          throw std::runtime_error(at(path, topics.camera_info, stamp) +
                                   ": another camera than the recording's first image: one camera per recording");
        const features::QuadFeatures f = camera->measure(image->second);
        learning::IdentificationSample s;
        s.command = c->command;
        s.distance = std::numeric_limits<double>::quiet_NaN();
        if (f.valid)
          s.distance = estimation::squarePoseFromCorners(f, topics.object_side).translation().z();
        else
          ++out.lost;
        ++out.images;
        samples.push_back(s);
      }
      out.runs.push_back(std::move(samples));
    }
  });
  return out;
}

}  // namespace fuzzy_visual_servo
