#ifndef FUZZY_VISUAL_SERVO_TEST_ROS_TEST_RETRAIN_SUPPORT_H
#define FUZZY_VISUAL_SERVO_TEST_ROS_TEST_RETRAIN_SUPPORT_H

// Synthetic recordings for the retraining tests and benchmark: a trajectory library of two
// classes, online training of its networks against a lagging 1-D approach plant, and bags of
// the controller's topics holding what the training produced.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/RigDescription.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"
#include "fuzzy_visual_servo/ros/bag_io.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "../support/synthetic_approach.h"

namespace fuzzy_visual_servo
{
namespace test_support
{
constexpr std::size_t kHoldSamples = 4;  // trial samples after the desired trajectory ends

inline learning::TrajectoryLibrary makeLibrary()
{
  return learning::TrajectoryLibrary(kSamplePeriod, { makeTrajectory(0.008, 9), makeTrajectory(0.011, 10) });
}

inline learning::LearningParameters makeLearning()
{
  learning::LearningParameters p;
  p.rule = learning::LearningRule::MembershipWeighted;
  p.eta = 2e-6;
  p.credit_delay = 2;
  return p;
}

/// Online training of class c for `trials` trials in a closed loop with a plant that executes
/// 60 % of a step in its sample and the rest in the next; appends the records step() made and
/// puts the learnt network into *trained.
inline void trainOnline(const learning::TrajectoryLibrary& library, const learning::LearningParameters& learning,
                        std::size_t c, std::size_t trials, learning::FmfnnSet* trained,
                        std::vector<learning::TrajectorySample>* records)
{
  learning::FmfnnTrainer trainer(trained->network(c), library.trajectory(c), c, library.samplePeriod(), learning);
  const learning::DesiredTrajectory& trajectory = library.trajectory(c);
  for (std::size_t trial = 0; trial < trials; ++trial)
  {
    trainer.beginTrial();
    double depth = kTargetDepth + trajectory.distance_to_target[0];
    double pending = trajectory.approachStepAtD() * 0.4;
    for (std::size_t t = 0; t < trajectory.size() + kHoldSamples; ++t)
    {
      const learning::TrajectorySample record = trainer.step(areaAt(depth));
      records->push_back(record);
      depth -= pending + 0.6 * record.commanded_dx3;
      pending = 0.4 * record.commanded_dx3;
    }
  }
  trained->replaceNetwork(c, trainer.network());
}

/// What writeRecording() puts into a bag.
struct RecordingContents
{
  bool reference_trajectories = true;
  bool servo_state = true;
  bool trajectory_samples = true;
  /// When set: the latched rig_description, first, as ScaraSim publishes it.
  std::optional<RigDescription> rig;
  /// When set: a features message per sample measured in this camera (fx, fy, cx, cy).
  std::optional<CameraIntrinsics> features_camera;
};

/// A bag as record.launch would record it from a controller that ran the records: the latched
/// library first, then per sample servo_state (D_TO_T) and the trajectory sample, one visual
/// sample apart, with a gap of ten samples between trials.
inline void writeRecording(const std::string& path, const learning::TrajectoryLibrary& library,
                           const std::vector<learning::TrajectorySample>& records,
                           const RecordingContents& contents = RecordingContents())
{
  bag_io::BagWriter writer(path);
  ros::Time stamp(100.0);
  if (contents.reference_trajectories)
  {
    std_msgs::Header header;
    header.stamp = stamp;
    writer.write("/reference_trajectories", stamp, toMsg(library, {}, "synthetic_library", "synthetic", header));
  }
  if (contents.rig)
    writer.write("/rig_description", stamp, *contents.rig);
  for (std::size_t i = 0; i < records.size(); ++i)
  {
    const learning::TrajectorySample& r = records[i];
    if (i > 0 && r.trial != records[i - 1].trial)
      stamp += ros::Duration(10 * kSamplePeriod);
    stamp += ros::Duration(kSamplePeriod);
    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = "camera_optical_frame";
    if (contents.servo_state)
    {
      control::ServoStatus status;
      status.phase = control::ServoPhase::DToT;
      status.f3 = r.f3;
      status.delta_f3 = r.delta_f3_at_d;
      status.approach_step = r.commanded_dx3;
      writer.write("/servo_state", stamp, toMsg(status, r.trial, r.f3_reference, header));
    }
    if (contents.trajectory_samples)
      writer.write("/trajectory_samples", stamp, toMsg(r, header));
    if (contents.features_camera)
    {
      ImageFeatures features;
      features.header = header;
      features.valid = true;
      features.f3 = r.f3;
      features.fx = contents.features_camera->fx;
      features.fy = contents.features_camera->fy;
      features.cx = contents.features_camera->cx;
      features.cy = contents.features_camera->cy;
      writer.write("/features", stamp, features);
    }
  }
  writer.close();
}

}  // namespace test_support
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TEST_ROS_TEST_RETRAIN_SUPPORT_H
