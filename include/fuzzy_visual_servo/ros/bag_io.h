#ifndef FUZZY_VISUAL_SERVO_ROS_BAG_IO_H
#define FUZZY_VISUAL_SERVO_ROS_BAG_IO_H

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>
#include <rosbag/bag.h>
#include <std_msgs/Header.h>

#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/recording_rig.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"

/// Recordings of D->T feature trajectories in rosbag files: reading everything retraining needs
/// from bags (validated before any of it is used), and writing bags of the same topics and types.
namespace fuzzy_visual_servo
{
namespace bag_io
{
/// Topics of a recording, as launch/record.launch records them. A relative name also matches
/// the global one ("trajectory_samples" matches "/trajectory_samples", what rosbag record
/// writes).
struct BagTopics
{
  std::string trajectory_samples = "trajectory_samples";          ///< FeatureTrajectorySample, D->T only
  std::string reference_trajectories = "reference_trajectories";  ///< ReferenceTrajectories, latched
  std::string servo_state = "servo_state";                        ///< ServoState, every image
  std::string rig_description = "rig_description";                ///< RigDescription, latched (the simulator's)
  std::string features = "features";                              ///< ImageFeatures: the camera they are measured in
};

/// The names a topic may have in a bag: a relative name also as rosbag record writes it
/// ("features" and "/features").
std::vector<std::string> topicNames(const std::string& topic);

/// Opens a bag for reading once its record framing is checked (a truncated or corrupt file is
/// refused before rosbag reads it, as readRetrainingBags() refuses one) and runs body on it;
/// rosbag's exceptions, also from reading a message, become std::runtime_error naming the bag.
void readCheckedBag(const std::string& path, const std::function<void(const rosbag::Bag&)>& body);

/// How many messages a bag holds on the recording's topics, from its index.
struct BagInventory
{
  std::string path;
  std::size_t trajectory_samples = 0;
  std::size_t reference_trajectories = 0;
  std::size_t servo_states = 0;
};

/// Opens each bag and counts the messages of the topics from the index, checking what can be
/// checked without reading the messages: a missing, truncated, corrupt or unindexed file and
/// the message types, as readRetrainingBags() does. E.g. to choose the retraining mode.
/// @throws std::runtime_error as readRetrainingBags().
std::vector<BagInventory> inspectBags(const std::vector<std::string>& paths, const BagTopics& topics = BagTopics());

/// Which topics each bag must hold.
struct BagRequirements
{
  bool trajectory_samples = true;       ///< open-loop retraining
  bool reference_trajectories = false;  ///< closed-loop retraining (at least one of the bags)
};

/// What a set of bags holds for retraining.
struct RetrainingInput
{
  /// D->T segments (learning::splitIntoSegments()) in the order of the bags, then as recorded;
  /// their source is "<bag>, topic <trajectory_samples topic>". A trial that servo_state shows
  /// in D_TO_T without a single trajectory sample is an empty segment, which
  /// learning::validateSegments() refuses.
  std::vector<learning::RecordedSegment> segments;
  std::size_t samples = 0;
  /// The library of the reference_trajectories messages, which all bags holding it must agree
  /// on, and the bag it was first read from.
  std::optional<ReferenceLibrary> library;
  std::string library_bag;
  /// What each bag, in order, says of its rig: robot and square from rig_description, where
  /// the bag has one; the camera from the features' fx, fy, cx, cy, where it has features.
  /// retrain checks them against the table's (learning::requireSameRig()).
  std::vector<learning::RecordedRig> rigs;
};

/// Reads the bags with rosbag::View, one TopicQuery per topic, and checks every failure mode
/// before returning anything. Each error is a std::runtime_error naming the bag, and the topic
/// and field where there is one:
/// - a missing file; a truncated or corrupt bag (rosbag::BagException);
/// - an unindexed bag, what a crashed `rosbag record` leaves as *.bag.active: `rosbag reindex`
///   makes it readable;
/// - a required topic missing or without messages;
/// - rig_description messages that do not validate or differ within the bag, features measured
///   in more than one camera;
/// - a topic holding another message type than expected, or an older definition of it
///   (connection datatype and MD5 sum);
/// - reference_trajectories that do not validate, differ within a bag (tables reloaded during
///   the recording) or between bags.
/// The values of the samples are checked by learning::validateSegments() against the library.
RetrainingInput readRetrainingBags(const std::vector<std::string>& paths, const BagRequirements& requirements,
                                   const BagTopics& topics = BagTopics());

/// Writes a bag of the recording's topics: to `path`.active while open (as rosbag record does),
/// renamed to path by close(). A writer destroyed without close() removes its file, so a failed
/// run leaves nothing that looks finished. An existing path is refused unless `replace` (a
/// tool's --force), and then only if it is a regular file; an existing path.active always.
class BagWriter
{
public:
  /// @throws std::runtime_error naming the file when it exists (as above) or cannot be created.
  explicit BagWriter(const std::string& path, bool replace = false);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// A message received at `time` (normally its header stamp) on `topic`.
  template <class Message>
  void write(const std::string& topic, const ros::Time& time, const Message& msg)
  {
    try
    {
      bag_->write(topic, time, msg);
    }
    catch (const rosbag::BagException& e)
    {
      throw std::runtime_error(active_path_ + ": cannot write " + topic + ": " + e.what());
    }
  }

  /// Writes the index and renames the file to its final path.
  /// @throws std::runtime_error naming the file.
  void close();

  const std::string& path() const { return path_; }

private:
  std::string path_;
  std::string active_path_;
  /// Never null. Held by pointer so that a Bag whose close() threw can be parked (~BagWriter).
  std::unique_ptr<rosbag::Bag> bag_ = std::make_unique<rosbag::Bag>();
  bool closed_ = false;
};

}  // namespace bag_io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_BAG_IO_H
