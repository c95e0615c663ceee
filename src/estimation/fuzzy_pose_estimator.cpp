#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"

#include <cmath>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace estimation
{
namespace
{
/// k_s f / (vanishing-point distance + centre offset) with the sentinel read as "at infinity".
double ruleInput(double vanishing_feature, double centre, double focal_px)
{
  if (std::abs(vanishing_feature) >= features::kParallelEdgesSentinel)
    return 0.0;
  const double offset = vanishing_feature + centre;
  return offset == 0.0 ? 0.0 : focal_px / offset;
}

/// What a table of one role maps, and the physical range of its values (docs/file_formats.md).
struct Role
{
  const char* input;
  const char* output;
  double input_low, input_high;    ///< of the centres
  double output_low, output_high;  ///< of the outputs
  const char* unit;                ///< of the outputs
};
// tan of +-89.9 deg bounds the angle inputs; the angles are within +-90 deg; areas of a 640 x 480
// px image at most and more than nothing; distances from 1 mm to 10 m.
const Role kYaw{ "tan_yaw_feature", "beta", -600.0, 600.0, -M_PI_2, M_PI_2, "rad" };
const Role kPitch{ "tan_pitch_feature", "alpha", -600.0, 600.0, -M_PI_2, M_PI_2, "rad" };
const Role kRange{ "F3_hat", "Z", 1e-9, 1e8, 1e-3, 10.0, "m" };

void expectRole(const io::RuleTable& t, const std::string& source, const Role& role)
{
  if (t.input.name != role.input || t.output.name != role.output)
    throw std::invalid_argument(source + ": table '" + t.name + "': expected input.name " + role.input +
                                " and output.name " + role.output + ", found " + t.input.name + " -> " +
                                t.output.name);
  const std::vector<double>& centres = t.table.centres();
  const std::vector<double>& outputs = t.table.outputs();
  for (std::size_t i = 0; i < centres.size(); ++i)
    if (!(centres[i] >= role.input_low && centres[i] <= role.input_high))
      throw std::invalid_argument(source + ": input.centres[" + std::to_string(i) + "]: " + std::to_string(centres[i]) +
                                  " is outside [" + std::to_string(role.input_low) + ", " +
                                  std::to_string(role.input_high) + "] (docs/file_formats.md)");
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (!(outputs[i] >= role.output_low && outputs[i] <= role.output_high))
      throw std::invalid_argument(source + ": output.values[" + std::to_string(i) + "]: " + std::to_string(outputs[i]) +
                                  " " + role.unit + " is outside [" + std::to_string(role.output_low) + ", " +
                                  std::to_string(role.output_high) + "] (docs/file_formats.md)");
}
}  // namespace

Eigen::Isometry3d objectPoseInCamera(const FuzzyEstimate& e)
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = e.z * Eigen::Vector3d(std::tan(e.g_beta), std::tan(e.g_alpha), 1.0);
  pose.linear() = (Eigen::AngleAxisd(-e.beta, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(e.alpha, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(e.gamma, Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  return pose;
}

FuzzyEstimate estimateOfPose(const Eigen::Isometry3d& pose, const FuzzyEstimate& like)
{
  const Eigen::Vector3d p = pose.translation();
  if (!(p.z() > 0.0))
    throw std::invalid_argument("estimateOfPose: the square is not in front of the camera (depth " +
                                std::to_string(p.z()) + " m)");
  FuzzyEstimate e = like;
  e.z = p.z();
  e.g_beta = std::atan(p.x() / p.z());
  e.g_alpha = std::atan(p.y() / p.z());
  // R = Ry(-beta) Rx(alpha) Rz(gamma): its third column is (sin(-beta) cos(alpha), -sin(alpha),
  // cos(-beta) cos(alpha)) and its second row cos(alpha) (sin(gamma), cos(gamma), .).
  const Eigen::Matrix3d r = pose.linear();
  e.alpha = std::atan2(-r(1, 2), std::hypot(r(0, 2), r(2, 2)));
  e.beta = -std::atan2(r(0, 2), r(2, 2));
  e.gamma = std::atan2(r(1, 0), r(1, 1));
  if (like.z > 0.0)
    e.f3_hat = like.f3_hat * (like.z / e.z) * (like.z / e.z);
  return e;
}

double foreshortening(double alpha, double beta, double g_alpha, double g_beta)
{
  // The image area of a small planar patch at P with normal n is f^2 A |n . P| / Z^3. With
  // n = (-sin b cos a, -sin a, cos b cos a) in the optical frame and P / Z = (tan g_b, tan g_a, 1):
  return std::cos(alpha) * std::cos(beta) - std::sin(beta) * std::cos(alpha) * std::tan(g_beta) -
         std::sin(alpha) * std::tan(g_alpha);
}

double yawRuleInput(const features::QuadFeatures& f)
{
  return ruleInput(f.f4, f.f1, f.fx);
}

double pitchRuleInput(const features::QuadFeatures& f)
{
  return ruleInput(f.f5, f.f2, f.fy);
}

void checkEstimatorTables(const EstimatorTables& t, const std::string& source)
{
  expectRole(t.yaw, source + " (yaw)", kYaw);
  expectRole(t.pitch, source + " (pitch)", kPitch);
  checkRangeTable(t.range, source + " (range)");
}

CameraIntrinsics calibratedCamera(const io::RuleTable& range, const std::string& source)
{
  // Made before the tables recorded their camera: the paper's, as scenario_paper.yaml computes it,
  // so that the two compare equal.
  return io::recordedCamera(range.provenance, source, io::paperCamera());
}

void checkRangeTable(const io::RuleTable& range, const std::string& source)
{
  expectRole(range, source, kRange);
  calibratedCamera(range, source);
  // Inverted by the controller for the area the L path shows at a distance: the distance must
  // fall as the area grows.
  const std::vector<double>& z = range.table.outputs();
  for (std::size_t i = 1; i < z.size(); ++i)
    if (!(z[i] < z[i - 1]))
      throw std::invalid_argument(source + ": output.values[" + std::to_string(i) + "]: " + std::to_string(z[i]) +
                                  " m is not less than the distance before it, " + std::to_string(z[i - 1]) +
                                  " m; distances must fall strictly as F3 grows");
}

std::shared_ptr<const EstimatorTables> loadEstimatorTables(const EstimatorTablePaths& paths)
{
  auto t = std::make_shared<EstimatorTables>(
      EstimatorTables{ io::loadRuleTable(paths.yaw), io::loadRuleTable(paths.pitch), io::loadRuleTable(paths.range) });
  expectRole(t->yaw, paths.yaw, kYaw);
  expectRole(t->pitch, paths.pitch, kPitch);
  checkRangeTable(t->range, paths.range);
  return t;
}

FuzzyPoseEstimator::FuzzyPoseEstimator(std::shared_ptr<const EstimatorTables> tables,
                                       const EstimatorParameters& parameters)
  : tables_(std::move(tables)), parameters_(parameters)
{
  if (!tables_)
    throw std::invalid_argument("estimator built without tables");
  checkEstimatorTables(*tables_, "estimator");
}

FuzzyEstimate FuzzyPoseEstimator::estimate(const features::QuadFeatures& f) const
{
  FuzzyEstimate e;
  if (!f.valid)
  {
    e.reason = f.reason.empty() ? "features not valid" : f.reason;
    return e;
  }
  if (!(f.fx > 0.0) || !(f.fy > 0.0) || !std::isfinite(f.fx) || !std::isfinite(f.fy))
  {
    e.reason = "features without the camera's focal lengths (fx, fy)";
    return e;
  }
  // Eq. (2): "if F4 is NEAR J4^i then beta is NEAR Omega^i", on the continuous form of F4.
  e.beta = tables_->yaw.table.evaluate(yawRuleInput(f));
  e.alpha = tables_->pitch.table.evaluate(pitchRuleInput(f));
  e.gamma = parameters_.roll_scale * f.f6;
  // Eq. (14), (15): gaze angles from the centre's offset.
  e.g_beta = std::atan(f.f1 / f.fx);
  e.g_alpha = std::atan(f.f2 / f.fy);
  // Eq. (17): the square's image shrinks by cos(alpha) cos(beta) when it is tilted; off the
  // optical axis the line of sight, not the axis, sets the foreshortening.
  e.f3_hat = f.f3 / (parameters_.perspective_size_correction ? foreshortening(e.alpha, e.beta, e.g_alpha, e.g_beta) :
                                                                 std::cos(e.alpha) * std::cos(e.beta));
  // Eq. (18): "if F3 is near F3i then Z_c* is near Z_T + d_DTi".
  e.z = tables_->range.table.evaluate(e.f3_hat);
  e.valid = std::isfinite(e.alpha) && std::isfinite(e.beta) && std::isfinite(e.z) && e.z > 0.0;
  if (!e.valid)
    e.reason = "estimate not finite";
  return e;
}

}  // namespace estimation
}  // namespace fuzzy_visual_servo
