#include <memory>
#include <mutex>

#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/FuzzyEstimatorConfig.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
/// features -> estimate, with the rule tables named by private parameters; reload_tables
/// validates the files now named by those parameters and swaps only when all three are good.
class FuzzyEstimatorNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // A bad table at start-up is fatal: there is nothing older to fall back on.
    tables_ = estimation::loadEstimatorTables(tablePaths());
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<FuzzyEstimatorConfig>>(pnh);
    reconfigure_->setCallback([this](FuzzyEstimatorConfig& c, uint32_t) {
      std::lock_guard<std::mutex> lock(mutex_);
      config_ = c;
    });
    estimate_pub_ = nh.advertise<PoseEstimate>("estimate", 10);
    features_sub_ = nh.subscribe<ImageFeatures>("features", 10,
                                                [this](const ImageFeatures::ConstPtr& m) { featuresCb(*m); });
    reload_srv_ = pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "reload_tables", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          res.success = reload(&res.message);
          return true;
        });
  }

  estimation::EstimatorTablePaths tablePaths() const
  {
    const ros::NodeHandle& pnh = getPrivateNodeHandle();
    estimation::EstimatorTablePaths p;
    for (auto [name, path] : { std::make_pair("yaw_table", &p.yaw), std::make_pair("pitch_table", &p.pitch),
                               std::make_pair("range_table", &p.range) })
      if (!pnh.getParam(name, *path))
        throw std::runtime_error(pnh.resolveName(name) + ": parameter not set (path of a rule table file)");
    return p;
  }

  bool reload(std::string* message)
  {
    try
    {
      const estimation::EstimatorTablePaths paths = tablePaths();
      auto fresh = estimation::loadEstimatorTables(paths);
      std::lock_guard<std::mutex> lock(mutex_);
      tables_ = fresh;
      *message = "loaded " + paths.yaw + ", " + paths.pitch + ", " + paths.range;
      NODELET_INFO("%s", message->c_str());
      return true;
    }
    catch (const std::exception& e)
    {
      *message = std::string("tables unchanged: ") + e.what();
      NODELET_ERROR("reload_tables: %s", message->c_str());
      return false;
    }
  }

  void featuresCb(const ImageFeatures& msg)
  {
    std::shared_ptr<const estimation::EstimatorTables> tables;
    estimation::EstimatorParameters parameters;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tables = tables_;
      parameters.focal_x = parameters.focal_y = config_.focal_length_px;
      parameters.roll_scale = config_.roll_scale;
      parameters.perspective_size_correction = config_.perspective_size_correction;
    }
    const estimation::FuzzyPoseEstimator estimator(tables, parameters);
    estimate_pub_.publish(toMsg(estimator.estimate(fromMsg(msg)), msg.header));
  }

  std::mutex mutex_;
  std::shared_ptr<const estimation::EstimatorTables> tables_;
  FuzzyEstimatorConfig config_;
  std::unique_ptr<dynamic_reconfigure::Server<FuzzyEstimatorConfig>> reconfigure_;
  ros::Publisher estimate_pub_;
  ros::Subscriber features_sub_;
  ros::ServiceServer reload_srv_;
};

}  // namespace fuzzy_visual_servo

PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::FuzzyEstimatorNodelet, nodelet::Nodelet)
