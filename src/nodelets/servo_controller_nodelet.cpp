#include <algorithm>
#include <cmath>
#include <ctime>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>

#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/CameraMotion.h"
#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/PoseEstimate.h"
#include "fuzzy_visual_servo/ServoControllerConfig.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/experiments/training.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"
#include "fuzzy_visual_servo/learning/online_learning.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/control/trajectory_sample_recorder.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fuzzy_visual_servo
{
/// features + estimate of the same image -> camera_motion (stamped with that image, which is what
/// the simulator's lockstep waits for), servo_state, and trajectory_samples while in D->T.
/// Every image is answered, with zero motion when idle, arrived or lost. With ~learn, a trial is
/// one of the paper's learning trials (§3): in D->T an FmfnnTrainer of the trial's class learns
/// Eq. (11) online and gives the approach step; after the trajectory's length plus
/// learning_hold_samples the trial ends (IDLE) and its network replaces the class's;
/// ~save_tables writes the learnt set.
class ServoControllerNodelet : public nodelet::Nodelet
{
  /// The three files the controller runs on, loaded and checked together.
  struct Tables
  {
    learning::FmfnnSetFile fmfnn;
    learning::TrajectoryLibraryFile trajectories;
    io::RuleTable range;
  };

  /// Unpaired messages kept per topic; in lockstep there is at most one in flight.
  static constexpr std::size_t kPairingQueue = 8;


  void onInit() override
  {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // Bad files at start-up are fatal: there is nothing older to fall back on.
    tables_ = loadTables();
    parameters_ = fixedParameters(*tables_);
    learning_ = makeLearning(*tables_);
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<ServoControllerConfig>>(pnh);
    reconfigure_->setCallback([this](ServoControllerConfig& c, uint32_t) { configure(c); });
    controller_ = makeController(*tables_, parameters_);
    recorder_ = std::make_unique<control::TrajectorySampleRecorder>(tables_->trajectories.library, parameters_.sample_period);

    motion_pub_ = nh.advertise<CameraMotion>("camera_motion", 10);
    state_pub_ = nh.advertise<ServoState>("servo_state", 10);
    sample_pub_ = nh.advertise<FeatureTrajectorySample>("trajectory_samples", 100);
    // Latched, so that a bag recorded at any time holds the desired trajectories retraining needs.
    reference_pub_ = nh.advertise<ReferenceTrajectories>("reference_trajectories", 1, true);
    publishReferenceTrajectories();
    features_sub_ = nh.subscribe<ImageFeatures>("features", 10, [this](const ImageFeatures::ConstPtr& m) {
      arrive(m, &features_, &estimates_, &last_features_stamp_);
    });
    estimate_sub_ = nh.subscribe<PoseEstimate>("estimate", 10, [this](const PoseEstimate::ConstPtr& m) {
      arrive(m, &estimates_, &features_, &last_estimate_stamp_);
    });
    using Trigger = std_srvs::Trigger;
    start_srv_ = pnh.advertiseService<Trigger::Request, Trigger::Response>(
        "start", [this](Trigger::Request&, Trigger::Response& res) {
          res.success = start(&res.message);
          return true;
        });
    stop_srv_ = pnh.advertiseService<Trigger::Request, Trigger::Response>(
        "stop", [this](Trigger::Request&, Trigger::Response& res) {
          res.success = stop(&res.message);
          return true;
        });
    reload_srv_ = pnh.advertiseService<Trigger::Request, Trigger::Response>(
        "reload_tables", [this](Trigger::Request&, Trigger::Response& res) {
          res.success = reload(&res.message);
          return true;
        });
    save_srv_ = pnh.advertiseService<Trigger::Request, Trigger::Response>(
        "save_tables", [this](Trigger::Request&, Trigger::Response& res) {
          res.success = save(&res.message);
          return true;
        });
  }

  void publishReferenceTrajectories()
  {
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    reference_pub_.publish(bag_io::toMsg(tables_->trajectories, requiredPath("trajectory_library_file"), header));
  }

  std::string requiredPath(const std::string& name) const
  {
    std::string path;
    if (!getPrivateNodeHandle().getParam(name, path))
      throw std::runtime_error(getPrivateNodeHandle().resolveName(name) + ": parameter not set (path of a table file)");
    return path;
  }

  std::shared_ptr<const Tables> loadTables() const
  {
    auto tables = std::make_shared<const Tables>(
        Tables{ learning::loadFmfnnSet(requiredPath("fmfnn_file")),
                learning::loadTrajectoryLibrary(requiredPath("trajectory_library_file")),
                io::loadRuleTable(requiredPath("range_table")) });
    if (tables->fmfnn.set.size() != tables->trajectories.library.size())
      throw std::invalid_argument(requiredPath("fmfnn_file") + " has " + std::to_string(tables->fmfnn.set.size()) +
                                  " networks but " + requiredPath("trajectory_library_file") + " has " +
                                  std::to_string(tables->trajectories.library.size()) +
                                  " trajectory classes: the files do not belong together");
    return tables;
  }

  /// The parameters that are not dynamically reconfigurable; F3^D and the sampling period
  /// default to what the trajectory library was recorded with.
  control::ServoParameters fixedParameters(const Tables& tables) const
  {
    const ros::NodeHandle& pnh = getPrivateNodeHandle();
    const learning::TrajectoryLibrary& library = tables.trajectories.library;
    control::ServoParameters p = parameters_;
    // As the headless experiments: F3^D of the class that passes D at full speed, where an
    // approach at full speed has to begin braking.
    p.f3_at_d = pnh.param("f3_at_d", library.trajectory(experiments::fullSpeedClass(library)).f3_at_d);
    p.sample_period = pnh.param("sample_period", library.samplePeriod());
    p.target_distance = pnh.param("target_distance", p.target_distance);
    p.lag_pole = pnh.param("lag_pole", p.lag_pole);
    p.pitch_and_roll_actuated = pnh.param("pitch_and_roll_actuated", p.pitch_and_roll_actuated);
    try
    {
      p.law = control::parseControlLaw(pnh.param("law", control::toString(control::kDefaultLaw)));
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument(pnh.resolveName("law") + ": " + e.what());
    }
    return p;
  }

  /// ~learn (none when false), ~learn_class, ~learning_rule, ~eta, ~credit_delay,
  /// ~learning_hold_samples over the tables' networks; the learning parameters default to those
  /// fmfnn_file records (retrain's defaults too).
  /// @throws std::invalid_argument naming the parameter
  std::unique_ptr<learning::OnlineLearning> makeLearning(const Tables& tables) const
  {
    const ros::NodeHandle& pnh = getPrivateNodeHandle();
    if (!pnh.param("learn", false))
      return nullptr;
    learning::OnlineLearning::Options o;
    o.trajectory_class = pnh.param("learn_class", -1);
    o.parameters = learning::recordedLearningParameters(tables.fmfnn.provenance, learning::LearningParameters());
    std::string rule;
    if (pnh.getParam("learning_rule", rule))
      o.parameters.rule = learning::parseLearningRule(rule);
    o.parameters.eta = pnh.param("eta", o.parameters.eta);
    o.parameters.credit_delay = std::size_t(std::max(0, pnh.param("credit_delay", int(o.parameters.credit_delay))));
    o.hold_samples = std::size_t(std::max(0, pnh.param("learning_hold_samples", int(o.hold_samples))));
    try
    {
      return std::make_unique<learning::OnlineLearning>(tables.trajectories.library, tables.fmfnn.set, o);
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument(pnh.resolveName("learn") + " with " + requiredPath("trajectory_library_file") +
                                  ": " + e.what());
    }
  }

  static std::unique_ptr<control::ServoController> makeController(const Tables& tables,
                                                                  const control::ServoParameters& parameters)
  {
    return std::make_unique<control::ServoController>(tables.fmfnn.set, tables.range, parameters);
  }

  void configure(const ServoControllerConfig& c)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    control::ServoParameters p = parameters_;
    p.kp = c.kp;
    p.position_tolerance = c.position_tolerance;
    p.angle_tolerance = c.angle_tolerance;
    p.approach_step = c.approach_step;
    p.max_translation = c.max_translation;
    p.max_rotation = c.max_rotation;
    p.roll_gain = c.roll_gain;
    p.track = c.track;
    p.predict_target_motion = c.predict_target_motion;
    p.target_position_gain = c.target_position_gain;
    p.target_velocity_gain = c.target_velocity_gain;
    try
    {
      if (controller_)
      {
        // A servo under way keeps what start() gave it (a learning trial its class's A->D step,
        // F3^D and law).
        control::ServoParameters running = p;
        running.f3_at_d = controller_->parameters().f3_at_d;
        running.approach_step = controller_->parameters().approach_step;
        running.law = controller_->parameters().law;
        running.predict_target_motion = controller_->parameters().predict_target_motion;
        controller_->setParameters(running);
      }
      parameters_ = p;
    }
    catch (const std::exception& e)
    {
      NODELET_ERROR("parameters unchanged: %s", e.what());
    }
  }

  bool start(std::string* message)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A learning trial of a given class is run as experiment train runs it: the paper's law,
    // A->D at the class's speed, D->T from its F3^D; any other servo with the parameters given.
    control::ServoParameters p = parameters_;
    if (learning_ && learning_->trajectoryClass())
      p = control::learningTrialParameters(
          p, tables_->range, tables_->trajectories.library.trajectory(*learning_->trajectoryClass()));
    controller_->setParameters(p);
    controller_->start();
    ++trial_;
    recorder_->reset();
    if (learning_)
      learning_->beginTrial();
    *message = std::string(learning_ ? "learning " : "") + "trial " + std::to_string(trial_);
    NODELET_INFO("servo started, %s", message->c_str());
    return true;
  }

  bool stop(std::string* message)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    controller_->stop();
    recorder_->reset();
    if (learning_)
      learning_->abortTrial();  // an unfinished learning trial teaches nothing
    *message = "stopped in trial " + std::to_string(trial_);
    NODELET_INFO("servo %s", message->c_str());
    return true;
  }

  bool reload(std::string* message)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const control::ServoPhase phase = controller_->phase();
    if (phase != control::ServoPhase::Idle && phase != control::ServoPhase::Arrived)
    {
      *message = std::string("tables unchanged: the servo is in ") + control::phaseName(phase) +
                 "; call stop first, a servo keeps the tables it started with";
      NODELET_ERROR("reload_tables: %s", message->c_str());
      return false;
    }
    try
    {
      auto fresh = loadTables();
      const control::ServoParameters parameters = fixedParameters(*fresh);
      auto learning = makeLearning(*fresh);
      auto controller = makeController(*fresh, parameters);
      tables_ = fresh;
      parameters_ = parameters;
      learning_ = std::move(learning);
      controller_ = std::move(controller);
      recorder_ = std::make_unique<control::TrajectorySampleRecorder>(tables_->trajectories.library, parameters_.sample_period);
      publishReferenceTrajectories();
      *message = "loaded " + requiredPath("fmfnn_file") + ", " + requiredPath("trajectory_library_file") + ", " +
                 requiredPath("range_table");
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

  /// Exact-stamp pairing of features and estimate, the estimate carrying its features' header.
  /// Each topic arrives in order, so once a stamp is paired everything older is dead; a stamp
  /// older than the last one of its topic means the clock went back (a bag played in a loop, or a
  /// simulator whose clock restarts at a reset, which ScaraSim's does not): everything waiting is
  /// then dropped.
  template <class Mine, class Other>
  void arrive(const boost::shared_ptr<const Mine>& msg, std::map<ros::Time, boost::shared_ptr<const Mine>>* mine,
              std::map<ros::Time, boost::shared_ptr<const Other>>* other, ros::Time* last_stamp)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time stamp = msg->header.stamp;
    if (stamp < *last_stamp)
    {
      mine->clear();
      recorder_->reset();
    }
    *last_stamp = stamp;
    const auto match = other->find(stamp);
    if (match == other->end())
    {
      (*mine)[stamp] = msg;
      if (mine->size() > kPairingQueue)
      {
        NODELET_WARN_THROTTLE(5.0, "%s at t = %.3f s was never paired, dropped",
                              ros::message_traits::DataType<Mine>::value(), mine->begin()->first.toSec());
        mine->erase(mine->begin());
      }
      return;
    }
    const boost::shared_ptr<const Other> partner = match->second;
    other->erase(other->begin(), std::next(match));
    mine->erase(mine->begin(), mine->lower_bound(stamp));
    if constexpr (std::is_same_v<Mine, ImageFeatures>)
      answer(*msg, *partner);
    else
      answer(*partner, *msg);
  }

  /// ~save_tables: the set with the networks learnt since the tables were loaded, atomically to
  /// ~learned_fmfnn_file (never over fmfnn_file, the trusted table).
  bool save(std::string* message)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string path;
    if (!getPrivateNodeHandle().getParam("learned_fmfnn_file", path) || path.empty())
    {
      *message = getPrivateNodeHandle().resolveName("learned_fmfnn_file") + ": parameter not set (where to save)";
      return false;
    }
    if (path == requiredPath("fmfnn_file"))
    {
      *message = path + " is fmfnn_file, the table the controller was loaded from: save elsewhere";
      return false;
    }
    try
    {
      if (!learning_)
        throw std::invalid_argument("~learn is false: no learning trials, nothing learnt to save");
      learning::FmfnnSetFile file = tables_->fmfnn;
      file.set = learning_->networks();
      const learning::LearningParameters& l = learning_->options().parameters;
      file.provenance.tool = "fuzzy_visual_servo/ServoController online learning";
      file.provenance.parameters["initial_table"] = requiredPath("fmfnn_file");
      file.provenance.parameters["learning_trials"] = std::to_string(learning_->completedTrials());
      file.provenance.parameters["learning_rule"] = learning::toString(l.rule);
      file.provenance.setParameter("eta", l.eta);
      file.provenance.parameters["credit_delay"] = std::to_string(l.credit_delay);
      file.provenance.date = wallDate();
      learning::saveFmfnnSet(file, path);
      *message = "saved " + path + " (" + std::to_string(learning_->completedTrials()) + " learning trials)";
      NODELET_INFO("%s", message->c_str());
      return true;
    }
    catch (const std::exception& e)
    {
      *message = std::string("nothing saved: ") + e.what();
      NODELET_ERROR("save_tables: %s", message->c_str());
      return false;
    }
  }

  static std::string wallDate()
  {
    const std::time_t now = std::time(nullptr);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    return text;
  }

  /// One visual sample; called with mutex_ held.
  void answer(const ImageFeatures& features, const PoseEstimate& estimate)
  {
    std::optional<learning::TrajectorySample> learnt;
    control::ApproachStepSource learning_step;
    if (learning_ && learning_->inTrial())
      learning_step = [&](double f3) {
        learnt = learning_->step(f3, controller_->status().delta_f3);
        return learnt->commanded_dx3;
      };
    const control::ServoCommand command = controller_->update(fromMsg(features), fromMsg(estimate), learning_step);
    const control::ServoStatus& status = command.status;
    const std_msgs::Header& header = features.header;
    motion_pub_.publish(toMsg(command.increment, header));

    // A learning trial's samples are its trainer's records, which retrain replays exactly.
    const control::TrajectorySampleRecorder::Record record = recorder_->observe(status, header.stamp.toSec(), trial_);
    std::optional<learning::TrajectorySample> sample = learnt ? learnt : record.sample;
    if (sample)
    {
      sample->trial = trial_;
      sample_pub_.publish(toMsg(*sample, header));
    }
    const double f3_reference = learnt ? learnt->f3_reference : record.f3_reference;
    state_pub_.publish(toMsg(status, trial_, f3_reference, header));
    // The trial's last sample ended it: the class's network is the learnt one from now on.
    if (learnt && !learning_->inTrial())
    {
      controller_->setNetworks(learning_->networks());
      controller_->stop();
      NODELET_INFO("learning trial %zu of class %zu done after %zu D->T samples; its network is updated", trial_,
                   learnt->trajectory_class, learnt->t + 1);
    }
  }

  std::mutex mutex_;
  std::shared_ptr<const Tables> tables_;
  control::ServoParameters parameters_;
  std::unique_ptr<control::ServoController> controller_;
  std::size_t trial_ = 0;
  std::unique_ptr<control::TrajectorySampleRecorder> recorder_;  ///< over tables_->trajectories
  std::unique_ptr<learning::OnlineLearning> learning_;  ///< with ~learn; over tables_, since they were loaded

  std::map<ros::Time, ImageFeatures::ConstPtr> features_;
  std::map<ros::Time, PoseEstimate::ConstPtr> estimates_;
  ros::Time last_features_stamp_, last_estimate_stamp_;

  std::unique_ptr<dynamic_reconfigure::Server<ServoControllerConfig>> reconfigure_;
  ros::Publisher motion_pub_, state_pub_, sample_pub_, reference_pub_;
  ros::Subscriber features_sub_, estimate_sub_;
  ros::ServiceServer start_srv_, stop_srv_, reload_srv_, save_srv_;
};

}  // namespace fuzzy_visual_servo

PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::ServoControllerNodelet, nodelet::Nodelet)
