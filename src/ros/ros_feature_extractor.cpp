#include "fuzzy_visual_servo/ros/ros_feature_extractor.h"

#include <cstdint>
#include <string>
#include <utility>

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/features/feature_overlay.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "fuzzy_visual_servo/ros/camera_input.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
RosFeatureExtractor::RosFeatureExtractor(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(std::move(nh)), pnh_(std::move(pnh)), name_(pnh_.getNamespace())
{
  // ~range_table: the camera the tables were calibrated with, in whose pixels the features are
  // measured (docs/paper_notes.md, "Tables that travel between cameras").
  if (pnh_.getParam("range_table", reference_source_) && !reference_source_.empty())
  {
    reference_ = estimation::calibratedCamera(io::loadRuleTable(reference_source_), reference_source_);
  }
  else
  {
    reference_source_.clear();
    ROS_WARN_NAMED(name_, "%s not set: the features are measured in each camera's own pixels, which the shipped tables "
                          "(made for one camera) do not fit unless it is theirs",
                   pnh_.resolveName("range_table").c_str());
  }
  image_is_rectified_ = pnh_.param("image_is_rectified", false);
  images_in_ = &diagnostics_.addRate("images in");
  features_out_ = &diagnostics_.addRate("features out");
  diagnostics_.addStatus("features", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { featuresStatus(s); });
  diagnostics_.addStatus("camera", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { cameraStatus(s); });
  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  reconfigure_ = std::make_unique<ReconfigureServer<FeatureExtractorConfig>>(
      pnh_, [this](FeatureExtractorConfig& c, uint32_t) {
        in_effect_(c, [this](const FeatureExtractorConfig& x) { configure(x); });
      });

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
  track_roi_ = c.track_roi;
}

void RosFeatureExtractor::connectCb()
{
  std::lock_guard<std::mutex> lock(connect_mutex_);
  if (features_pub_.getNumSubscribers() == 0 && debug_pub_.getNumSubscribers() == 0)
    camera_sub_.shutdown();
  else if (!camera_sub_)
    camera_sub_ = it_->subscribeCamera("image", 2,
                                       [this](const sensor_msgs::ImageConstPtr& image,
                                              const sensor_msgs::CameraInfoConstPtr& info) { imageCb(image, info); });
}

namespace
{
/// Why the pixels of an Image message cannot be read as its header says, or empty: cv_bridge
/// trusts step and the data's length, and reading past them is out of bounds.
std::string imageProblem(const sensor_msgs::Image& m)
{
  if (m.width == 0 || m.height == 0)
    return "";  // no pixels: the detector says so
  const int bytes = sensor_msgs::image_encodings::bitDepth(m.encoding) / 8 *
                    sensor_msgs::image_encodings::numChannels(m.encoding);
  if (std::uint64_t(m.step) < std::uint64_t(m.width) * std::uint64_t(bytes))
    return "step " + std::to_string(m.step) + " is less than width " + std::to_string(m.width) + " x " +
           std::to_string(bytes) + " bytes per pixel of " + m.encoding;
  if (std::uint64_t(m.data.size()) < std::uint64_t(m.step) * std::uint64_t(m.height))
    return "data holds " + std::to_string(m.data.size()) + " bytes, step x height is " +
           std::to_string(std::uint64_t(m.step) * m.height);
  return "";
}
}  // namespace

void RosFeatureExtractor::imageCb(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info)
{
  images_in_->tick();
  // Whatever the image or its camera_info hold, the answer is a features message: valid, or
  // not valid with the reason, so that the controller stops rather than the pipeline.
  try
  {
    process(image, info);
  }
  catch (const std::exception& e)
  {
    const std::string reason = std::string("bad_image: ") + camera_sub_.getTopic() + ": " + e.what();
    ROS_ERROR_THROTTLE_NAMED(5.0, name_, "%s", reason.c_str());
    features::QuadFeatures invalid;
    invalid.reason = reason;
    publish(invalid, image->header);
  }
}

void RosFeatureExtractor::publish(const features::QuadFeatures& f, const std_msgs::Header& header)
{
  if (features_pub_.getNumSubscribers() > 0)
  {
    features_pub_.publish(toMsg(f, header));
    features_out_->tick();
  }
  std::lock_guard<std::mutex> lock(answer_mutex_);
  last_answer_ = f;
}

void RosFeatureExtractor::featuresStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  features::QuadFeatures f;
  {
    std::lock_guard<std::mutex> lock(answer_mutex_);
    f = last_answer_;
  }
  if (f.valid && f.reason.empty())
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "the square is in view");
  else if (f.valid)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, f.reason);
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   f.reason.empty() ? "no image answered yet" : "no square in view: " + f.reason);
  status.add("valid", f.valid);
  if (f.valid)
  {
    status.add("F3 [px^2]", f.f3);
    status.add("F1, F2 [px]", std::to_string(f.f1) + ", " + std::to_string(f.f2));
  }
}

void RosFeatureExtractor::cameraStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::optional<CameraInput> input;
  std::string refused;
  {
    std::lock_guard<std::mutex> lock(tracker_mutex_);
    input = camera_input_;
    refused = refused_;
  }
  std::string topic = "(not subscribed: nobody listens to features)";
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    if (camera_sub_)
      topic = camera_sub_.getTopic();
  }
  status.add("image topic", topic);
  status.add("tables' camera", reference_source_.empty() ? std::string("(none: ~range_table not set)") : reference_source_);
  if (!refused.empty())
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, refused);
  else if (!input)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no camera_info read yet");
  else if (!reference_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "features in the camera's own pixels: no tables' camera to measure them in");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                   *reference_ == input->intrinsics ? "the tables' camera"
                                                    : "another camera than the tables': its features rescaled to theirs");
  if (input)
  {
    const CameraIntrinsics& k = input->intrinsics;
    status.add("camera fx, fy, cx, cy [px]", std::to_string(k.fx) + ", " + std::to_string(k.fy) + ", " +
                                                 std::to_string(k.cx) + ", " + std::to_string(k.cy));
    status.add("camera model", input->mode);
  }
}

void RosFeatureExtractor::process(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info)
{
  const bool rectified = image_is_rectified_ || topicIsRectified(camera_sub_.getTopic());
  const std::string problem = imageProblem(*image);
  if (!problem.empty())
    throw std::invalid_argument(problem);
  const cv_bridge::CvImageConstPtr cv_image =
      cv_bridge::toCvShare(image, image->encoding == "bgr8" ? "bgr8" : "mono8");
  features::QuadDetectorConfig config;
  bool track = true;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    config = detector_config_;
    track = track_roi_;
  }
  features::QuadFeatures result;
  {
    std::lock_guard<std::mutex> lock(tracker_mutex_);
    const bool new_camera = !camera_input_ || !sameCamera(*info, tracker_info_);
    if (new_camera)
    {
      // A camera_info that is no camera throws here: answered as a bad image (imageCb), and
      // read again with the next one.
      camera_input_ = cameraInput(*info, rectified);
      tracker_info_ = *info;
      ROS_INFO_NAMED(name_, "%s (%s): %s", camera_sub_.getTopic().c_str(), camera_sub_.getInfoTopic().c_str(),
                     camera_input_->mode.c_str());
    }
    if (new_camera || (!tracker_ && refused_.empty()) || (tracker_ && config != tracker_config_))
    {
      tracker_config_ = config;
      const CameraIntrinsics& k = camera_input_->intrinsics;
      try
      {
        tracker_ = std::make_unique<features::FeatureTracker>(config, k, track, reference_);
        if (camera_input_->edge_lens)
          tracker_->setLens(camera_input_->edge_lens);
        else
          tracker_->setLens(camera_input_->lens);
        refused_.clear();
        if (new_camera && reference_ && *reference_ != k)
          ROS_INFO_NAMED(name_, "camera_info of %s (fx %.6g, fy %.6g, cx %.6g, cy %.6g px) is not the camera of %s "
                         "(fx %.6g, fy %.6g, cx %.6g, cy %.6g px): its features are measured in that camera's pixels",
                         camera_sub_.getInfoTopic().c_str(), k.fx, k.fy, k.cx, k.cy, reference_source_.c_str(),
                         reference_->fx, reference_->fy, reference_->cx, reference_->cy);
      }
      catch (const std::invalid_argument& e)
      {
        tracker_.reset();
        refused_ = std::string("camera_refused: ") + camera_sub_.getInfoTopic() +
                   (reference_source_.empty() ? "" : " with " + reference_source_) + ": " + e.what();
        ROS_ERROR_NAMED(name_, "%s", refused_.c_str());
      }
    }
    if (tracker_)
    {
      tracker_->setEnabled(track);
      result = tracker_->extract(cv_image->image, image->header.stamp.toSec());
    }
    else
    {
      result = features::invalidFeatures(refused_, reference_ ? *reference_ : CameraIntrinsics());
    }
  }
  publish(result, image->header);
  // The image is answered; a debug image that cannot be drawn (e.g. of an empty image) is only
  // logged, so that no second, contradicting features message follows.
  if (debug_pub_.getNumSubscribers() > 0 && !cv_image->image.empty())
  {
    try
    {
      // Drawn on this camera's image: the features' corners back from the tables' pixels.
      CameraIntrinsics pinhole;
      {
        std::lock_guard<std::mutex> lock(tracker_mutex_);
        pinhole = camera_input_->intrinsics;  // the image was answered, so it was read
      }
      const bool rescaled = result.valid && reference_ && *reference_ != pinhole;
      const features::QuadFeatures drawn =
          rescaled ? features::computeImageFeatures(features::toReferencePixels(result.corners, *reference_, pinhole),
                                                    pinhole)
                   : result;
      debug_pub_.publish(cv_bridge::CvImage(image->header, "bgr8", features::drawFeatureOverlay(cv_image->image, drawn))
                             .toImageMsg());
    }
    catch (const std::exception& e)
    {
      ROS_WARN_THROTTLE_NAMED(5.0, name_, "features/debug_image not drawn: %s", e.what());
    }
  }
}

}  // namespace fuzzy_visual_servo
