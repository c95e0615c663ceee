#ifndef FUZZY_VISUAL_SERVO_ROS_EXACT_STAMP_PAIRING_H
#define FUZZY_VISUAL_SERVO_ROS_EXACT_STAMP_PAIRING_H

#include <cstddef>
#include <iterator>
#include <map>
#include <optional>

#include <boost/shared_ptr.hpp>
#include <ros/time.h>

namespace fuzzy_visual_servo
{
/// Pairs the messages of two topics that carry the same header stamp, as message_filters'
/// ExactTime policy does, for two topics that each arrive in order (features and the estimate
/// made from them). Once a stamp is paired everything older on both topics is dead and dropped.
/// A stamp older than the last one of its own topic means the clock went back (a bag played in a
/// loop, a simulator whose clock restarts): what that topic had waiting is dropped, and the
/// caller is told so. At most `queue_size` unpaired messages wait per topic; the oldest goes first.
template <class First, class Second>
class ExactStampPairing
{
public:
  using FirstPtr = boost::shared_ptr<const First>;
  using SecondPtr = boost::shared_ptr<const Second>;

  struct Pair
  {
    FirstPtr first;
    SecondPtr second;
  };

  /// What one message did.
  struct Arrival
  {
    std::optional<Pair> pair;          ///< the pair it completed
    bool clock_went_back = false;      ///< it was older than the last message of its topic
    std::optional<ros::Time> dropped;  ///< stamp of a message of its topic that was never paired
  };

  explicit ExactStampPairing(std::size_t queue_size = 8) : queue_size_(queue_size) {}

  Arrival addFirst(const FirstPtr& msg)
  {
    return add(msg, &first_, &second_, &last_first_,
               [](const FirstPtr& a, const SecondPtr& b) { return Pair{ a, b }; });
  }
  Arrival addSecond(const SecondPtr& msg)
  {
    return add(msg, &second_, &first_, &last_second_,
               [](const SecondPtr& b, const FirstPtr& a) { return Pair{ a, b }; });
  }

  /// Unpaired messages waiting [first topic, second topic].
  std::size_t waitingFirst() const { return first_.size(); }
  /// Stamp of the oldest message of the first topic still waiting (none when none waits).
  std::optional<ros::Time> oldestFirst() const
  {
    if (first_.empty())
      return std::nullopt;
    return first_.begin()->first;
  }
  /// Removes and returns the oldest message of the first topic still waiting for its partner
  /// (null when none waits): for a caller that gives up on the partner. A partner that comes
  /// later pairs with nothing.
  FirstPtr takeOldestFirst()
  {
    if (first_.empty())
      return nullptr;
    FirstPtr oldest = first_.begin()->second;
    first_.erase(first_.begin());
    return oldest;
  }
  std::size_t waitingSecond() const { return second_.size(); }

private:
  template <class Mine, class Other, class MakePair>
  Arrival add(const boost::shared_ptr<const Mine>& msg, std::map<ros::Time, boost::shared_ptr<const Mine>>* mine,
              std::map<ros::Time, boost::shared_ptr<const Other>>* other, ros::Time* last, MakePair make)
  {
    Arrival a;
    const ros::Time stamp = msg->header.stamp;
    if (stamp < *last)
    {
      mine->clear();
      a.clock_went_back = true;
    }
    *last = stamp;
    const auto match = other->find(stamp);
    if (match == other->end())
    {
      (*mine)[stamp] = msg;
      if (mine->size() > queue_size_)
      {
        a.dropped = mine->begin()->first;
        mine->erase(mine->begin());
      }
      return a;
    }
    a.pair = make(msg, match->second);
    other->erase(other->begin(), std::next(match));
    mine->erase(mine->begin(), mine->lower_bound(stamp));
    return a;
  }

  std::size_t queue_size_;
  std::map<ros::Time, FirstPtr> first_;
  std::map<ros::Time, SecondPtr> second_;
  ros::Time last_first_, last_second_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_EXACT_STAMP_PAIRING_H
