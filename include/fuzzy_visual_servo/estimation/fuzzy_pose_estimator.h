#ifndef FUZZY_VISUAL_SERVO_ESTIMATION_FUZZY_POSE_ESTIMATOR_H
#define FUZZY_VISUAL_SERVO_ESTIMATION_FUZZY_POSE_ESTIMATOR_H

#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "fuzzy_visual_servo/estimation/fuzzy_estimate.h"
#include "fuzzy_visual_servo/features/quad_features.h"
#include "fuzzy_visual_servo/io/camera_record.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"

namespace fuzzy_visual_servo
{
namespace estimation
{
/// The rule tables of the estimator, as calibrated by the `calibrate` tool.
struct EstimatorTables
{
  io::RuleTable yaw;    ///< input: k_s f / (F4 + F1) [1], output: beta [rad]
  io::RuleTable pitch;  ///< input: k_s f / (F5 + F2) [1], output: alpha [rad]
  io::RuleTable range;  ///< input: F3_hat [px^2], output: Z_c* [m]
};

/// Names the table files of an estimator are loaded from.
struct EstimatorTablePaths
{
  std::string yaw, pitch, range;

  /// DIR/yaw.yaml, DIR/pitch.yaml, DIR/range.yaml: the names calibrate writes and config/rules holds.
  static EstimatorTablePaths inDirectory(const std::string& directory)
  {
    return { directory + "/yaw.yaml", directory + "/pitch.yaml", directory + "/range.yaml" };
  }
};

/// Loads and validates all three tables, including that each has the variables its role needs;
/// throws (naming the file and field) before anything is returned, so a caller's existing
/// tables survive a bad file.
std::shared_ptr<const EstimatorTables> loadEstimatorTables(const EstimatorTablePaths& paths);

/// Throws std::invalid_argument, prefixed with `source`, unless the tables have the variables
/// their roles need (yaw: tan_yaw_feature -> beta, pitch: tan_pitch_feature -> alpha,
/// range: F3_hat -> Z) and values in the physical range of their role (docs/file_formats.md).
void checkEstimatorTables(const EstimatorTables& tables, const std::string& source);

/// The same for a range table alone (the servo controller's): F3_hat -> Z in range, and the
/// distance falling strictly as the area grows.
void checkRangeTable(const io::RuleTable& range, const std::string& source);

/// The camera a range table was calibrated with: its provenance's camera_fx, camera_fy,
/// camera_cx, camera_cy [px], camera_width, camera_height [px] (io::recordCamera()); for a table
/// made before tables recorded it, the paper's (io::paperCamera()). The F3 -> Z
/// rules hold for images in its pixels, so the pipeline measures the features in them
/// (features::FeatureExtractor's reference camera).
/// @throws std::invalid_argument "<source>: provenance.parameters.camera_fx: ..." for a partial or
///         invalid record.
CameraIntrinsics calibratedCamera(const io::RuleTable& range, const std::string& source);

/// Input of the yaw rules, k_s f / (F4 + F1) with k_s f = the features' fx: F4 + F1 is the
/// vanishing point's x relative to the principal point (the paper's R_vp), so this is tan of the
/// yaw relative to the optical axis and stays right off-axis; continuous (zero) through parallel
/// edges.
double yawRuleInput(const features::QuadFeatures& f);
/// Input of the pitch rules, k_s f / (F5 + F2) with the features' fy.
double pitchRuleInput(const features::QuadFeatures& f);

/// The estimator's tunables besides its tables.
struct EstimatorParameters
{
  double roll_scale = 1.0;   ///< factor from F6 to the relative roll (paper §2) [1]
  /// true: correct F3 for the tilt as seen along the line of sight to the square (exact to first
  /// order off-axis); false: the paper's Eq. (17), F3 / (cos alpha cos beta), exact on the axis.
  bool perspective_size_correction = true;
};

/// The factor by which a square tilted by alpha, beta [rad], seen along gaze angles g_alpha,
/// g_beta [rad], appears smaller than fronto-parallel at the same depth: the cosine between its
/// normal and the line of sight, scaled to depth. Equals cos(alpha) cos(beta), Eq. (17), when the
/// square is on the optical axis.
double foreshortening(double alpha, double beta, double g_alpha, double g_beta);

/// Fuzzy estimation of the relative pose from the features (paper §2, §4), with k_s f of
/// Eq. (13)-(15) the focal lengths the features carry (those of the camera that took the
/// image). Cheap to build: the tables are shared, so a caller can swap tables or parameters
/// between two estimates.
///
/// The range table maps areas in px² to distances, so it belongs to the product fx fy of the
/// camera it was calibrated with (config/rules: 750² px²); the yaw and pitch tables take
/// normalised inputs and hold for any camera.
class FuzzyPoseEstimator
{
public:
  /// @throws std::invalid_argument when the tables' variables are not the expected ones.
  FuzzyPoseEstimator(std::shared_ptr<const EstimatorTables> tables, const EstimatorParameters& parameters);

  FuzzyEstimate estimate(const features::QuadFeatures& features) const;

  const std::shared_ptr<const EstimatorTables>& tables() const { return tables_; }
  const EstimatorParameters& parameters() const { return parameters_; }

private:
  std::shared_ptr<const EstimatorTables> tables_;
  EstimatorParameters parameters_;
};

}  // namespace estimation
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ESTIMATION_FUZZY_POSE_ESTIMATOR_H
