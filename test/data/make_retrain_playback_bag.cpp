// make_retrain_playback_bag: writes test/data/retrain_playback.bag, the small recording the
// playback rostest (test/ros/retrain_playback.test) plays into the FuzzyEstimator and
// ServoController nodelets, and snapshots the tables it was made with into
// test/data/retrain_playback/ so that the test does not depend on the shipped tables.
//
// It runs the servo from one start (default A1) to T in the headless simulator with the same core
// objects the nodelets chain (ScaraSim -> FeatureExtractor -> FuzzyEstimator -> ServoController)
// and the nodelets' default parameters, and writes what record.launch records of such a run:
// features, estimate, camera_motion, servo_state, trajectory_samples (D->T only, numbered as the
// ServoController numbers them), the latched reference_trajectories, and the simulator's
// ground_truth/camera_pose and ground_truth/object_pose at each image. Deterministic: the same
// tables and scenario give a byte-identical bag. Regenerate from the repository root with
//
//     .ws/devel/lib/fuzzy_visual_servo/make_retrain_playback_bag --out-dir test/data
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <geometry_msgs/PoseStamped.h>
#include <tf2_eigen/tf2_eigen.h>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/control/servo_controller.h"
#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/control/trajectory_sample_recorder.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/sim/scenario.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;
namespace fs = std::filesystem;

namespace
{
const char* const kUsage =
    "usage: make_retrain_playback_bag --out-dir DIR [--scenario FILE] [--urdf FILE] [--rules-dir DIR] [--laws-dir DIR]\n"
    "                                 [--start x,y,z] [--max-samples N]\n"
    "Servos from --start (default A1 of the scenario) to T in the headless simulator with the tables of\n"
    "--rules-dir (yaw, pitch, range, fmfnn, trajectories .yaml; default the package's config/rules) and\n"
    "writes DIR/retrain_playback.bag plus a copy of the tables in DIR/retrain_playback/.\n";

constexpr const char* kTables[] = { "yaw.yaml", "pitch.yaml", "range.yaml", "fmfnn.yaml", "trajectories.yaml" };
constexpr std::size_t kSettleSamples = 4;  // recorded after ARRIVED

Eigen::Vector3d parsePosition(const std::string& text)
{
  std::stringstream stream(text);
  Eigen::Vector3d p;
  char comma1 = 0, comma2 = 0;
  if (!(stream >> p.x() >> comma1 >> p.y() >> comma2 >> p.z()) || comma1 != ',' || comma2 != ',' || !stream.eof())
    throw fvs::tools::UsageError("--start: not a position x,y,z [m]: '" + text + "'");
  return p;
}

geometry_msgs::PoseStamped poseMsg(const Eigen::Isometry3d& pose, const ros::Time& stamp)
{
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "world";
  msg.pose = tf2::toMsg(pose);
  return msg;
}

}  // namespace

int main(int argc, char** argv)
{
  return fvs::tools::runTool("make_retrain_playback_bag", kUsage, [&] {
    const fvs::tools::Options o(argc, argv,
                                { "--out-dir", "--scenario", "--urdf", "--rules-dir", "--laws-dir", "--start", "--max-samples" });
    if (!o.has("--out-dir"))
      throw fvs::tools::UsageError("--out-dir is required");
    const fs::path out_dir = o.get("--out-dir", "");
    const fs::path rules_dir = o.path("--rules-dir", "config/rules");
    const fvs::sim::Scenario scenario = fvs::sim::loadScenario(o.path("--scenario", "config/scenario_paper.yaml"));
    const std::size_t max_samples = std::size_t(o.number("--max-samples", 300));
    const Eigen::Vector3d start =
        o.has("--start") ? parsePosition(o.get("--start", "")) : scenario.points.test_starts.at(0);

    const fs::path snapshot = out_dir / "retrain_playback";
    fs::create_directories(snapshot);
    for (const char* table : kTables)
      fs::copy_file(rules_dir / table, snapshot / table, fs::copy_options::overwrite_existing);
    const auto tables = fvs::estimation::loadEstimatorTables(
        { (snapshot / "yaw.yaml").string(), (snapshot / "pitch.yaml").string(), (snapshot / "range.yaml").string() });
    const fvs::learning::FmfnnSetFile fmfnn = fvs::learning::loadFmfnnSet((snapshot / "fmfnn.yaml").string());
    const fvs::learning::TrajectoryLibraryFile trajectories =
        fvs::learning::loadTrajectoryLibrary((snapshot / "trajectories.yaml").string());
    const fvs::learning::TrajectoryLibrary& library = trajectories.library;

    fvs::experiments::ExperimentRig rig(scenario, o.path("--urdf", "urdf/scara.urdf"), tables);
    // The ServoController nodelet's defaults: F3^D of the class with the largest delta F3, the
    // library's sampling period, the scenario's limits (config/servo_controller.yaml), the
    // default law's file (servo_controller.launch loads it).
    fvs::control::ServoParameters parameters = fvs::control::applyLawFile(
        o.path("--laws-dir", "config") + "/law_" + fvs::control::toString(fvs::control::kDefaultLaw) + ".yaml",
        rig.servoParameters(library.trajectories().back().f3_at_d));
    parameters.sample_period = library.samplePeriod();
    rig.placeCamera(start, 0.0);
    fvs::control::ServoController controller(fmfnn.set, rig.tables().range, parameters);
    controller.start();
    const std::size_t trial = 1;  // the nodelet's count of start calls

    const fs::path bag_path = out_dir / "retrain_playback.bag";
    fvs::bag_io::BagWriter bag(bag_path.string());
    fvs::control::TrajectorySampleRecorder recorder(library, parameters.sample_period);
    std::size_t trajectory_class = 0;
    std::size_t samples = 0, d_to_t_samples = 0, settled = 0;
    while (settled < kSettleSamples)
    {
      if (samples++ >= max_samples)
        throw std::runtime_error("the servo from the start has not arrived after " + std::to_string(max_samples) +
                                 " visual samples");
      const fvs::experiments::Observation obs = rig.observe();
      std_msgs::Header header;
      header.stamp = ros::Time(obs.sample.time);
      header.frame_id = "camera_optical_frame";
      if (samples == 1)
        bag.write("/reference_trajectories", header.stamp,
                  fvs::bag_io::toMsg(trajectories, "retrain_playback/trajectories.yaml", header));
      bag.write("/features", header.stamp, fvs::toMsg(obs.features, header));
      bag.write("/estimate", header.stamp, fvs::toMsg(obs.estimate, header));
      const fvs::control::ServoCommand command = controller.update(obs.features, obs.estimate);
      rig.simulator().command(command.increment);
      bag.write("/camera_motion", header.stamp, fvs::toMsg(command.increment, header));

      // The ServoController nodelet's D->T bookkeeping.
      const fvs::control::ServoStatus& status = command.status;
      const auto record = recorder.observe(status, header.stamp.toSec(), trial);
      const double f3_reference = record.f3_reference;
      if (record.sample)
      {
        trajectory_class = record.sample->trajectory_class;
        bag.write("/trajectory_samples", header.stamp, fvs::toMsg(*record.sample, header));
        ++d_to_t_samples;
      }
      bag.write("/servo_state", header.stamp, fvs::toMsg(status, trial, f3_reference, header));
      bag.write("/ground_truth/camera_pose", header.stamp, poseMsg(rig.simulator().cameraOpticalPose(), header.stamp));
      bag.write("/ground_truth/object_pose", header.stamp, poseMsg(rig.simulator().objectPose(), header.stamp));
      if (status.phase == fvs::control::ServoPhase::Arrived)
        ++settled;
    }
    bag.close();
    std::cout << "make_retrain_playback_bag: wrote " << bag_path.string() << " (" << samples << " visual samples, "
              << d_to_t_samples << " in D->T, class " << trajectory_class << ") and the tables in "
              << snapshot.string() << "\n";
    return 0;
  });
}
