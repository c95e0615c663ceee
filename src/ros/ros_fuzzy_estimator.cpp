#include "fuzzy_visual_servo/ros/ros_fuzzy_estimator.h"

#include <geometry_msgs/PoseStamped.h>
#include <tf2_eigen/tf2_eigen.h>

#include <utility>

#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/parameters.h"
#include "fuzzy_visual_servo/ros/reload_service.h"

namespace fuzzy_visual_servo
{
RosFuzzyEstimator::RosFuzzyEstimator(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(std::move(nh)), pnh_(std::move(pnh)), name_(pnh_.getNamespace())
{
  // A bad table at start-up is fatal: there is nothing older to fall back on.
  table_paths_ = tablePaths();
  tables_ = estimation::loadEstimatorTables(table_paths_);
  features_in_ = &diagnostics_.addRate("features in");
  estimate_out_ = &diagnostics_.addRate("estimate out");
  diagnostics_.addStatus("tables", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { tablesStatus(s); });
  diagnostics_.addStatus("estimate", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { estimateStatus(s); });
  reconfigure_ = std::make_unique<ReconfigureServer<FuzzyEstimatorConfig>>(
      pnh_, [this](FuzzyEstimatorConfig& c, uint32_t) {
        in_effect_(c, [this](const FuzzyEstimatorConfig& x) {
          std::lock_guard<std::mutex> lock(mutex_);
          config_ = x;
        });
      });
  estimate_pub_ = nh_.advertise<PoseEstimate>("estimate", 10);
  // The estimate in the standard types too: the square's pose in the camera's optical frame.
  pose_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("estimate_pose", 10);
  estimate_frame_ = pnh_.param<std::string>("estimate_frame", "object_estimate");
  features_sub_ =
      nh_.subscribe<ImageFeatures>("features", 10, [this](const ImageFeatures::ConstPtr& m) { featuresCb(*m); });
  reload_srv_ = std::make_unique<OffPathTriggerService>(pnh_, "reload_tables", [this](std::string* m) { return reload(m); });
}

estimation::EstimatorTablePaths RosFuzzyEstimator::tablePaths() const
{
  return { ros_parameters::requiredPath(pnh_, "yaw_table"), ros_parameters::requiredPath(pnh_, "pitch_table"),
           ros_parameters::requiredPath(pnh_, "range_table") };
}

bool RosFuzzyEstimator::reload(std::string* message)
{
  try
  {
    const estimation::EstimatorTablePaths paths = tablePaths();
    auto fresh = estimation::loadEstimatorTables(paths);
    std::lock_guard<std::mutex> lock(mutex_);
    tables_ = fresh;
    table_paths_ = paths;
    *message = "loaded " + paths.yaw + ", " + paths.pitch + ", " + paths.range;
    ROS_INFO_NAMED(name_, "%s", message->c_str());
    return true;
  }
  catch (const std::exception& e)
  {
    *message = printableReply(std::string("tables unchanged: ") + e.what());
    ROS_ERROR_NAMED(name_, "reload_tables: %s", message->c_str());
    return false;
  }
}

void RosFuzzyEstimator::tablesStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::shared_ptr<const estimation::EstimatorTables> tables;
  estimation::EstimatorTablePaths paths;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tables = tables_;
    paths = table_paths_;
  }
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "rule tables loaded");
  addTableProvenance(status, "yaw table", paths.yaw, tables->yaw.provenance);
  addTableProvenance(status, "pitch table", paths.pitch, tables->pitch.provenance);
  addTableProvenance(status, "range table", paths.range, tables->range.provenance);
}

void RosFuzzyEstimator::estimateStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (last_valid_)
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "estimating");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no estimate: " + last_reason_);
  status.add("valid", last_valid_);
}

void RosFuzzyEstimator::featuresCb(const ImageFeatures& msg)
{
  features_in_->tick();
  std::shared_ptr<const estimation::EstimatorTables> tables;
  estimation::EstimatorParameters parameters;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tables = tables_;
    parameters.roll_scale = config_.roll_scale;
    parameters.perspective_size_correction = config_.perspective_size_correction;
  }
  estimation::FuzzyEstimate estimate;
  try
  {
    estimate = estimation::FuzzyPoseEstimator(tables, parameters).estimate(fromMsg(msg));
  }
  catch (const std::exception& e)
  {
    // Features from elsewhere may hold anything: the estimate says it is not valid, and why.
    estimate = estimation::FuzzyEstimate();
    estimate.reason = std::string("estimator_error: ") + e.what();
    ROS_ERROR_THROTTLE_NAMED(5.0, name_, "features at t = %.3f s: %s", msg.header.stamp.toSec(), e.what());
  }
  estimate_pub_.publish(toMsg(estimate, msg.header));
  estimate_out_->tick();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_valid_ = estimate.valid;
    last_reason_ = estimate.reason;
  }
  if (!estimate.valid)
    return;
  const Eigen::Isometry3d square = estimation::objectPoseInCamera(estimate);
  if (pose_pub_.getNumSubscribers() > 0)
  {
    geometry_msgs::PoseStamped pose;
    pose.header = msg.header;
    pose.pose = tf2::toMsg(square);
    pose_pub_.publish(pose);
  }
  if (!estimate_frame_.empty() && !msg.header.frame_id.empty())
  {
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(square);
    t.header = msg.header;
    t.child_frame_id = estimate_frame_;
    broadcaster_.sendTransform(t);
  }
}

}  // namespace fuzzy_visual_servo
