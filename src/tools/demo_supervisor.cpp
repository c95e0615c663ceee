// The demo's supervisor: servos the simulated camera from each test start A_i of the scenario to
// T in turn (simulator reset, then the controller's start), measures each run on the simulator's
// ground truth with the metrics of the headless `experiment servo`, prints a summary table and
// exits 0 iff every run arrived.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "fuzzy_visual_servo/ResetCamera.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "tool_support.h"

namespace fuzzy_visual_servo
{
namespace
{
/// One servo from a start.
struct RunResult
{
  std::string label;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();   ///< [m]
  std::size_t samples = 0;                           ///< visual samples of the run
  std::optional<experiments::ServoMetrics> metrics;  ///< unset when the run could not be measured
  std::string failure;                               ///< why it did not arrive or was not measured
};

class DemoSupervisor
{
public:
  DemoSupervisor() : pnh_("~")
  {
    scenario_ = sim::loadScenario(pnh_.param("scenario_file", tools::packageFile("config/scenario_paper.yaml")));
    controller_ = pnh_.param<std::string>("controller", "servo_controller");
    const experiments::ServoRunOptions defaults;
    const double period = scenario_.timing.visual_period;
    max_samples_ = std::size_t(std::max(1.0, pnh_.param("timeout", double(defaults.max_samples) * period) / period));
    settle_samples_ = std::size_t(std::max(0, pnh_.param("settle_samples", int(defaults.settle_samples))));
    wall_timeout_ = pnh_.param("wall_timeout", 300.0);
    start_count_ = std::size_t(std::max(0, pnh_.param("start_count", int(scenario_.points.test_starts.size()))));
    // Where the camera should end: T, looking at the square's centre.
    const Eigen::Vector3d to_object = scenario_.object.centre - scenario_.points.target;
    desired_.position = scenario_.points.target;
    desired_.yaw = std::atan2(to_object.y(), to_object.x());

    state_sub_ = nh_.subscribe<ServoState>("servo_state", 1000, [this](const ServoState::ConstPtr& m) {
      if (m->header.stamp < last_state_stamp_)
        ++clock_restarts_;
      last_state_stamp_ = m->header.stamp;
      states_.push_back(m);
      last_trial_ = std::max(last_trial_, m->trial);
    });
    truth_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
        "ground_truth/camera_pose", 4000, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
          // The simulator's clock restarts at every reset: what came before belongs to another run.
          if (m->header.stamp < last_truth_stamp_)
            truth_.clear();
          last_truth_stamp_ = m->header.stamp;
          truth_[m->header.stamp] = cameraPoseFromMsg(m->pose);
        });
  }

  int run()
  {
    for (const std::string& s : { std::string("reset"), controller_ + "/start" })
      if (!spinUntil([&] { return ros::service::exists(s, false); }, wall_timeout_))
      {
        std::cerr << "demo_supervisor: service " << nh_.resolveName(s) << " did not appear\n";
        return 1;
      }
    std::vector<RunResult> results;
    for (std::size_t i = 0; i < std::min(start_count_, scenario_.points.test_starts.size()); ++i)
      results.push_back(servoFrom("A" + std::to_string(i + 1), scenario_.points.test_starts[i]));
    const std::string text = summary(results);
    std::cout << "\n" << text << std::flush;
    const std::string file = pnh_.param<std::string>("summary_file", "");
    if (!file.empty() && !(std::ofstream(file) << text))
      std::cerr << "demo_supervisor: cannot write " << file << "\n";
    return allArrived(results) ? 0 : 1;
  }

private:
  /// The optical centre and the heading of the line of sight (optical z) of a camera pose.
  static bool allArrived(const std::vector<RunResult>& results)
  {
    return !results.empty() && std::all_of(results.begin(), results.end(), [](const RunResult& r) {
             return r.metrics && r.metrics->arrived;
           });
  }

  template <class Done>
  bool spinUntil(Done done, double wall_seconds)
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_seconds);
    while (ros::ok() && !done() && ros::WallTime::now() < deadline)
    {
      ros::spinOnce();
      ros::WallDuration(0.0005).sleep();
    }
    return done();
  }

  RunResult servoFrom(const std::string& label, const Eigen::Vector3d& start)
  {
    RunResult r;
    r.label = label;
    r.start = start;
    // Images of before the reset may still be on their way through the pipeline, and so may the
    // controller's answers to them. Going on only once the controller answers images of after
    // the reset that are later than any before it keeps those out of the run, both as servo
    // states and as the answers the simulator's lockstep counts.
    const double period = scenario_.timing.visual_period;
    spinUntil([&] { return last_state_stamp_.toSec() > 2.5 * period; }, wall_timeout_);
    const ros::Time before_reset = last_state_stamp_;
    const std::size_t restarts = clock_restarts_;
    ResetCamera reset;
    reset.request.position.x = start.x();
    reset.request.position.y = start.y();
    reset.request.position.z = start.z();
    reset.request.yaw = 0.0;
    if (!ros::service::call("reset", reset) || !reset.response.success)
    {
      r.failure = "reset refused: " + reset.response.message;
      return r;
    }
    if (!spinUntil([&] {
          return clock_restarts_ > restarts && last_state_stamp_ > before_reset + ros::Duration(2.0 * period);
        }, wall_timeout_))
    {
      r.failure = "the controller answered no image after the reset";
      return r;
    }
    states_.clear();
    const std::uint32_t trial_before = last_trial_;
    std_srvs::Trigger trigger;
    if (!ros::service::call(controller_ + "/start", trigger) || !trigger.response.success)
    {
      r.failure = "start refused: " + trigger.response.message;
      return r;
    }

    // The states of this trial: as the headless runServo, up to settle_samples after the first
    // ARRIVED, or max_samples.
    std::vector<ServoState::ConstPtr> run;
    std::size_t arrived_samples = 0;
    const auto finished = [&] {
      for (const ServoState::ConstPtr& m : states_)
        if (m->trial > trial_before && run.size() < max_samples_ && arrived_samples <= settle_samples_)
        {
          run.push_back(m);
          arrived_samples += m->phase == ServoState::ARRIVED ? 1 : 0;
        }
      states_.clear();
      return run.size() >= max_samples_ || arrived_samples > settle_samples_;
    };
    if (!spinUntil(finished, wall_timeout_) && run.empty())
    {
      r.failure = "no servo_state of the trial within " + std::to_string(wall_timeout_) + " s of wall time";
      return r;
    }
    r.samples = run.size();
    // Ground truth is published before each image, but on its own connection.
    const ros::Time last = run.back()->header.stamp;
    spinUntil([&] { return !truth_.empty() && truth_.rbegin()->first >= last; }, 10.0);
    try
    {
      r.metrics = experiments::servoMetrics(samplesOf(run), start,
                                            std::size_t(scenario_.timing.command_delay_samples));
      if (!r.metrics->arrived)
        r.failure = "not arrived within " + std::to_string(run.size()) + " samples";
    }
    catch (const std::exception& e)
    {
      r.failure = e.what();
    }
    return r;
  }

  /// The run as the headless runner records it, with the ground truth at each image.
  std::vector<experiments::ServoSample> samplesOf(const std::vector<ServoState::ConstPtr>& run) const
  {
    std::vector<experiments::ServoSample> samples;
    for (const ServoState::ConstPtr& m : run)
    {
      const auto truth = truth_.find(m->header.stamp);
      if (truth == truth_.end())
        throw std::runtime_error("no ground_truth/camera_pose at t = " + std::to_string(m->header.stamp.toSec()) +
                                 " s, the image of sample " + std::to_string(samples.size() + 1));
      experiments::ServoSample s;
      s.index = samples.size() + 1;
      s.time = m->header.stamp.toSec();
      s.features_valid = m->phase != ServoState::LOST;
      s.status = fromMsg(*m);
      s.camera = truth->second;
      s.object_centre = scenario_.object.centre;
      s.desired = desired_;
      samples.push_back(s);
    }
    return samples;
  }

  /// The summary table, ending in "all arrived: yes" or "all arrived: no".
  std::string summary(const std::vector<RunResult>& results) const
  {
    const Eigen::Vector3d& t = scenario_.points.target;
    std::string text;
    char line[256];
    std::snprintf(line, sizeof(line), "Fuzzy visual servo demo: %zu start(s) to T = (%.4f, %.4f, %.4f) m, ",
                  results.size(), t.x(), t.y(), t.z());
    text += line + ("scenario " + scenario_.source) + "\n\n";
    std::snprintf(line, sizeof(line), "%-5s %-26s %-7s %7s %15s %23s %10s\n", "start", "position [m]", "arrived",
                  "samples", "final err [mm]", "D->T path mean/max [mm]", "A->D ratio");
    text += line;
    std::size_t arrived = 0;
    for (const RunResult& r : results)
    {
      char position[64];
      std::snprintf(position, sizeof(position), "(%.4f, %.4f, %.4f)", r.start.x(), r.start.y(), r.start.z());
      if (r.metrics)
      {
        const experiments::ServoMetrics& m = *r.metrics;
        std::snprintf(line, sizeof(line), "%-5s %-26s %-7s %7zu %15.3f %13.3f / %7.3f %10.4f\n", r.label.c_str(),
                      position, m.arrived ? "yes" : "NO", m.arrived ? m.samples_to_arrive : r.samples,
                      1e3 * m.final_error, 1e3 * m.dt_path_error_mean, 1e3 * m.dt_path_error_max, m.ad_path_ratio);
        arrived += m.arrived ? 1 : 0;
      }
      else
        std::snprintf(line, sizeof(line), "%-5s %-26s %-7s %7zu\n", r.label.c_str(), position, "NO", r.samples);
      text += line;
      if (!r.failure.empty())
        text += "      " + r.failure + "\n";
    }
    std::snprintf(line, sizeof(line), "\n%zu of %zu arrived\nall arrived: %s\n", arrived, results.size(),
                  allArrived(results) ? "yes" : "no");
    return text + line;
  }

  ros::NodeHandle nh_, pnh_;
  sim::Scenario scenario_;
  std::string controller_;
  sim::CameraPose desired_;
  std::size_t max_samples_ = 0;     ///< per start; the timeout in simulated time over the visual period
  std::size_t settle_samples_ = 0;  ///< recorded after ARRIVED, as the headless runner does
  double wall_timeout_ = 300.0;     ///< per start [s] of wall time, should the pipeline stall
  std::size_t start_count_ = 0;
  ros::Subscriber state_sub_, truth_sub_;
  std::vector<ServoState::ConstPtr> states_;
  std::uint32_t last_trial_ = 0;
  ros::Time last_state_stamp_;
  std::size_t clock_restarts_ = 0;  ///< times the servo_state stamps went back: simulator resets
  std::map<ros::Time, sim::CameraPose> truth_;
  ros::Time last_truth_stamp_;
};

}  // namespace
}  // namespace fuzzy_visual_servo

int main(int argc, char** argv)
{
  ros::init(argc, argv, "demo_supervisor");
  try
  {
    return fuzzy_visual_servo::DemoSupervisor().run();
  }
  catch (const std::exception& e)
  {
    std::cerr << "demo_supervisor: " << e.what() << "\n";
    return 1;
  }
}
