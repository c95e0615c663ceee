// The demo's supervisor: servos the simulated camera from each test start A_i of the scenario to
// T in turn (simulator reset, then the controller's start), measures each run on the simulator's
// ground truth with the metrics of the headless `experiment servo`, prints a summary table and
// exits 0 iff every run arrived.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ros/ros.h>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/ros_servo_runner.h"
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
  bool pipeline_lost = false;                        ///< RosServoRun::pipeline_lost
};

class DemoSupervisor
{
public:
  DemoSupervisor()
    : pnh_("~"),
      scenario_(sim::loadScenario(pnh_.param("scenario_file", tools::packageFile("config/scenario_paper.yaml")))),
      runner_(nh_, scenario_, runnerOptions(pnh_, scenario_))
  {
    start_count_ = std::size_t(std::max(0, pnh_.param("start_count", int(scenario_.points.test_starts.size()))));
    // The controller's law and desired trajectories, for the summary and its F3 error.
    // Relative names: in the supervisor's namespace, with the pipeline it supervises.
    const std::string controller = pnh_.param<std::string>("controller", "servo_controller");
    law_ = nh_.param<std::string>(controller + "/law", control::toString(control::kDefaultLaw));
    std::string library_file;
    if (nh_.getParam(controller + "/trajectory_library_file", library_file))
      library_ = learning::loadTrajectoryLibrary(library_file).library;
  }

  int run()
  {
    const std::string missing = runner_.waitForPipeline();
    if (!missing.empty())
    {
      std::cerr << "demo_supervisor: " << missing << "\n";
      return 1;
    }
    std::vector<RunResult> results;
    const std::size_t starts = std::min(start_count_, scenario_.points.test_starts.size());
    for (std::size_t i = 0; i < starts; ++i)
    {
      results.push_back(servoFrom("A" + std::to_string(i + 1), experiments::testStarts(scenario_)[i]));
      // A part of the pipeline gone: the next starts would fail the same way, so the verdict now.
      if (results.back().pipeline_lost)
      {
        std::cerr << "demo_supervisor: " << results.back().label << ": " << results.back().failure
                  << "; the remaining " << starts - i - 1 << " start(s) are not run\n";
        break;
      }
    }
    // Each run ends paused: the robot stays where the last one ended, and a recording beside
    // the demo ends with it rather than with idle images until the launch is down.
    if (!pnh_.param("pause_when_done", true) && !runner_.unpause())
      std::cerr << "demo_supervisor: unpause_physics failed after the last run\n";
    const std::string text = summary(results);
    std::cout << "\n" << text << std::flush;
    const std::string file = pnh_.param<std::string>("summary_file", "");
    if (!file.empty())
      try
      {
        io::writeFileAtomically(file, text);  // only ever over a regular file
      }
      catch (const std::exception& e)
      {
        std::cerr << "demo_supervisor: " << e.what() << "\n";
      }
    std::cout << "demo_supervisor: finished its " << results.size() << " start(s), "
              << std::count_if(results.begin(), results.end(), [](const RunResult& r) { return r.metrics && r.metrics->arrived; })
              << " arrived" << std::endl;
    return results.size() == starts && allArrived(results) ? 0 : 1;
  }

private:
  /// The runner's limits from the private parameters, defaulting to the headless runner's.
  static RosServoOptions runnerOptions(const ros::NodeHandle& pnh, const sim::Scenario& scenario)
  {
    const experiments::ServoRunOptions defaults;
    const double period = scenario.timing.visual_period;
    RosServoOptions o;
    o.controller = pnh.param<std::string>("controller", o.controller);
    o.simulator = pnh.param<std::string>("simulator", o.simulator);
    o.max_samples = std::size_t(std::max(1.0, pnh.param("timeout", double(defaults.max_samples) * period) / period));
    o.settle_samples = std::size_t(std::max(0, pnh.param("settle_samples", int(defaults.settle_samples))));
    o.wall_timeout = pnh.param("wall_timeout", o.wall_timeout);
    o.stall_timeout = pnh.param("stall_timeout", o.stall_timeout);
    // At least three visual periods: above the ServoController's stale_timeout, which is at
    // least two, so that a slow camera is not called stalled.
    if (o.stall_timeout < 3.0 * period)
    {
      ROS_WARN("%s: %.2f s is under three visual periods (%.3f s); %.2f s is used",
               pnh.resolveName("stall_timeout").c_str(), o.stall_timeout, period, 3.0 * period);
      o.stall_timeout = 3.0 * period;
    }
    o.start_delay = pnh.param("start_delay", o.start_delay);
    return o;
  }

  static bool allArrived(const std::vector<RunResult>& results)
  {
    return !results.empty() && std::all_of(results.begin(), results.end(), [](const RunResult& r) {
             return r.metrics && r.metrics->arrived && !r.metrics->falseArrival();
           });
  }

  RunResult servoFrom(const std::string& label, const sim::CameraPose& start_pose)
  {
    const Eigen::Vector3d& start = start_pose.position;
    RunResult r;
    r.label = label;
    r.start = start;
    const RosServoRun run = runner_.servoFrom(start_pose);
    r.samples = run.samples.size();
    r.failure = run.failure;
    r.pipeline_lost = run.pipeline_lost;
    if (run.samples.empty())
      return r;
    try
    {
      r.metrics = experiments::servoMetrics(run.samples, start, std::size_t(scenario_.timing.command_delay_samples),
                                            library_ ? &*library_ : nullptr);
      if (!r.metrics->arrived)
        r.failure = !run.failure.empty() ? run.failure
                                         : "not arrived within " + std::to_string(run.samples.size()) + " samples";
      else if (r.metrics->falseArrival())
        r.failure = "the servo reported ARRIVED, but the ground truth puts the camera " +
                    std::to_string(1e3 * r.metrics->final_error) + " mm from T: a false arrival";
    }
    catch (const std::exception& e)
    {
      r.failure = run.failure.empty() ? e.what() : run.failure;  // the run's own failure says more
    }
    return r;
  }

  /// The summary table, ending in "all arrived: yes" or "all arrived: no".
  std::string summary(const std::vector<RunResult>& results) const
  {
    const Eigen::Vector3d& t = scenario_.points.target;
    std::string text;
    char line[256];
    std::snprintf(line, sizeof(line), "Fuzzy visual servo demo: %zu start(s) to T = (%.4f, %.4f, %.4f) m, ",
                  results.size(), t.x(), t.y(), t.z());
    text += line + ("scenario " + scenario_.source) + "\ncontrol law: " + law_ + "\n\n";
    std::snprintf(line, sizeof(line), "%-5s %-26s %-7s %7s %15s %16s %23s %10s %14s %12s\n", "start", "position [m]",
                  "arrived", "samples", "final err [mm]", "angle err [deg]", "D->T path mean/max [mm]", "A->D ratio",
                  "overshoot [mm]", "F3 RMS [%]");
    text += line;
    std::size_t arrived = 0;
    for (const RunResult& r : results)
    {
      char position[64];
      std::snprintf(position, sizeof(position), "(%.4f, %.4f, %.4f)", r.start.x(), r.start.y(), r.start.z());
      if (r.metrics)
      {
        const experiments::ServoMetrics& m = *r.metrics;
        std::snprintf(line, sizeof(line), "%-5s %-26s %-7s %7zu %15.3f %16.3f %13.3f / %7.3f %10.4f %14.3f %12.2f\n",
                      r.label.c_str(), position, !m.arrived ? "NO" : m.falseArrival() ? "FALSE" : "yes",
                      m.arrived ? m.samples_to_arrive : r.samples,
                      1e3 * m.final_error, m.finalAngleError() * 180.0 / M_PI, 1e3 * m.dt_path_error_mean, 1e3 * m.dt_path_error_max, m.ad_path_ratio,
                      1e3 * m.overshoot, m.f3_rms_error_pct);
        arrived += m.arrived && !m.falseArrival() ? 1 : 0;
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
  RosServoRunner runner_;
  std::size_t start_count_ = 0;
  std::string law_;
  std::optional<learning::TrajectoryLibrary> library_;
};

}  // namespace
}  // namespace fuzzy_visual_servo


int main(int argc, char** argv)
{
  // Before ros::init and the master: --help answers at once, and anything but ROS remappings
  // (name:=value, which ros::init takes) is refused with the usage.
  const char* const usage =
      "usage: demo_supervisor [name:=value ...]\n"
      "A ROS node (launch/demo.launch starts it): waits for the pipeline, servos from each start of its\n"
      "~starts (default A1..A4 of ~scenario_file), prints the summary table and writes it to\n"
      "~summary_file; exits 0 iff every run arrived; with ~end_launch true, then ends the roslaunch that\n"
      "started it with SIGINT, as Ctrl-C does (docs: README, demo_supervisor).\n";
  return fuzzy_visual_servo::tools::runNode(argc, argv, "demo_supervisor", usage, [] {
    // Read first: a supervisor that fails ends the launch too (as the scope ends).
    struct EndLaunch
    {
      bool on;
      ~EndLaunch()
      {
        if (on)
          fuzzy_visual_servo::tools::endParentLaunch("demo_supervisor");
      }
    } end{ ros::NodeHandle("~").param("end_launch", false) };
    return fuzzy_visual_servo::DemoSupervisor().run();
  });
}
