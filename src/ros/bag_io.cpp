#include "fuzzy_visual_servo/ros/bag_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include <ros/exception.h>
#include <rosbag/exceptions.h>
#include <rosbag/query.h>
#include <rosbag/view.h>

#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ImageFeatures.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/io/output_path.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"
#include "fuzzy_visual_servo/ros/rig_description.h"

#include "bag_budget.h"
#include "bag_framing.h"

namespace fuzzy_visual_servo
{
namespace bag_io
{
namespace
{
std::string unindexedMessage(const std::string& path)
{
  return path + ": unindexed bag: the recording did not finish (a killed or crashed rosbag record leaves its bag as " +
         "*.bag.active). Run `rosbag reindex " + path + "` to rebuild the index, then retrain from it";
}

std::string topicList(const rosbag::Bag& bag)
{
  rosbag::View all(bag);
  std::map<std::string, std::string> types;
  for (const rosbag::ConnectionInfo* c : all.getConnections())
    types[c->topic] = c->datatype;
  if (types.empty())
    return "no messages at all";
  std::string list;
  for (const auto& [topic, type] : types)
  {
    rosbag::View one(bag, rosbag::TopicQuery(topic));
    list += (list.empty() ? "" : ", ") + topic + " (" + type + ", " + std::to_string(one.size()) + " messages)";
  }
  return list;
}

/// Every connection of the topic must carry Message with this build's definition; instantiate()
/// would otherwise give null, or the fields of another layout.
template <class Message>
void requireType(rosbag::View& view, const std::string& bag)
{
  const std::string expected = ros::message_traits::DataType<Message>::value();
  const std::string md5 = ros::message_traits::MD5Sum<Message>::value();
  for (const rosbag::ConnectionInfo* c : view.getConnections())
  {
    if (c->datatype != expected)
      throw std::runtime_error(bag + ": topic " + c->topic + ": holds " + c->datatype + " messages, expected " + expected);
    if (c->md5sum != md5)
      throw std::runtime_error(bag + ": topic " + c->topic + ": recorded with another definition of " + expected +
                               " (MD5 " + c->md5sum + ", this build has " + md5 +
                               "); convert the bag with rosbag fix or record it again");
  }
}

template <class Message>
[[noreturn]] void failMissing(const rosbag::Bag& bag, const std::string& path, const std::string& topic,
                              const std::string& why)
{
  throw std::runtime_error(path + ": no messages on topic " + topic + " (" +
                           ros::message_traits::DataType<Message>::value() + "), " + why + "; the bag holds " +
                           topicList(bag));
}

/// What one bag holds, read and type-checked: the samples converted, the D_TO_T trials of
/// servo_state (what readRetrainingBags() checks against the samples), the libraries whole.
struct BagContents
{
  std::vector<learning::TrajectorySample> samples;
  std::vector<ReferenceTrajectories::ConstPtr> references;
  std::vector<std::size_t> trials_in_d_to_t;  ///< in the order of the bag; repeats only after another trial
  learning::RecordedRig rig;
};

/// Decodes every message of the topic, in the order of the bag, and hands it to
/// visit(message_instance, message), the message in its Budgeted type: one decode, in place
/// from rosbag's chunk buffer, and nothing kept that visit does not keep. The budget of a
/// message is what an honest message of its connection's largest size could take (the framing
/// check measured them), so a damaged array length is refused before it is allocated.
template <class Message, class Visit>
void forEachMessage(const rosbag::Bag& bag, const std::string& path, const std::string& topic,
                    const detail::BagFraming& framing, Visit visit)
{
  using Decoded = typename detail::Budgeted<Message>::type;
  rosbag::View view(bag, rosbag::TopicQuery(topicNames(topic)));
  requireType<Message>(view, path);
  std::size_t largest = 0;
  for (const rosbag::ConnectionInfo* c : view.getConnections())
    largest = std::max(largest, framing.largestMessage(c->id));
  const std::size_t budget = 16 * largest + (std::size_t(1) << 16);
  for (const rosbag::MessageInstance& m : view)
  {
    const auto where = [&] {
      return path + ": topic " + m.getTopic() + ": message at t = " + std::to_string(m.getTime().toSec()) + " s";
    };
    boost::shared_ptr<Decoded> msg;
    try
    {
      const detail::BudgetScope scope(budget);
      msg = m.instantiate<Decoded>();
    }
    catch (const ros::Exception& e)  // the bytes do not decode as the connection's declared type
    {
      throw std::runtime_error(where() + " does not decode as " + ros::message_traits::DataType<Message>::value() +
                               " (" + e.what() +
                               "): it is damaged, or was written with another type on the same connection");
    }
    catch (const std::bad_alloc&)  // a claimed array length beyond the message's bytes (or memory)
    {
      throw std::runtime_error(where() + " claims an array larger than the message (" + std::to_string(m.size()) +
                               " bytes): the bag is damaged");
    }
    if (!msg)  // requireType() checked the connections; rosbag checks them again
      throw std::runtime_error(where() + " is not a " + ros::message_traits::DataType<Message>::value());
    visit(m, *msg);
  }
}

/// Runs body on the opened bag, turning rosbag's exceptions, which can also come from reading
/// a message of a damaged chunk, into errors naming the bag.
template <class Body>
auto withBag(const std::string& path, Body body)
{
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw std::runtime_error(path + ": no such bag file");
  const detail::BagFraming framing = detail::checkRecordFraming(path);
  try
  {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    return body(bag, framing);
  }
  catch (const rosbag::BagUnindexedException&)
  {
    throw std::runtime_error(unindexedMessage(path));
  }
  catch (const rosbag::BagException& e)
  {
    throw std::runtime_error(path + ": not a readable bag (truncated or corrupt): " + e.what());
  }
}

template <class Message>
std::size_t countTopic(const rosbag::Bag& bag, const std::string& path, const std::string& topic)
{
  rosbag::View view(bag, rosbag::TopicQuery(topicNames(topic)));
  requireType<Message>(view, path);
  return view.size();
}

/// The bag's rig: robot and square from its rig_description messages (all alike), the camera
/// from its features (all in one camera's pixels; features with fx 0 carry none).
learning::RecordedRig readRig(const rosbag::Bag& bag, const std::string& path, const BagTopics& topics,
                              const detail::BagFraming& framing)
{
  learning::RecordedRig rig;
  rig.source = path;
  rig.rig_field = "topic " + topics.rig_description;
  rig.camera_field = "topic " + topics.features;
  std::optional<RigDescription> first;
  std::size_t index = 0;
  forEachMessage<RigDescription>(bag, path, topics.rig_description, framing,
                                 [&](const rosbag::MessageInstance& m, const auto&) {
                                   const RigDescription::ConstPtr msg = m.instantiate<RigDescription>();
                                   const std::string where = path + ", topic " + m.getTopic() + " message " +
                                                             std::to_string(index++);
                                   checkRigDescription(*msg, where);
                                   if (!first)
                                     first = *msg;
                                   else if (msg->robot != first->robot || msg->object_side != first->object_side)
                                     throw std::runtime_error(where + " describes another robot or square than the "
                                                              "first one; retrain from the recordings of one rig");
                                 });
  if (first)
  {
    rig.robot = first->robot;
    rig.object_side = first->object_side;
  }
  forEachMessage<ImageFeatures>(bag, path, topics.features, framing,
                                [&](const rosbag::MessageInstance& m, const auto& f) {
                                  if (!(f.fx > 0.0))  // made of no image (QuadFeatures' default): no camera
                                    return;
                                  CameraIntrinsics k;
                                  k.fx = f.fx;
                                  k.fy = f.fy;
                                  k.cx = f.cx;
                                  k.cy = f.cy;
                                  if (!rig.camera)
                                    rig.camera = k;
                                  else if (k.fx != rig.camera->fx || k.fy != rig.camera->fy || k.cx != rig.camera->cx ||
                                           k.cy != rig.camera->cy)
                                    throw std::runtime_error(path + ": topic " + m.getTopic() + ": message at t = " +
                                                             std::to_string(m.getTime().toSec()) +
                                                             " s: measured in another camera (fx, fy, cx, cy) than "
                                                             "the features before it; retrain from the recordings of "
                                                             "one camera");
                                });
  return rig;
}

BagContents readBag(const std::string& path, const BagRequirements& requirements, const BagTopics& topics,
                    bool reference_required_here)
{
  return withBag(path, [&](const rosbag::Bag& bag, const detail::BagFraming& framing) {
    BagContents contents;
    forEachMessage<FeatureTrajectorySample>(bag, path, topics.trajectory_samples, framing,
                                            [&](const rosbag::MessageInstance&, const auto& sample) {
                                              contents.samples.push_back(fromMsg(sample));
                                            });
    // One message per latched connection: after the budgeted decode has shown its lengths honest,
    // it is decoded again into the type the conversions take.
    forEachMessage<ReferenceTrajectories>(bag, path, topics.reference_trajectories, framing,
                                          [&](const rosbag::MessageInstance& m, const auto&) {
                                            contents.references.push_back(m.instantiate<ReferenceTrajectories>());
                                          });
    forEachMessage<ServoState>(bag, path, topics.servo_state, framing,
                               [&](const rosbag::MessageInstance&, const auto& state) {
                                 std::vector<std::size_t>& trials = contents.trials_in_d_to_t;
                                 if (state.phase == ServoState::D_TO_T && (trials.empty() || trials.back() != state.trial))
                                   trials.push_back(state.trial);
                               });
    contents.rig = readRig(bag, path, topics, framing);
    if (requirements.trajectory_samples && contents.samples.empty())
      failMissing<FeatureTrajectorySample>(bag, path, topics.trajectory_samples,
                                           "so it holds no D->T samples to retrain from open loop (record the "
                                           "controller's trajectory_samples, e.g. with launch/record.launch)");
    if (reference_required_here && contents.references.empty())
      failMissing<ReferenceTrajectories>(bag, path, topics.reference_trajectories,
                                         "so it holds no reference trajectories to retrain in the simulator (record "
                                         "the controller's latched reference_trajectories, e.g. with "
                                         "launch/record.launch)");
    return contents;
  });
}

std::string describeStart(const std::optional<Eigen::Vector3d>& start)
{
  if (!start)
    return "unknown";
  return "(" + std::to_string(start->x()) + ", " + std::to_string(start->y()) + ", " + std::to_string(start->z()) +
         ") m";
}

}  // namespace

std::vector<std::string> topicNames(const std::string& topic)
{
  if (!topic.empty() && topic[0] != '/')
    return { topic, "/" + topic };
  return { topic };
}

void readCheckedBag(const std::string& path, const std::function<void(const rosbag::Bag&)>& body)
{
  withBag(path, [&](const rosbag::Bag& bag, const detail::BagFraming&) {
    body(bag);
    return 0;
  });
}

std::vector<BagInventory> inspectBags(const std::vector<std::string>& paths, const BagTopics& topics)
{
  std::vector<BagInventory> inventories;
  for (const std::string& path : paths)
    inventories.push_back(withBag(path, [&](const rosbag::Bag& bag, const detail::BagFraming&) {
      BagInventory inventory;
      inventory.path = path;
      inventory.trajectory_samples = countTopic<FeatureTrajectorySample>(bag, path, topics.trajectory_samples);
      inventory.reference_trajectories = countTopic<ReferenceTrajectories>(bag, path, topics.reference_trajectories);
      inventory.servo_states = countTopic<ServoState>(bag, path, topics.servo_state);
      return inventory;
    }));
  return inventories;
}

RetrainingInput readRetrainingBags(const std::vector<std::string>& paths, const BagRequirements& requirements,
                                   const BagTopics& topics)
{
  if (paths.empty())
    throw std::runtime_error("no bag given");
  RetrainingInput input;
  for (std::size_t b = 0; b < paths.size(); ++b)
  {
    const std::string& path = paths[b];
    // With several bags, one holding the library is enough (checked after the loop).
    const bool reference_required_here = requirements.reference_trajectories && paths.size() == 1;
    BagContents contents = readBag(path, requirements, topics, reference_required_here);

    const std::string reference_where = path + ", topic " + topics.reference_trajectories;
    std::optional<ReferenceLibrary> library;
    for (std::size_t i = 0; i < contents.references.size(); ++i)
    {
      ReferenceLibrary read = fromMsg(*contents.references[i], reference_where + " message " + std::to_string(i));
      if (!library)
        library = std::move(read);
      else if (read != *library)
        throw std::runtime_error(reference_where + ": message " + std::to_string(i) +
                                 " differs from the first one (the tables were reloaded during the recording); "
                                 "split the bag at the reload with rosbag filter and retrain from each part");
    }
    if (library)
    {
      if (!input.library)
      {
        input.library = std::move(library);
        input.library_bag = path;
      }
      else if (library->library != input.library->library)
        throw std::runtime_error(reference_where + ": another trajectory library than the one in " + input.library_bag +
                                 "; retrain from the bags of one library at a time");
      else
        for (std::size_t i = 0; i < library->starts.size(); ++i)
          if (library->starts[i] != input.library->starts[i])
            throw std::runtime_error(reference_where + ": trajectories[" + std::to_string(i) + "].start: " +
                                     describeStart(library->starts[i]) + ", but " +
                                     describeStart(input.library->starts[i]) + " in " + input.library_bag);
    }

    const std::vector<learning::TrajectorySample> samples = std::move(contents.samples);
    const std::string source = path + ", topic " + topics.trajectory_samples;
    std::vector<learning::RecordedSegment> segments = learning::splitIntoSegments(samples, source);

    // A trial the controller ran in D_TO_T without a recorded sample is a hole in the data.
    std::set<std::size_t> trials_with_samples;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (i == 0 || samples[i].trial != samples[i - 1].trial)
        trials_with_samples.insert(samples[i].trial);
    std::set<std::size_t> reported;
    for (const std::size_t trial : contents.trials_in_d_to_t)
      if (!trials_with_samples.count(trial) && reported.insert(trial).second)
        segments.push_back(learning::RecordedSegment{ source + " (servo_state shows the trial in D_TO_T)", trial, 0, {} });

    input.samples += samples.size();
    input.rigs.push_back(std::move(contents.rig));
    for (learning::RecordedSegment& s : segments)
      input.segments.push_back(std::move(s));
  }
  if (requirements.reference_trajectories && !input.library)
  {
    std::string list;
    for (const std::string& p : paths)
      list += (list.empty() ? "" : ", ") + p;
    throw std::runtime_error("no messages on topic " + topics.reference_trajectories +
                             " (fuzzy_visual_servo/ReferenceTrajectories) in any of the bags " + list +
                             ", so there are no reference trajectories to retrain in the simulator");
  }
  return input;
}

}  // namespace bag_io
}  // namespace fuzzy_visual_servo
