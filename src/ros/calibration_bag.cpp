#include "fuzzy_visual_servo/ros/calibration_bag.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "fuzzy_visual_servo/IdentificationCommand.h"
#include "fuzzy_visual_servo/LinearMoveImage.h"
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

/// A recording's images and their camera_infos by stamp, all of one camera, whose features are
/// measured as the FeatureExtractor measures them.
class RecordedImages
{
public:
  RecordedImages(const rosbag::Bag& bag, const std::string& path, const std::string& image_topic,
                 const std::string& info_topic, const features::QuadDetectorConfig& detector)
    : path_(path)
    , image_topic_(image_topic)
    , info_topic_(info_topic)
    , detector_(detector)
    , images_(stampedMessages<sensor_msgs::Image>(bag, image_topic))
    , infos_(stampedMessages<sensor_msgs::CameraInfo>(bag, info_topic))
  {
  }

  /// The image of `stamp`, which a message on `record_topic` names.
  /// @throws std::runtime_error naming the bag, the topic and the stamp: no image or no
  ///         camera_info of that stamp, or another camera than the recording's first image's.
  const sensor_msgs::Image::ConstPtr& image(const ros::Time& stamp, const std::string& record_topic)
  {
    const auto image = images_.find(stamp);
    if (image == images_.end())
      throw std::runtime_error(at(path_, record_topic, stamp) + ": no image of that stamp on " + image_topic_);
    const auto info = infos_.find(stamp);
    if (info == infos_.end())
      throw std::runtime_error(at(path_, record_topic, stamp) + ": no camera_info of that stamp on " + info_topic_);
    if (!camera_)
      camera_.emplace(*info->second, detector_);
    else if (!sameCamera(*info->second, camera_->info()))
      throw std::runtime_error(at(path_, info_topic_, stamp) +
                               ": another camera than the recording's first image: one camera per recording");
    return image->second;
  }

  /// The features of an image image() returned.
  features::QuadFeatures measure(const sensor_msgs::Image::ConstPtr& image) { return camera_->measure(image); }

  /// The pinhole of the images returned so far.
  const CameraIntrinsics& camera() const { return camera_->intrinsics(); }

private:
  std::string path_, image_topic_, info_topic_;
  features::QuadDetectorConfig detector_;
  std::map<ros::Time, sensor_msgs::Image::ConstPtr> images_;
  std::map<ros::Time, sensor_msgs::CameraInfo::ConstPtr> infos_;
  std::optional<RecordedCamera> camera_;
};

/// A move's images are numbered 0, 1, 2, ... in the order recorded.
void requireSampleNumber(std::uint32_t sample, std::size_t k, std::uint32_t run, const std::string& path,
                         const std::string& topic, const ros::Time& stamp)
{
  if (sample != k)
    throw std::runtime_error(at(path, topic, stamp) + ": move " + std::to_string(run) + " sample " +
                             std::to_string(sample) + " where sample " + std::to_string(k) +
                             " was due: a move's images must be recorded one after the other, none lost");
}

/// Every transform of a recording (tf and tf_static), to look up at the stamps of its images.
std::unique_ptr<tf2::BufferCore> recordedTransforms(const rosbag::Bag& bag, const std::string& path)
{
  ros::Duration span(1.0);
  {
    rosbag::View all(bag);
    if (all.size() > 0)
      span = all.getEndTime() - all.getBeginTime() + ros::Duration(10.0);
  }
  auto tf = std::make_unique<tf2::BufferCore>(span);
  std::vector<std::string> tf_topics = bag_io::topicNames("tf");
  for (const std::string& t : bag_io::topicNames("tf_static"))
    tf_topics.push_back(t);
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(tf_topics)))
    if (const auto t = m.instantiate<tf2_msgs::TFMessage>())
      for (const geometry_msgs::TransformStamped& x : t->transforms)
        tf->setTransform(x, path, m.getTopic().find("static") != std::string::npos);
  return tf;
}

/// The pose of `source` in `target` at `stamp` from a recording's TF.
/// @throws std::runtime_error "<bag>: <topic> at t = ... s: no TF target -> source at <what>: ..."
Eigen::Isometry3d recordedPose(const tf2::BufferCore& tf, const std::string& target, const std::string& source,
                               const ros::Time& stamp, const std::string& path, const std::string& topic,
                               const std::string& what)
{
  try
  {
    return tf2::transformToEigen(tf.lookupTransform(target, source, stamp));
  }
  catch (const tf2::TransformException& e)
  {
    throw std::runtime_error(at(path, topic, stamp) + ": no TF " + target + " -> " + source + " at " + what + ": " +
                             e.what());
  }
}

/// The median of the gaps between consecutive stamps of each run, every gap within 10 % of it.
/// @throws std::runtime_error naming the bag and the topic otherwise, or when no run has two.
double evenVisualPeriod(const std::vector<std::vector<ros::Time>>& runs, const std::string& path,
                        const std::string& topic)
{
  std::vector<double> periods;
  for (const std::vector<ros::Time>& stamps : runs)
    for (std::size_t k = 1; k < stamps.size(); ++k)
      periods.push_back((stamps[k] - stamps[k - 1]).toSec());
  if (periods.empty())
    throw std::runtime_error(path + ": " + topic + ": no move of two images or more");
  std::vector<double> sorted = periods;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double period = sorted[sorted.size() / 2];
  for (const double p : periods)
    if (!(std::abs(p - period) <= 0.1 * period))
      throw std::runtime_error(path + ": " + topic + ": two images of a move " + std::to_string(p) +
                               " s apart where the median is " + std::to_string(period) +
                               " s: the moves' images must be one visual period apart");
  return period;
}
}  // namespace

CalibrationRecording readCalibrationBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                        const CalibrationBagTopics& topics)
{
  CalibrationRecording out;
  bag_io::readCheckedBag(path, [&](const rosbag::Bag& bag) {
    std::vector<SweepView::ConstPtr> views;
    // Every transform of the recording, for the square's pose in the image's frame at each view.
    const std::unique_ptr<tf2::BufferCore> tf = recordedTransforms(bag, path);
    RecordedImages images(bag, path, topics.image, topics.camera_info, detector);
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.views))))
      if (const auto v = m.instantiate<SweepView>())
        views.push_back(v);
    if (views.empty())
      throw std::runtime_error(path + ": no " + topics.views +
                               " message: not a recording of the calibration sweeps (launch/record_sweep.launch)");

    for (const SweepView::ConstPtr& v : views)
    {
      const ros::Time stamp = v->header.stamp;
      const std::optional<estimation::SweepKind> kind = estimation::parseSweepKind(v->sweep);
      if (!kind)
        throw std::runtime_error(at(path, topics.views, stamp) + ": sweep '" + v->sweep + "' is none of yaw, pitch, range");
      const sensor_msgs::Image::ConstPtr& image = images.image(stamp, topics.views);
      // The square's pose in the image's frame from TF, against the view's setting.
      const estimation::SweepView view{ *kind, v->setting };
      const Eigen::Isometry3d camera_to_object = recordedPose(*tf, image->header.frame_id, topics.object_frame, stamp,
                                                              path, topics.views, "the view's stamp");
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
      const features::QuadFeatures f = images.measure(image);
      if (!f.valid)
        throw std::runtime_error(at(path, topics.image, stamp) + ": no square in the view " + v->sweep + " = " +
                                 std::to_string(v->setting) + ": " + f.reason);
      out.views.add(view, f);
    }
    out.camera = images.camera();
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
    std::vector<std::vector<ros::Time>> stamps;
    for (const auto& [run, commands] : moves)
    {
      stamps.emplace_back();
      for (std::size_t k = 0; k < commands.size(); ++k)
      {
        const IdentificationCommand& c = *commands[k];
        requireSampleNumber(c.sample, k, run, path, topics.commands, c.header.stamp);
        if (!std::isfinite(c.command))
          throw std::runtime_error(at(path, topics.commands, c.header.stamp) + ": command is not finite");
        stamps.back().push_back(c.header.stamp);
      }
    }
    out.visual_period = evenVisualPeriod(stamps, path, topics.commands);
    // Then each image's distance to the square, from the image alone.
    RecordedImages images(bag, path, topics.image, topics.camera_info, detector);
    for (const auto& [run, commands] : moves)
    {
      learning::IdentificationRun samples;
      for (const IdentificationCommand::ConstPtr& c : commands)
      {
        const ros::Time stamp = c->header.stamp;
        const features::QuadFeatures f = images.measure(images.image(stamp, topics.commands));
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

LinearMoveBagRecording readLinearMoveBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                      const LinearMoveBagTopics& topics)
{
  LinearMoveBagRecording out;
  bag_io::readCheckedBag(path, [&](const rosbag::Bag& bag) {
    std::map<std::uint32_t, std::vector<LinearMoveImage::ConstPtr>> moves;
    std::vector<std::uint32_t> order;
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.moves))))
      if (const auto i = m.instantiate<LinearMoveImage>())
      {
        if (moves.find(i->run) == moves.end())
          order.push_back(i->run);
        moves[i->run].push_back(i);
      }
    if (moves.empty())
      throw std::runtime_error(path + ": no " + topics.moves +
                               " message: not a recording of linear moves (launch/record_sweep.launch "
                               "linear_move_starts:=[[x, y, z], ...])");
    std::vector<std::vector<ros::Time>> stamps;
    for (const std::uint32_t run : order)
    {
      const std::vector<LinearMoveImage::ConstPtr>& images = moves.at(run);
      stamps.emplace_back();
      for (std::size_t k = 0; k < images.size(); ++k)
      {
        const LinearMoveImage& i = *images[k];
        requireSampleNumber(i.sample, k, run, path, topics.moves, i.header.stamp);
        if (!std::isfinite(i.plan_time) || !std::isfinite(i.deceleration_start_time) ||
            !std::isfinite(i.start.x + i.start.y + i.start.z + i.target.x + i.target.y + i.target.z))
          throw std::runtime_error(at(path, topics.moves, i.header.stamp) + ": plan_time, deceleration_start_time, "
                                   "start or target is not finite");
        stamps.back().push_back(i.header.stamp);
      }
    }
    out.visual_period = evenVisualPeriod(stamps, path, topics.moves);
    const std::unique_ptr<tf2::BufferCore> tf = recordedTransforms(bag, path);
    RecordedImages images(bag, path, topics.image, topics.camera_info, detector);
    for (const std::uint32_t run : order)
    {
      const std::vector<LinearMoveImage::ConstPtr>& records = moves.at(run);
      RecordedLinearMove move;
      move.run = run;
      tf2::fromMsg(records.front()->start, move.start);
      tf2::fromMsg(records.front()->target, move.target);
      move.deceleration_start_time = records.front()->deceleration_start_time;
      move.complete = records.back()->last;
      for (const LinearMoveImage::ConstPtr& r : records)
      {
        const ros::Time stamp = r->header.stamp;
        const sensor_msgs::Image::ConstPtr& image = images.image(stamp, topics.moves);
        const Eigen::Vector3d position = recordedPose(*tf, r->world_frame, image->header.frame_id, stamp, path,
                                                      topics.moves, "the image's stamp")
                                             .translation();
        const features::QuadFeatures f = images.measure(image);
        if (!f.valid)
          throw std::runtime_error(at(path, topics.image, stamp) + ": no square in an image of linear move " +
                                   std::to_string(run) + ": " + f.reason);
        move.time.push_back(r->plan_time);
        move.f3.push_back(f.f3);
        move.distance_to_target.push_back((position - move.target).norm());
        ++out.images;
      }
      out.moves.push_back(std::move(move));
    }
    out.camera = images.camera();
  });
  return out;
}

}  // namespace fuzzy_visual_servo
