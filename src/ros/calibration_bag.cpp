#include "fuzzy_visual_servo/ros/calibration_bag.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include "fuzzy_visual_servo/SweepView.h"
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
}  // namespace

CalibrationRecording readCalibrationBag(const std::string& path, const features::QuadDetectorConfig& detector,
                                        const CalibrationBagTopics& topics)
{
  CalibrationRecording out;
  bag_io::readCheckedBag(path, [&](const rosbag::Bag& bag) {
    std::map<ros::Time, sensor_msgs::Image::ConstPtr> images;
    std::map<ros::Time, sensor_msgs::CameraInfo::ConstPtr> infos;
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
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.image))))
      if (const auto i = m.instantiate<sensor_msgs::Image>())
        images[i->header.stamp] = i;
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.camera_info))))
      if (const auto i = m.instantiate<sensor_msgs::CameraInfo>())
        infos[i->header.stamp] = i;
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(bag_io::topicNames(topics.views))))
      if (const auto v = m.instantiate<SweepView>())
        views.push_back(v);
    if (views.empty())
      throw std::runtime_error(path + ": no " + topics.views +
                               " message: not a recording of the calibration sweeps (launch/record_sweep.launch)");

    std::optional<sensor_msgs::CameraInfo> camera_info;
    std::optional<features::FeatureExtractor> extractor;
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
      if (!camera_info)
      {
        camera_info = *info->second;
        const CameraInput input = cameraInput(*camera_info, false);
        out.camera = input.intrinsics;
        extractor.emplace(detector, input.intrinsics);
        if (input.edge_lens)
          extractor->setLens(input.edge_lens);
        else
          extractor->setLens(input.lens);
      }
      else if (!sameCamera(*info->second, *camera_info))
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
      const cv_bridge::CvImageConstPtr cv =
          cv_bridge::toCvShare(image->second, image->second->encoding == "bgr8" ? "bgr8" : "mono8");
      const features::QuadFeatures f = extractor->extract(cv->image);
      if (!f.valid)
        throw std::runtime_error(at(path, topics.image, stamp) + ": no square in the view " + v->sweep + " = " +
                                 std::to_string(v->setting) + ": " + f.reason);
      out.views.add(view, f);
    }
  });
  return out;
}

}  // namespace fuzzy_visual_servo
