// pipeline_latency: wall time from ScaraSim publishing an image to it receiving the camera_motion
// answering it, over a running pipeline (ScaraSim's ~image_to_motion_latency), against the floor
// measured in the same process: the headless per-frame compute (features, estimate, control on a
// 640x480 image of the scenario), as the ratio the README reports.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include <ros/ros.h>
#include <std_msgs/Float64.h>

#include "fuzzy_visual_servo/control/servo_session.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
const char* const kUsage =
    "usage: pipeline_latency [--images N] [--timeout S] [--topic T] [--scenario FILE] [--urdf FILE] [--rules-dir DIR]\n"
    "Waits for N (default 1000) answered images of a running pipeline on T (default\n"
    "/scara_sim/image_to_motion_latency, seconds from ScaraSim publishing an image to its camera_motion) and prints\n"
    "their median, p99 and max, and their ratio to the headless per-frame compute measured here first (features,\n"
    "fuzzy estimate and control on a 640x480 image of the scenario, the same work without ROS). Exits 1 when fewer\n"
    "than N arrive within --timeout seconds of wall time (default 300).\n";

double quantile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

/// Median wall time [s] of features + estimate + control on an image of the D->T phase.
double headlessCompute(const fvs::tools::Options& o)
{
  const std::string dir = o.path("--rules-dir", "config/rules");
  fvs::experiments::ExperimentRig rig(
      fvs::sim::loadScenario(o.path("--scenario", "config/scenario_paper.yaml")), o.path("--urdf", "urdf/scara.urdf"),
      fvs::estimation::loadEstimatorTables(fvs::estimation::EstimatorTablePaths::inDirectory(dir)));
  const auto tables =
      fvs::control::loadServoTables({ dir + "/fmfnn.yaml", dir + "/trajectories.yaml", dir + "/range.yaml" });
  fvs::control::ServoController controller(tables->fmfnn.set, tables->range,
                                           rig.servoParameters(tables->trajectories.library.fullSpeedF3AtD()));
  rig.placeCamera(rig.scenario().points.target + Eigen::Vector3d(-0.04, 0.01, 0.0), -0.05);
  const cv::Mat image = rig.simulator().renderImage();
  controller.start();
  std::vector<double> times;
  for (int i = 0; i < 300; ++i)
  {
    const auto start = std::chrono::steady_clock::now();
    const fvs::features::QuadFeatures f = rig.extractor().extract(image);
    const fvs::estimation::FuzzyEstimate e = rig.estimator().estimate(f);
    const fvs::control::ServoCommand c = controller.update(f, e);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!f.valid || !std::isfinite(c.increment.translation.x()))
      throw std::runtime_error("the floor's view of the square is not valid");
  }
  return quantile(times, 0.5);
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "pipeline_latency", ros::init_options::AnonymousName);
  return fvs::tools::runTool("pipeline_latency", kUsage, [&] {
    const fvs::tools::Options o(argc, argv, { "--images", "--timeout", "--topic", "--scenario", "--urdf", "--rules-dir" },
                                { "--help" });
    if (o.has("--help"))
    {
      std::cout << kUsage;
      return 0;
    }
    const std::size_t wanted = o.count("--images", 1000, 10);
    const double timeout = o.number("--timeout", 300.0, 1.0, 86400.0);
    const double floor = headlessCompute(o);

    ros::NodeHandle nh;
    std::vector<double> latencies;
    latencies.reserve(wanted);
    const ros::Subscriber sub = nh.subscribe<std_msgs::Float64>(
        o.get("--topic", "/scara_sim/image_to_motion_latency"), 1000, [&](const std_msgs::Float64::ConstPtr& m) {
          if (latencies.size() < wanted)
            latencies.push_back(m->data);
        });
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::ok() && latencies.size() < wanted && ros::WallTime::now() < deadline)
    {
      ros::spinOnce();
      ros::WallDuration(0.001).sleep();
    }
    if (latencies.size() < wanted)
    {
      std::fprintf(stderr, "pipeline_latency: %zu of %zu answered images within %.0f s on %s (is the pipeline running?)\n",
                   latencies.size(), wanted, timeout, sub.getTopic().c_str());
      return 1;
    }
    const double median = quantile(latencies, 0.5), p99 = quantile(latencies, 0.99),
                 max = *std::max_element(latencies.begin(), latencies.end());
    std::printf("pipeline_latency: %zu images, image -> camera_motion median %.3f ms, p99 %.3f ms, max %.3f ms\n",
                latencies.size(), median * 1e3, p99 * 1e3, max * 1e3);
    std::printf("pipeline_latency: headless compute per frame (floor) %.3f ms; median %.1fx, p99 %.1fx the floor\n",
                floor * 1e3, median / floor, p99 / floor);
    return 0;
  });
}
