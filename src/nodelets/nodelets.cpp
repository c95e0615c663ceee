// The package's nodelets. Each is one of the ROS objects of include/fuzzy_visual_servo/ros/,
// whose header documents its topics, services and parameters; a node or a test can hold the
// same object (nodelet_plugins.xml names them).
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_visual_servo/ros/ros_feature_extractor.h"
#include "fuzzy_visual_servo/ros/ros_fuzzy_estimator.h"
#include "fuzzy_visual_servo/ros/ros_object_nodelet.h"
#include "fuzzy_visual_servo/ros/ros_scara_sim.h"
#include "fuzzy_visual_servo/ros/ros_servo_controller.h"
#include "fuzzy_visual_servo/ros/ros_servo_markers.h"

namespace fuzzy_visual_servo
{
/// fuzzy_visual_servo/FeatureExtractor
class FeatureExtractorNodelet : public RosObjectNodelet<RosFeatureExtractor>
{
};
/// fuzzy_visual_servo/FuzzyEstimator
class FuzzyEstimatorNodelet : public RosObjectNodelet<RosFuzzyEstimator>
{
};
/// fuzzy_visual_servo/ScaraSim
class ScaraSimNodelet : public RosObjectNodelet<RosScaraSim>
{
};
/// fuzzy_visual_servo/ServoController
class ServoControllerNodelet : public RosObjectNodelet<RosServoController>
{
};
/// fuzzy_visual_servo/ServoMarkers
class ServoMarkersNodelet : public RosObjectNodelet<RosServoMarkers>
{
};

}  // namespace fuzzy_visual_servo

PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::FeatureExtractorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::FuzzyEstimatorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::ScaraSimNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::ServoControllerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fuzzy_visual_servo::ServoMarkersNodelet, nodelet::Nodelet)
