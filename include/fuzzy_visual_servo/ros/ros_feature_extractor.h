#ifndef FUZZY_VISUAL_SERVO_ROS_ROS_FEATURE_EXTRACTOR_H
#define FUZZY_VISUAL_SERVO_ROS_ROS_FEATURE_EXTRACTOR_H

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include "fuzzy_visual_servo/ros/camera_input.h"
#include "fuzzy_visual_servo/ros/nodelet_diagnostics.h"
#include "fuzzy_visual_servo/ros/reconfigure.h"
#include "fuzzy_visual_servo/FeatureExtractorConfig.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/features/quad_detector.h"

namespace fuzzy_visual_servo
{
/// camera/image_raw + camera_info -> features (ImageFeatures, with the intrinsics of the
/// camera_info) and features/debug_image. Subscribes only while somebody listens, as
/// image_proc's nodelets do. dynamic_reconfigure on pnh (cfg/FeatureExtractor.cfg). An image it
/// cannot read (wrong encoding, step or length, a camera_info without a usable K) is answered
/// with features that are not valid, the reason naming the topic, and logged (throttled). With
/// `track_roi` (default) the square is searched near where it was in the previous image
/// (features::FeatureTracker); the track is dropped when the detector settings or the intrinsics
/// change, and when the images are not consecutive by their stamps (ScaraSim's reset jumps its
/// clock by a second or more).
class RosFeatureExtractor
{
public:
  RosFeatureExtractor(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void configure(const FeatureExtractorConfig& config);
  void connectCb();
  void imageCb(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info);
  /// @throws for an image or camera_info that cannot be read
  void process(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info);
  /// The answer to an image on features, and what the diagnostics report of it.
  void publish(const features::QuadFeatures& features, const std_msgs::Header& header);
  /// The diagnostics' statuses: the last answer, and the camera against the tables'.
  void featuresStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  void cameraStatus(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, pnh_;
  std::string name_;  ///< for the log
  /// /diagnostics: the images' and features' rates, the last answer, the camera.
  NodeletDiagnostics diagnostics_{ nh_, pnh_ };
  diagnostic_updater::FrequencyStatus* images_in_ = nullptr;
  diagnostic_updater::FrequencyStatus* features_out_ = nullptr;
  std::mutex answer_mutex_;
  features::QuadFeatures last_answer_;  ///< the last features published; none yet: not valid, no reason
  std::unique_ptr<image_transport::ImageTransport> it_;
  /// What reconfigure_ reports is what is in effect: a refused configuration is written back.
  ReconfigureInEffect<FeatureExtractorConfig> in_effect_{ name_ };
  std::unique_ptr<ReconfigureServer<FeatureExtractorConfig>> reconfigure_;
  std::mutex connect_mutex_, config_mutex_;
  features::QuadDetectorConfig detector_config_;
  bool track_roi_ = true;
  /// The tracker and what it was made for; process() holds tracker_mutex_ while it uses it.
  std::mutex tracker_mutex_;
  std::unique_ptr<features::FeatureTracker> tracker_;
  features::QuadDetectorConfig tracker_config_;
  /// The camera_info the tracker was made for (K, D, P, distortion model) and whether the image
  /// is rectified: a change of either makes a new one.
  sensor_msgs::CameraInfo tracker_info_;
  std::optional<CameraInput> camera_input_;  ///< how tracker_info_ is read
  bool image_is_rectified_ = false;          ///< ~image_is_rectified
  /// The camera the rule tables were calibrated with (~range_table's), in whose pixels the
  /// features are measured; none without ~range_table: the camera's own pixels.
  std::optional<CameraIntrinsics> reference_;
  std::string reference_source_;
  /// Why the camera of tracker_info_ was refused (too coarse for the tables); empty when served.
  std::string refused_;
  image_transport::CameraSubscriber camera_sub_;
  ros::Publisher features_pub_;
  image_transport::Publisher debug_pub_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_ROS_FEATURE_EXTRACTOR_H
