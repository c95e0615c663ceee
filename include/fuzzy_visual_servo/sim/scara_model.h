#ifndef FUZZY_VISUAL_SERVO_SIM_SCARA_MODEL_H
#define FUZZY_VISUAL_SERVO_SIM_SCARA_MODEL_H

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <urdf_model/model.h>

namespace fuzzy_visual_servo
{
namespace sim
{
/// The four joint coordinates in chain order: theta1 [rad], theta2 [rad], d3 [m], theta4 [rad].
using JointVector = Eigen::Vector4d;

/// The camera pose: the optical centre, the heading and elevation of the line of sight, and the
/// roll about it. The SCARA sets the first two only (its line of sight stays horizontal, pitch
/// and roll 0); the free camera (RobotKind::FreeCamera) sets all six.
struct CameraPose
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< optical centre, robot frame [m]
  double yaw = 0.0;  ///< heading of the optical axis, counter-clockwise about robot +z from +x [rad]
  /// Elevation of the optical axis above the horizontal, a turn about optical +x [rad], |pitch| < pi/2.
  double pitch = 0.0;
  /// Turn about the optical axis (+z), image x right toward image y down [rad].
  double roll = 0.0;

  /// At `position` [m] with heading `yaw` [rad], pitch and roll 0 (the SCARA's poses).
  static CameraPose heading(const Eigen::Vector3d& position, double yaw);
  /// `distance` [m] in front of the face of a square whose frame is `object` (z into the face),
  /// facing it squarely: the optical frame is the square's, moved back along its normal. The
  /// heading as fromOptical() takes it.
  static CameraPose facing(const Eigen::Isometry3d& object, double distance, double yaw_near = 0.0);

  bool allFinite() const
  {
    return position.allFinite() && std::isfinite(yaw) && std::isfinite(pitch) && std::isfinite(roll);
  }
  /// The same pose with yaw and roll reduced to [-pi, pi] (std::remainder: exact, and the identity
  /// there). Every entry point of the simulator takes poses through it, so that a heading of
  /// 1e300 rad is an ordinary heading and not 10^299 turns to walk (issue 26).
  CameraPose reduced() const;
  /// The optical frame's rotation in the robot frame: opticalRotation(yaw) Rx(pitch) Rz(roll).
  Eigen::Matrix3d rotation() const;
  /// The pose of an optical frame, its heading the one of `yaw_near` + k 2 pi nearest to it (so
  /// that a heading followed over time does not jump by 2 pi).
  static CameraPose fromOptical(const Eigen::Isometry3d& optical, double yaw_near = 0.0);
};

/// "(x, y, z) m, yaw Y rad", with ", pitch P rad, roll R rad" when either is not 0, for messages.
std::string describePose(const CameraPose& pose);

/// One actuated joint as read from the URDF.
struct JointInfo
{
  std::string name;
  bool prismatic = false;
  double lower = 0.0;     ///< [rad] or [m]
  double upper = 0.0;     ///< [rad] or [m]
  double velocity = 0.0;  ///< limit [rad/s] or [m/s]
  double effort = 0.0;    ///< limit [N m] or [N]
  double damping = 0.0;   ///< viscous friction [N m s/rad] or [N s/m]
};

/// Rigid link of the URDF tree with its inertial data in its own frame.
struct LinkInfo
{
  std::string name;
  int parent = -1;                                     ///< index into links(), -1 for the root
  std::string joint;                                   ///< joint to the parent ("" for the root)
  Eigen::Isometry3d joint_origin = Eigen::Isometry3d::Identity();  ///< parent link -> joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();     ///< joint axis in the joint frame
  int joint_index = -1;                                ///< 0..3 for the actuated joints, -1 if fixed
  double mass = 0.0;                                   ///< [kg]
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  ///< [m], link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   ///< about the centre of mass, link frame [kg m^2]
  bool has_inertial = false;
};

/// Kinematic and rigid-body model of the SCARA, read from a URDF: forward and inverse kinematics
/// of the camera, joint-space inertia and gravity for the joint servos.
///
/// The URDF must hold a chain from its root to `camera_optical_frame` with exactly four actuated
/// joints: revolute, revolute, prismatic, revolute (continuous counts as revolute), all with axes
/// along +-z of their joint frames, and joint origins up to the fourth joint that rotate about z
/// only, so that all four axes stay vertical. The optical frame's y axis must point down
/// (REP 103 optical frame with a horizontal line of sight). Link lengths, offsets, axis signs and
/// limits are all taken from the file.
class ScaraModel
{
public:
  static constexpr const char* kCameraLink = "camera_link";
  static constexpr const char* kOpticalFrame = "camera_optical_frame";

  /// @throws std::runtime_error naming the file when it cannot be parsed or is not such a SCARA.
  static ScaraModel fromUrdfFile(const std::string& path);
  /// @throws std::runtime_error naming `source` when the URDF text is not such a SCARA.
  static ScaraModel fromUrdfString(const std::string& xml, const std::string& source);

  const std::array<JointInfo, 4>& joints() const { return joints_; }
  std::vector<std::string> jointNames() const;
  /// All links of the URDF tree, parents before children.
  const std::vector<LinkInfo>& links() const { return links_; }
  int linkIndex(const std::string& name) const;  ///< -1 when absent
  const std::string& rootLink() const { return links_.front().name; }

  /// Pose of every link in the robot (root) frame, indexed like links(); generic tree walk.
  std::vector<Eigen::Isometry3d> linkPoses(const JointVector& q) const;
  /// Pose of one link in the robot frame. @throws std::invalid_argument for an unknown link.
  Eigen::Isometry3d linkPose(const JointVector& q, const std::string& link) const;
  /// Optical frame in the robot frame (closed-form chain product).
  Eigen::Isometry3d opticalFramePose(const JointVector& q) const;
  CameraPose forward(const JointVector& q) const;

  /// Joint positions that put the camera at `pose`, within the joint limits, nearest to `seed`
  /// (of the two elbow branches and the 2 pi turns of the revolute joints). False when the pose is
  /// out of reach or every solution violates a limit; *q is then untouched.
  bool inverse(const CameraPose& pose, const JointVector& seed, JointVector* q) const;

  bool withinLimits(const JointVector& q, double tolerance = 0.0) const;

  /// Joint-space inertia matrix M(q) [kg m^2, kg m, kg].
  Eigen::Matrix4d massMatrix(const JointVector& q) const;
  /// Generalised forces that balance gravity (what a servo must apply to hold still) [N m, N].
  JointVector gravityCompensation(const JointVector& q, const Eigen::Vector3d& gravity) const;

  /// Rotation of the optical frame for a line of sight with heading `yaw` (z forward, x right,
  /// y down).
  static Eigen::Matrix3d opticalRotation(double yaw);

private:
  ScaraModel() = default;
  void build(const urdf::ModelInterface& model, const std::string& source);

  std::vector<LinkInfo> links_;
  std::array<JointInfo, 4> joints_;
  // Closed-form chain: optical = seg_[0] J0 seg_[1] J1 seg_[2] J2 seg_[3] J3 tail_.
  std::array<Eigen::Isometry3d, 4> segment_;
  Eigen::Isometry3d tail_ = Eigen::Isometry3d::Identity();
  std::array<double, 4> axis_sign_{};
  std::array<double, 4> segment_yaw_{};
  double optical_yaw_in_flange_ = 0.0;
  std::array<int, 4> joint_link_{};  ///< link index whose parent joint is actuated joint i
  std::vector<unsigned> joint_mask_;  ///< per link: bit i set when actuated joint i moves it
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_SCARA_MODEL_H
