#ifndef FUZZY_VISUAL_SERVO_ROS_ROS_FUZZY_ESTIMATOR_H
#define FUZZY_VISUAL_SERVO_ROS_ROS_FUZZY_ESTIMATOR_H

#include <memory>
#include <mutex>
#include <string>

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include "fuzzy_visual_servo/ros/nodelet_diagnostics.h"
#include "fuzzy_visual_servo/ros/reconfigure.h"
#include "fuzzy_visual_servo/FuzzyEstimatorConfig.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/ros/reload_service.h"

namespace fuzzy_visual_servo
{
/// features -> estimate (PoseEstimate, same header), with the rule tables named by ~yaw_table,
/// ~pitch_table, ~range_table and the focal lengths the features carry. ~reload_tables validates
/// the files now named and swaps only when all three are good. dynamic_reconfigure on pnh
/// (cfg/FuzzyEstimator.cfg).
class RosFuzzyEstimator
{
public:
  /// @throws std::runtime_error or std::invalid_argument naming the parameter or file.
  RosFuzzyEstimator(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  estimation::EstimatorTablePaths tablePaths() const;
  bool reload(std::string* message);
  void featuresCb(const ImageFeatures& msg);
  /// The diagnostics' statuses: the tables in use and where they came from, the last estimate.
  void tablesStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  void estimateStatus(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, pnh_;
  std::string name_;  ///< for the log
  /// /diagnostics: the features' and estimates' rates, the tables, the last estimate.
  NodeletDiagnostics diagnostics_{ nh_, pnh_ };
  diagnostic_updater::FrequencyStatus* features_in_ = nullptr;
  diagnostic_updater::FrequencyStatus* estimate_out_ = nullptr;
  std::mutex mutex_;
  std::shared_ptr<const estimation::EstimatorTables> tables_;
  estimation::EstimatorTablePaths table_paths_;  ///< the files tables_ came from
  bool last_valid_ = false;                       ///< of the last estimate published
  std::string last_reason_ = "no features answered yet";
  FuzzyEstimatorConfig config_;
  /// What reconfigure_ reports is what is in effect: a refused configuration is written back.
  ReconfigureInEffect<FuzzyEstimatorConfig> in_effect_{ name_ };
  std::unique_ptr<ReconfigureServer<FuzzyEstimatorConfig>> reconfigure_;
  ros::Publisher estimate_pub_, pose_pub_;
  tf2_ros::TransformBroadcaster broadcaster_;
  std::string estimate_frame_;  ///< ~estimate_frame: the TF child frame of the estimated square; empty: no TF
  ros::Subscriber features_sub_;
  /// ~reload_tables, served on its own thread: reading the files never delays an image.
  std::unique_ptr<OffPathTriggerService> reload_srv_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_ROS_FUZZY_ESTIMATOR_H
