// The framing check of a bag file, before rosbag reads it (private to src/ros).
#ifndef FUZZY_VISUAL_SERVO_SRC_ROS_BAG_FRAMING_H
#define FUZZY_VISUAL_SERVO_SRC_ROS_BAG_FRAMING_H

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace fuzzy_visual_servo
{
namespace bag_io
{
namespace detail
{
/// What the framing check learned on the way that reading the messages needs: the largest
/// message record of each connection, in data bytes.
struct BagFraming
{
  std::map<std::uint32_t, std::size_t> largest_message;

  std::size_t largestMessage(std::uint32_t connection) const
  {
    const auto it = largest_message.find(connection);
    return it == largest_message.end() ? 0 : it->second;
  }
};

/// Checks the framing of every record of the bag at `path` (RecordFraming in bag_framing.cpp:
/// what rosbag trusts and this refuses) and returns what reading its messages needs; nothing
/// for a file that does not start with "#ROS", which rosbag then refuses itself.
/// @throws std::runtime_error naming the file and the record
BagFraming checkRecordFraming(const std::string& path);
}  // namespace detail
}  // namespace bag_io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_ROS_BAG_FRAMING_H
