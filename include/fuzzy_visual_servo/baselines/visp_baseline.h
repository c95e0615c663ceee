#ifndef FUZZY_VISUAL_SERVO_BASELINES_VISP_BASELINE_H
#define FUZZY_VISUAL_SERVO_BASELINES_VISP_BASELINE_H

// The field's classic visual servos, from ViSP's vpServo, fed from this package's own pipeline:
// the quad detector's four ordered corners normalised with the image's CameraInfo K, depths from
// the fuzzy range estimate or from the simulator's ground truth, and for PBVS the pose of the
// square from the same corners (OpenCV's solvePnP, SOLVEPNP_IPPE_SQUARE). No ROS.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/common/camera_increment.h"
#include "fuzzy_visual_servo/estimation/fuzzy_estimate.h"
#include "fuzzy_visual_servo/estimation/square_pnp.h"
#include "fuzzy_visual_servo/features/quad_features.h"

namespace fuzzy_visual_servo
{
namespace baselines
{
/// Which vpServo task.
enum class BaselineKind
{
  Ibvs,          ///< 4-point IBVS, interaction matrix at the current features and depths
  IbvsDesired,   ///< 4-point IBVS, interaction matrix at the desired features and depths
  IbvsAdaptive,  ///< as Ibvs, with ViSP's vpAdaptiveGain
  /// PBVS: the square's position in the camera frame against the taught one (vpFeatureTranslation
  /// cMo, s* = cdMo's) and theta-u of cdRc (vpFeatureThetaU): the translation error needs the
  /// pose's position only, which the corners fix well.
  Pbvs,
  /// PBVS on the camera's displacement cdMc (vpFeatureTranslation cdMc, s* = 0) and theta-u of
  /// cdRc: its translation error turns with the pose's rotation, which four corners of a 4 cm
  /// square fix to some 0.5 deg only.
  PbvsCdMc,
};

/// Where the point features' depths come from (IBVS only).
enum class DepthSource
{
  FuzzyEstimate,  ///< the square's corners placed by the fuzzy estimate (estimation::objectPoseInCamera)
  GroundTruth,    ///< the simulator's corners in the camera frame
};

/// A baseline controller as `experiment compare --controllers` names it: ibvs, ibvs-desired,
/// ibvs-adaptive, pbvs, pbvs-cdmc, and ibvs-true-depth / ibvs-adaptive-true-depth for IBVS with
/// ground-truth depths.
struct BaselineSpec
{
  std::string name;
  BaselineKind kind = BaselineKind::Ibvs;
  DepthSource depth = DepthSource::FuzzyEstimate;

  /// @throws std::invalid_argument naming the known baselines for any other name.
  static BaselineSpec parse(const std::string& name);
  /// The names parse() knows.
  static std::vector<std::string> names();
};

/// Gains of the control law v = -lambda (L cVe eJe)^+ e, lambda [1/s]. The defaults are the
/// best of a sweep over A1..A4 on the paper's scenario (docs/experiments.md, "Baselines"): the
/// fewest samples to arrive with every start arriving.
struct BaselineGains
{
  double ibvs = 1.0;                  ///< constant gain of ibvs, ibvs-desired, ibvs-true-depth [1/s]
  double pbvs = 0.75;                 ///< constant gain of pbvs, pbvs-cdmc [1/s]
  double adaptive_at_zero = 2.0;      ///< vpAdaptiveGain lambda(0) [1/s]
  double adaptive_at_infinity = 0.5;  ///< vpAdaptiveGain lambda(inf) [1/s]
  double adaptive_slope = 30.0;       ///< vpAdaptiveGain lambda'(0) [1/s per unit of ||e||_inf]
};

/// The robot the velocity is masked to: which of the camera's six velocities (vx, vy, vz, wx, wy,
/// wz in the optical frame) it can execute. The SCARA: vx, vy, vz and wy (its heading).
struct RobotAxes
{
  std::array<bool, 6> actuated = { true, true, true, false, true, false };

  static RobotAxes scara() { return RobotAxes(); }
  /// All six: the free camera (sim::RobotKind::FreeCamera).
  static RobotAxes all()
  {
    RobotAxes a;
    a.actuated = { true, true, true, true, true, true };
    return a;
  }
  std::size_t count() const;
};

/// A vpServo task on the pipeline's features. The desired features are taught by showing: the
/// features (and depths, pose) measured from the camera at T. Each update() gives the increment
/// for one visual sample: the velocity of the task's control law over the axes the robot has
/// (vpServo::EYEINHAND_L_cVe_eJe with eJe selecting them), times the visual period.
class VispBaseline
{
public:
  /// @param side the square's side [m] (the corners' model for depths and PnP)
  /// @param visual_period [s], > 0
  /// @throws std::invalid_argument for a non-positive side, period or gain, or no axis.
  VispBaseline(const BaselineSpec& spec, const BaselineGains& gains, const RobotAxes& axes, double side,
               double visual_period);
  ~VispBaseline();
  VispBaseline(const VispBaseline&) = delete;
  VispBaseline& operator=(const VispBaseline&) = delete;

  /// The desired features: what the camera sees from T. true_corners: the corners in the camera
  /// frame at T [m] (needed with DepthSource::GroundTruth).
  /// @throws std::invalid_argument for invalid features or estimate, or missing ground truth.
  void teach(const features::QuadFeatures& at_target, const estimation::FuzzyEstimate& estimate_at_target,
             const std::optional<std::array<Eigen::Vector3d, 4>>& true_corners = std::nullopt);
  bool taught() const;

  /// One visual sample. Invalid features or estimate (a lost square) give a zero increment: the
  /// robot stops. true_corners: the square's corners in the camera frame now [m], in the
  /// features' corner order (GroundTruth depths).
  /// @throws std::logic_error before teach().
  CameraIncrement update(const features::QuadFeatures& features, const estimation::FuzzyEstimate& estimate,
                         const std::optional<std::array<Eigen::Vector3d, 4>>& true_corners = std::nullopt);

  /// Wall time of the last update() [us]: all of it (feature update, pose estimate) and of
  /// vpServo::computeControlLaw alone.
  double lastUpdateMicros() const { return last_update_us_; }
  double lastControlLawMicros() const { return last_control_law_us_; }
  /// The task error ||e|| of the last update.
  double lastErrorNorm() const { return last_error_norm_; }

  const BaselineSpec& spec() const { return spec_; }

private:
  struct Task;

  std::array<double, 4> depths(const estimation::FuzzyEstimate& e,
                               const std::optional<std::array<Eigen::Vector3d, 4>>& true_corners) const;

  BaselineSpec spec_;
  BaselineGains gains_;
  RobotAxes axes_;
  double side_;
  double visual_period_;
  std::unique_ptr<Task> task_;
  double last_update_us_ = 0.0;
  double last_control_law_us_ = 0.0;
  double last_error_norm_ = 0.0;
};

/// The square's model and its pose from the corners are the core's (estimation/square_pnp.h).
using estimation::squareCorners;
using estimation::squarePoseFromCorners;

}  // namespace baselines
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_BASELINES_VISP_BASELINE_H
