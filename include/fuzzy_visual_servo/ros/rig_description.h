#ifndef FUZZY_VISUAL_SERVO_ROS_RIG_DESCRIPTION_H
#define FUZZY_VISUAL_SERVO_ROS_RIG_DESCRIPTION_H

#include <string>

#include <std_msgs/Header.h>

#include "fuzzy_visual_servo/RigDescription.h"
#include "fuzzy_visual_servo/sim/scenario.h"

namespace fuzzy_visual_servo
{
/// The rig of a scenario: its file, robot kind, square and camera. What ScaraSim publishes
/// latched on rig_description and `experiment ... --bag` writes into its bags.
RigDescription rigDescription(const sim::Scenario& scenario, const std_msgs::Header& header);

/// @throws std::invalid_argument "<where>: <field>: ..." unless robot is scara or free_camera,
///         object_side finite and > 0 and the camera valid (checkIntrinsics()).
void checkRigDescription(const RigDescription& msg, const std::string& where);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_RIG_DESCRIPTION_H
