#include "fuzzy_visual_servo/ros/ros_feature_extractor.h"

#include <utility>

#include <cv_bridge/cv_bridge.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/features/feature_overlay.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
RosFeatureExtractor::RosFeatureExtractor(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(std::move(nh)), pnh_(std::move(pnh)), name_(pnh_.getNamespace())
{
  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<FeatureExtractorConfig>>(pnh_);
  reconfigure_->setCallback([this](FeatureExtractorConfig& c, uint32_t) { configure(c); });

  std::lock_guard<std::mutex> lock(connect_mutex_);
  const auto connect = [this] { connectCb(); };
  features_pub_ = nh_.advertise<ImageFeatures>(
      "features", 10, [connect](const ros::SingleSubscriberPublisher&) { connect(); },
      [connect](const ros::SingleSubscriberPublisher&) { connect(); });
  debug_pub_ = it_->advertise(
      "features/debug_image", 1, [connect](const image_transport::SingleSubscriberPublisher&) { connect(); },
      [connect](const image_transport::SingleSubscriberPublisher&) { connect(); });
}

void RosFeatureExtractor::configure(const FeatureExtractorConfig& c)
{
  features::QuadDetectorConfig d;
  d.threshold_mode = c.threshold_mode == 0 ? features::ThresholdMode::Otsu : features::ThresholdMode::Fixed;
  d.fixed_threshold = c.threshold_value;
  d.min_area = c.min_area;
  d.subpixel_window = c.subpixel_window;
  d.ambiguity_ratio = c.ambiguity_ratio;
  d.decimation = c.decimation;
  std::lock_guard<std::mutex> lock(config_mutex_);
  detector_config_ = d;
}

void RosFeatureExtractor::connectCb()
{
  std::lock_guard<std::mutex> lock(connect_mutex_);
  if (features_pub_.getNumSubscribers() == 0 && debug_pub_.getNumSubscribers() == 0)
    camera_sub_.shutdown();
  else if (!camera_sub_)
    camera_sub_ = it_->subscribeCamera("camera/image_raw", 2,
                                       [this](const sensor_msgs::ImageConstPtr& image,
                                              const sensor_msgs::CameraInfoConstPtr& info) { imageCb(image, info); });
}

void RosFeatureExtractor::imageCb(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info)
{
  cv_bridge::CvImageConstPtr cv_image;
  CameraIntrinsics intrinsics;
  try
  {
    cv_image = cv_bridge::toCvShare(image, image->encoding == "bgr8" ? "bgr8" : "mono8");
    intrinsics = intrinsicsFromCameraInfo(*info);
  }
  catch (const std::exception& e)
  {
    ROS_ERROR_THROTTLE_NAMED(5.0, name_, "dropping image on %s: %s", camera_sub_.getTopic().c_str(), e.what());
    return;
  }
  features::QuadDetectorConfig config;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    config = detector_config_;
  }
  const features::QuadFeatures result = features::FeatureExtractor(config, intrinsics).extract(cv_image->image);
  if (features_pub_.getNumSubscribers() > 0)
    features_pub_.publish(toMsg(result, image->header));
  if (debug_pub_.getNumSubscribers() > 0)
    debug_pub_.publish(
        cv_bridge::CvImage(image->header, "bgr8", features::drawFeatureOverlay(cv_image->image, result)).toImageMsg());
}

}  // namespace fuzzy_visual_servo
