#ifndef FUZZY_VISUAL_SERVO_ROS_ROS_OBJECT_NODELET_H
#define FUZZY_VISUAL_SERVO_ROS_ROS_OBJECT_NODELET_H

#include <exception>
#include <memory>

#include <nodelet/nodelet.h>

namespace fuzzy_visual_servo
{
/// A nodelet that is one of the package's ROS objects (RosServoController, RosScaraSim, ...),
/// built in onInit from the nodelet's node handles. An object that cannot start (a missing
/// table, a bad scenario) throws a message naming the file or parameter; nodelet's loader would
/// log it at DEBUG only and a user would see a nodelet that never publishes, so it is logged at
/// FATAL, on /rosout, and rethrown.
template <class RosObject>
class RosObjectNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    try
    {
      object_ = std::make_unique<RosObject>(getNodeHandle(), getPrivateNodeHandle());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("cannot start: %s", e.what());
      throw;
    }
  }

  std::unique_ptr<RosObject> object_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_ROS_OBJECT_NODELET_H
