#include "fuzzy_visual_servo/ros/ros_servo_controller.h"

#include <algorithm>
#include <ctime>
#include <limits>
#include <utility>

#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/CameraMotion.h"
#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ReferenceTrajectories.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/parameters.h"
#include "fuzzy_visual_servo/ros/reload_service.h"
#include "fuzzy_visual_servo/ros/twist_frames.h"

namespace fuzzy_visual_servo
{
namespace
{
/// Unpaired messages kept per topic; in lockstep there is at most one in flight.
constexpr std::size_t kPairingQueue = 8;

std::string wallDate()
{
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

/// plantDifferences(model, learnt), comma separated; empty when they are the same.
std::string modelDifferences(const Plant& model, const Plant& learnt)
{
  std::string text;
  for (const std::string& d : plantDifferences(model, learnt))
    text += (text.empty() ? "" : ", ") + d;
  return text;
}

/// The robot model a session's parameters hold (control::withPlantModel()'s fields), the rest
/// of the plant the tables were learnt on.
Plant modelOf(const control::ServoParameters& p, const Plant& learnt)
{
  Plant model = learnt;
  model.visual_period = p.sample_period;
  model.command_delay_samples = p.command_delay_samples;
  model.lag_pole = p.lag_pole;
  return model;
}

using Trigger = std_srvs::Trigger;

/// A ~service answering Trigger with `body`.
template <class Body>
ros::ServiceServer advertiseTrigger(ros::NodeHandle& pnh, const std::string& name, Body body)
{
  return pnh.advertiseService<Trigger::Request, Trigger::Response>(
      name, [body](Trigger::Request&, Trigger::Response& res) {
        res.success = body(&res.message);
        return true;
      });
}
}  // namespace

RosServoController::RosServoController(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(std::move(nh)), pnh_(std::move(pnh)), name_(pnh_.getNamespace()), pairing_(kPairingQueue)
{
  image_age_from_stamp_ = pnh_.param("image_age_from_stamp", image_age_from_stamp_);
  session_ = makeSession(control::ServoParameters(), 0);
  reconfigure_ = std::make_unique<ReconfigureServer<ServoControllerConfig>>(
      pnh_, [this](ServoControllerConfig& c, uint32_t) {
        in_effect_(c, [this](const ServoControllerConfig& x) { configure(x); });
      });

  features_in_ = &diagnostics_.addRate("features in");
  commands_out_ = &diagnostics_.addRate("camera_motion out");
  diagnostics_.addStatus("servo", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { servoStatus(s); });
  diagnostics_.addStatus("tables", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { tablesStatus(s); });
  last_state_.phase_name = "IDLE";

  motion_pub_ = nh_.advertise<CameraMotion>("camera_motion", 10);
  twist_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("camera_twist", 10);
  twist_frame_ = pnh_.param<std::string>("twist_frame", "");
  if (!twist_frame_.empty())
  {
    tf_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh_);
  }
  // Deep queues for what a recorder or a supervisor must see every message of (retrain learns
  // from each sample; a lost one is a gap), when the simulator runs far faster than real time
  // and a subscriber's process is slow for a moment.
  state_pub_ = nh_.advertise<ServoState>("servo_state", 1000);
  sample_pub_ = nh_.advertise<FeatureTrajectorySample>("trajectory_samples", 10000);
  // Latched, so that a bag recorded at any time holds the desired trajectories retraining needs.
  reference_pub_ = nh_.advertise<ReferenceTrajectories>("reference_trajectories", 1, true);
  publishReferenceTrajectories();
  features_sub_ = nh_.subscribe<ImageFeatures>("features", 10, [this](const ImageFeatures::ConstPtr& m) {
    features_in_->tick();
    std::lock_guard<std::mutex> lock(mutex_);
    last_features_ = ros::WallTime::now();
    reported_no_features_ = false;
    const auto a = pairing_.addFirst(m);
    if (a.clock_went_back)
      features_arrival_.clear();
    if (!a.pair)
      features_arrival_[m->header.stamp] = last_features_;
    arrived(a, "features");
  });
  estimate_sub_ = nh_.subscribe<PoseEstimate>("estimate", 10, [this](const PoseEstimate::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    arrived(pairing_.addSecond(m), "estimate");
  });
  stale_after_ = pnh_.param("stale_timeout", stale_after_);
  if (!(stale_after_ > 0.0 && stale_after_ <= 60.0))
    throw std::invalid_argument(pnh_.resolveName("stale_timeout") + ": " + std::to_string(stale_after_) +
                                " is not within (0, 60] s");
  // Features come once a visual period: under two of them every input would be called stale.
  const double period = session_->parameters().sample_period;
  if (stale_after_ < 2.0 * period)
  {
    ROS_WARN_NAMED(name_, "%s: %.2f s is under two visual periods (sample period %.3f s); %.2f s is used",
                   pnh_.resolveName("stale_timeout").c_str(), stale_after_, period, 2.0 * period);
    stale_after_ = 2.0 * period;
  }
  last_features_ = ros::WallTime::now();
  stale_timer_ = nh_.createWallTimer(ros::WallDuration(std::max(0.01, stale_after_ / 4.0)),
                                     [this](const ros::WallTimerEvent&) { watchInputs(); });
  start_srv_ = advertiseTrigger(pnh_, "start", [this](std::string* m) { return start(m); });
  stop_srv_ = advertiseTrigger(pnh_, "stop", [this](std::string* m) { return stop(m); });
  reload_srv_ = std::make_unique<OffPathTriggerService>(pnh_, "reload_tables", [this](std::string* m) { return reload(m); });
  save_srv_ = advertiseTrigger(pnh_, "save_tables", [this](std::string* m) { return save(m); });
}

control::ServoTablePaths RosServoController::tablePaths() const
{
  return { ros_parameters::requiredPath(pnh_, "fmfnn_file"), ros_parameters::requiredPath(pnh_, "trajectory_library_file"),
           ros_parameters::requiredPath(pnh_, "range_table") };
}

std::unique_ptr<control::ServoSession> RosServoController::makeSession(const control::ServoParameters& tunable,
                                                                         std::size_t trials_before) const
{
  const control::ServoTablePaths paths = tablePaths();
  const std::shared_ptr<const control::ServoTables> tables = control::loadServoTables(paths);
  const learning::TrajectoryLibrary& library = tables->trajectories.library;
  // The parameters that are not dynamically reconfigurable; F3^D and the sampling period default
  // to what the trajectory library was recorded with (F3^D of the class that passes D at full
  // speed, where an approach at full speed has to begin braking, as in the experiments).
  control::ServoParameters p = tunable;
  p.f3_at_d = pnh_.param("f3_at_d", library.fullSpeedF3AtD());
  p.target_distance = pnh_.param("target_distance", p.target_distance);
  // The robot model is the plant the tables were learnt on; a parameter set on the server
  // overrides it, and says so.
  const Plant learnt = control::recordedPlant(*tables);
  Plant model = learnt;
  model.visual_period = pnh_.param("sample_period", model.visual_period);
  model.lag_pole = pnh_.param("lag_pole", model.lag_pole);
  model.command_delay_samples = pnh_.param("command_delay_samples", model.command_delay_samples);
  if (model != learnt)
  {
    const std::string differences = modelDifferences(model, learnt);
    ROS_WARN_NAMED(name_, "robot model from the parameters, not from the plant %s records (%s): %s",
                   paths.trajectory_library.c_str(),
                   tables->trajectories.plant ? "recorded" : "none recorded: the paper's",
                   differences.c_str());
  }
  p = control::withNetworksLearntOn(control::withPlantModel(p, model), learnt);
  p.pitch_and_roll_actuated = pnh_.param("pitch_and_roll_actuated", p.pitch_and_roll_actuated);
  p.law = ros_parameters::parsed(pnh_, "law", control::toString(control::kDefaultLaw), control::parseControlLaw);

  // ~learn, ~learn_class, ~learning_rule, ~eta, ~credit_delay, ~learning_hold_samples; the
  // learning parameters default to those fmfnn_file records (retrain's defaults too).
  std::optional<learning::OnlineLearning::Options> learning;
  if (pnh_.param("learn", false))
  {
    learning::OnlineLearning::Options o;
    o.trajectory_class = pnh_.param("learn_class", -1);
    o.parameters = learning::recordedLearningParameters(tables->fmfnn.provenance, learning::LearningParameters(),
                                                         paths.fmfnn);
    o.parameters.rule =
        ros_parameters::parsed(pnh_, "learning_rule", learning::toString(o.parameters.rule), learning::parseLearningRule);
    o.parameters.eta = pnh_.param("eta", o.parameters.eta);
    o.parameters.credit_delay = ros_parameters::count(pnh_, "credit_delay", o.parameters.credit_delay);
    o.hold_samples = ros_parameters::count(pnh_, "learning_hold_samples", o.hold_samples);
    learning = o;
  }
  try
  {
    return std::make_unique<control::ServoSession>(tables, p, learning, trials_before);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument(pnh_.getNamespace() + " with " + paths.fmfnn + " and " + paths.trajectory_library +
                                ": " + e.what());
  }
}

void RosServoController::publishReferenceTrajectories()
{
  std_msgs::Header header;
  header.stamp = ros::Time::now();
  reference_pub_.publish(toMsg(session_->tables().trajectories, session_->tables().paths.trajectory_library, header));
}

void RosServoController::configure(const ServoControllerConfig& c)
{
  std::lock_guard<std::mutex> lock(mutex_);
  ++configure_generation_;
  control::ServoParameters p = session_->parameters();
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
  session_->setParameters(p);  // refuses (throws) with nothing changed
}

bool RosServoController::start(std::string* message)
{
  std::lock_guard<std::mutex> lock(mutex_);
  try
  {
    *message = session_->start();
  }
  catch (const std::exception& e)
  {
    *message = std::string("not started: ") + e.what();
    ROS_ERROR_NAMED(name_, "start: %s", message->c_str());
    return false;
  }
  ROS_INFO_NAMED(name_, "servo started, %s", message->c_str());
  return true;
}

bool RosServoController::stop(std::string* message)
{
  std::lock_guard<std::mutex> lock(mutex_);
  *message = session_->stop();
  ROS_INFO_NAMED(name_, "servo %s", message->c_str());
  return true;
}

bool RosServoController::reload(std::string* message)
{
  // On the service's own thread (OffPathTriggerService): the files are read without the lock the
  // images take, and the new session is swapped in under it.
  const auto busy = [&] {
    const control::ServoPhase phase = session_->controller().phase();
    if (phase == control::ServoPhase::Idle || phase == control::ServoPhase::Arrived)
      return false;
    *message = std::string("tables unchanged: the servo is in ") + control::phaseName(phase) +
               "; call stop first, a servo keeps the tables it started with";
    ROS_ERROR_NAMED(name_, "reload_tables: %s", message->c_str());
    return true;
  };
  control::ServoParameters tunable;
  std::size_t trials = 0, generation = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy())
      return false;
    tunable = session_->parameters();
    trials = session_->trial();
    generation = configure_generation_;
  }
  try
  {
    std::unique_ptr<control::ServoSession> fresh = makeSession(tunable, trials);
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy())
      return false;
    if (generation != configure_generation_)  // reconfigured meanwhile: build on the new values
      fresh = makeSession(session_->parameters(), session_->trial());
    session_ = std::move(fresh);
    publishReferenceTrajectories();
    const control::ServoTablePaths& paths = session_->tables().paths;
    *message = "loaded " + paths.fmfnn + ", " + paths.trajectory_library + ", " + paths.range_table;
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

bool RosServoController::save(std::string* message)
{
  std::lock_guard<std::mutex> lock(mutex_);
  std::string path;
  if (!pnh_.getParam("learned_fmfnn_file", path) || path.empty())
  {
    *message = pnh_.resolveName("learned_fmfnn_file") + ": parameter not set (where to save)";
    return false;
  }
  if (path == session_->tables().paths.fmfnn)
  {
    *message = path + " is fmfnn_file, the table the controller was loaded from: save elsewhere";
    return false;
  }
  try
  {
    if (!session_->learning())
      throw std::invalid_argument(pnh_.resolveName("learn") + " is false: no learning trials, nothing learnt to save");
    learning::saveFmfnnSet(session_->learnedTables(wallDate()), path);
    *message = "saved " + path + " (" + std::to_string(session_->learning()->completedTrials()) + " learning trials)";
    ROS_INFO_NAMED(name_, "%s", message->c_str());
    return true;
  }
  catch (const std::exception& e)
  {
    *message = std::string("nothing saved: ") + e.what();
    ROS_ERROR_NAMED(name_, "save_tables: %s", message->c_str());
    return false;
  }
}

template <class Arrival>
void RosServoController::arrived(const Arrival& a, const char* topic)
{
  if (a.clock_went_back)
  {
    session_->clockWentBack();
    stale_answered_.clear();
  }
  if (a.dropped)
    ROS_WARN_THROTTLE_NAMED(5.0, name_, "%s at t = %.3f s was never paired, dropped", topic, a.dropped->toSec());
  // An estimate that comes after its features were answered as stale pairs with nothing new.
  if (a.pair && stale_answered_.erase(a.pair->first->header.stamp) == 0)
    answer(*a.pair->first, *a.pair->second);
}

void RosServoController::watchInputs()
{
  std::lock_guard<std::mutex> lock(mutex_);
  const control::ServoPhase phase = session_->controller().phase();
  const bool servoing = phase == control::ServoPhase::AToD || phase == control::ServoPhase::DToT ||
                        phase == control::ServoPhase::Lost;
  const ros::WallTime now = ros::WallTime::now();
  // The arrival times of features no longer waiting (paired, dropped, or before a clock jump).
  const std::optional<ros::Time> oldest = pairing_.oldestFirst();
  for (auto i = features_arrival_.begin(); i != features_arrival_.end() && (!oldest || i->first < *oldest);)
    i = features_arrival_.erase(i);
  if (oldest && features_arrival_.count(*oldest) > 0 && (now - features_arrival_.at(*oldest)).toSec() > stale_after_)
  {
    // Features without their estimate: answered as an image without the square, so that the
    // robot stops (the predictive law takes back what is under way) and the lockstep goes on.
    const ImageFeatures::ConstPtr features = pairing_.takeOldestFirst();
    if (!reported_stale_)
      ROS_ERROR_NAMED(name_, "input stale: the features of t = %.3f s got no estimate within %.2f s of wall time "
                      "(is the FuzzyEstimator running?); the servo reports LOST and commands no motion",
                      features->header.stamp.toSec(), stale_after_);
    reported_stale_ = true;
    PoseEstimate none;
    none.header = features->header;
    none.valid = false;
    none.reason = "stale: no estimate";
    stale_answered_.insert(features->header.stamp);
    while (stale_answered_.size() > 64)
      stale_answered_.erase(stale_answered_.begin());
    answer(*features, none);
    features_arrival_.erase(features->header.stamp);
    return;
  }
  if (servoing && (now - last_features_).toSec() > stale_after_)
  {
    // No image, so no command; the log says so, and servo_state once: the last image's state
    // again (its stamp: nothing newer was seen), LOST, "stale: no features".
    if (!reported_no_features_)
    {
      ROS_ERROR_NAMED(name_, "input stale: no features for %.2f s of wall time while servoing (is the simulator or "
                      "camera, or the FeatureExtractor, running?); no motion is commanded", (now - last_features_).toSec());
      ServoState lost = last_state_;
      lost.phase = ServoState::LOST;
      lost.phase_name = "LOST";
      lost.reason = "stale: no features";
      state_pub_.publish(lost);
    }
    reported_no_features_ = true;
  }
}

void RosServoController::publishCommand(const CameraIncrement& increment, const std_msgs::Header& header)
{
  motion_pub_.publish(toMsg(increment, header));
  commands_out_->tick();
  if (twist_pub_.getNumSubscribers() == 0)
    return;
  const double period = session_->parameters().sample_period;
  if (twist_frame_.empty() || twist_frame_ == header.frame_id)
  {
    twist_pub_.publish(toTwistMsg(increment, header, period));
    return;
  }
  // The same motion in the tool frame; without the link in TF the robot is commanded to stay.
  std::string why;
  const std::optional<CameraIncrement> in_frame = incrementInFrame(*tf_, increment, header.frame_id, twist_frame_, &why);
  if (!in_frame)
    ROS_ERROR_THROTTLE_NAMED(5.0, name_, "camera_twist in %s: %s; zero commanded", twist_frame_.c_str(), why.c_str());
  std_msgs::Header in_header = header;
  in_header.frame_id = twist_frame_;
  twist_pub_.publish(toTwistMsg(in_frame ? *in_frame : CameraIncrement(), in_header, period));
}

void RosServoController::answer(const ImageFeatures& features, const PoseEstimate& estimate)
{
  const std_msgs::Header& header = features.header;
  if (estimate.valid)
    reported_stale_ = false;
  control::SessionSample out;
  try
  {
    // The image's age from its stamp: one that arrives late is acted on as late.
    out = session_->update(fromMsg(features), fromMsg(estimate), header.stamp.toSec(),
                           image_age_from_stamp_ ? ros::Time::now().toSec() : std::numeric_limits<double>::quiet_NaN());
  }
  catch (const std::exception& e)
  {
    // The image is still answered, with no motion, so that the robot stops rather than waits.
    ROS_ERROR_THROTTLE_NAMED(5.0, name_, "image of t = %.3f s not servoed: %s", header.stamp.toSec(), e.what());
    publishCommand(CameraIncrement(), header);
    return;
  }
  publishCommand(out.command.increment, header);
  if (out.trajectory_sample)
    sample_pub_.publish(toMsg(*out.trajectory_sample, header));
  if (out.command.status.arrival_refused)
    ROS_WARN_THROTTLE_NAMED(5.0, name_, "not ARRIVED although the estimate is at T: the features say %s",
                            features.reason.c_str());
  last_state_ = toMsg(out.command.status, out.trial, out.f3_reference, header);
  last_features_reason_ = features.reason;
  state_pub_.publish(last_state_);
  if (out.trial_ended && out.trajectory_sample)
    ROS_INFO_NAMED(name_, "learning trial %zu of class %zu done after %zu D->T samples; its network is updated",
                   out.trial, out.trajectory_sample->trajectory_class, out.trajectory_sample->t + 1);
}

void RosServoController::servoStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  ServoState state;
  std::string reason;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state = last_state_;
    reason = last_features_reason_;
  }
  if (state.phase == ServoState::LOST)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "target lost, the robot stopped" + (reason.empty() ? std::string() : ": " + reason));
  else if (!reason.empty() && (state.phase == ServoState::D_TO_T || state.phase == ServoState::ARRIVED))
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no arrival on these features: " + reason);
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, state.phase_name);
  status.add("phase", state.phase_name);
  status.add("trial", state.trial);
  status.add("samples in phase", state.samples_in_phase);
  status.add("F3 [px^2]", state.f3);
  // The controller's own estimate: the truth is not known on a robot.
  status.add("estimated distance to T [mm]", 1000.0 * state.position_error);
}

void RosServoController::tablesStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::shared_ptr<const control::ServoTables> tables;
  control::ServoParameters p;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tables = session_->sharedTables();
    p = session_->parameters();
  }
  addTableProvenance(status, "fmfnn", tables->paths.fmfnn, tables->fmfnn.provenance);
  addTableProvenance(status, "trajectory library", tables->paths.trajectory_library, tables->trajectories.provenance);
  addTableProvenance(status, "range table", tables->paths.range_table, tables->range.provenance);
  status.add("law", control::toString(p.law));
  // The robot model against the plant the networks were learnt on (issue 22): the tables fit
  // the plant they were trained on.
  const Plant learnt = control::recordedPlant(*tables);
  status.add("robot model: sample period [s]", p.sample_period);
  status.add("robot model: command delay [samples]", p.command_delay_samples);
  status.add("robot model: lag pole [1/s]", p.lag_pole);
  const std::string differences = modelDifferences(modelOf(p, learnt), learnt);
  if (differences.empty())
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "tables loaded; the robot model is the plant they were learnt on");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "the robot model is not the plant the tables were learnt on (retrain for this robot): " + differences);
}

}  // namespace fuzzy_visual_servo
