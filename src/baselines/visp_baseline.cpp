#include "fuzzy_visual_servo/baselines/visp_baseline.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

namespace fuzzy_visual_servo
{
namespace baselines
{
namespace
{
struct Named
{
  const char* name;
  BaselineKind kind;
  DepthSource depth;
};

const Named kBaselines[] = {
  { "ibvs", BaselineKind::Ibvs, DepthSource::FuzzyEstimate },
  { "ibvs-desired", BaselineKind::IbvsDesired, DepthSource::FuzzyEstimate },
  { "ibvs-adaptive", BaselineKind::IbvsAdaptive, DepthSource::FuzzyEstimate },
  { "pbvs", BaselineKind::Pbvs, DepthSource::FuzzyEstimate },
  { "pbvs-cdmc", BaselineKind::PbvsCdMc, DepthSource::FuzzyEstimate },
  { "ibvs-true-depth", BaselineKind::Ibvs, DepthSource::GroundTruth },
  { "ibvs-adaptive-true-depth", BaselineKind::IbvsAdaptive, DepthSource::GroundTruth },
};

double microsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

vpHomogeneousMatrix toVisp(const Eigen::Isometry3d& pose)
{
  vpHomogeneousMatrix m;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
      m[r][c] = pose.linear()(r, c);
    m[r][3] = pose.translation()(r);
  }
  return m;
}

bool usable(const features::QuadFeatures& f, const estimation::FuzzyEstimate& e)
{
  return f.valid && e.valid && f.fx > 0.0 && f.fy > 0.0;
}
}  // namespace

BaselineSpec BaselineSpec::parse(const std::string& name)
{
  for (const Named& b : kBaselines)
    if (name == b.name)
      return BaselineSpec{ b.name, b.kind, b.depth };
  std::string known;
  for (const std::string& n : names())
    known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown baseline controller '" + name + "' (known: " + known + ")");
}

std::vector<std::string> BaselineSpec::names()
{
  std::vector<std::string> out;
  for (const Named& b : kBaselines)
    out.push_back(b.name);
  return out;
}

std::size_t RobotAxes::count() const
{
  std::size_t n = 0;
  for (bool a : actuated)
    n += a ? 1 : 0;
  return n;
}

/// The vpServo task and its features, kept alive between updates (vpServo holds pointers to them).
struct VispBaseline::Task
{
  vpServo servo;
  std::array<vpFeaturePoint, 4> points, desired_points;
  vpFeatureTranslation translation{ vpFeatureTranslation::cMo }, desired_translation{ vpFeatureTranslation::cMo };
  vpFeatureTranslation displacement{ vpFeatureTranslation::cdMc };
  vpFeatureThetaU theta_u{ vpFeatureThetaU::cdRc };
  vpHomogeneousMatrix cd_m_o;  ///< the square in the desired camera frame (PBVS)
};

VispBaseline::VispBaseline(const BaselineSpec& spec, const BaselineGains& gains, const RobotAxes& axes, double side,
                           double visual_period)
  : spec_(spec), gains_(gains), axes_(axes), side_(side), visual_period_(visual_period)
{
  if (!(side > 0.0) || !std::isfinite(side))
    throw std::invalid_argument("VispBaseline: side must be > 0 [m]");
  if (!(visual_period > 0.0) || !std::isfinite(visual_period))
    throw std::invalid_argument("VispBaseline: visual_period must be > 0 [s]");
  for (double g : { gains.ibvs, gains.pbvs, gains.adaptive_at_zero, gains.adaptive_at_infinity, gains.adaptive_slope })
    if (!(g > 0.0) || !std::isfinite(g))
      throw std::invalid_argument("VispBaseline: every gain must be finite and > 0 [1/s]");
  if (gains.adaptive_at_zero < gains.adaptive_at_infinity)
    throw std::invalid_argument("VispBaseline: adaptive_at_zero must be >= adaptive_at_infinity");
  if (axes.count() == 0)
    throw std::invalid_argument("VispBaseline: the robot has no axis");
}

VispBaseline::~VispBaseline() = default;

bool VispBaseline::taught() const
{
  return task_ != nullptr;
}

std::array<double, 4> VispBaseline::depths(const estimation::FuzzyEstimate& e,
                                           const std::optional<std::array<Eigen::Vector3d, 4>>& true_corners) const
{
  std::array<double, 4> z{};
  if (spec_.depth == DepthSource::GroundTruth)
  {
    if (!true_corners)
      throw std::invalid_argument("VispBaseline " + spec_.name + ": ground-truth depths need the true corners");
    for (std::size_t i = 0; i < 4; ++i)
      z[i] = (*true_corners)[i].z();
    return z;
  }
  const Eigen::Isometry3d pose = estimation::objectPoseInCamera(e);
  const std::array<Eigen::Vector3d, 4> corners = squareCorners(side_);
  for (std::size_t i = 0; i < 4; ++i)
    z[i] = (pose * corners[i]).z();
  return z;
}

void VispBaseline::teach(const features::QuadFeatures& at_target, const estimation::FuzzyEstimate& estimate_at_target,
                         const std::optional<std::array<Eigen::Vector3d, 4>>& true_corners)
{
  if (!usable(at_target, estimate_at_target))
    throw std::invalid_argument("VispBaseline " + spec_.name + ": the view from T gives no valid features (" +
                                at_target.reason + estimate_at_target.reason + ")");
  auto task = std::make_unique<Task>();
  vpServo& servo = task->servo;
  servo.setServo(vpServo::EYEINHAND_L_cVe_eJe);
  servo.set_cVe(vpVelocityTwistMatrix());  // the "end effector" is the camera itself
  vpMatrix e_j_e(6, static_cast<unsigned int>(axes_.count()));
  for (unsigned int axis = 0, column = 0; axis < 6; ++axis)
    if (axes_.actuated[axis])
      e_j_e[axis][column++] = 1.0;
  servo.set_eJe(e_j_e);
  switch (spec_.kind)
  {
    case BaselineKind::Ibvs:
    case BaselineKind::IbvsAdaptive:
      servo.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
      break;
    case BaselineKind::IbvsDesired:
      servo.setInteractionMatrixType(vpServo::DESIRED, vpServo::PSEUDO_INVERSE);
      break;
    case BaselineKind::Pbvs:
    case BaselineKind::PbvsCdMc:
      servo.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
      break;
  }
  if (spec_.kind == BaselineKind::IbvsAdaptive)
    servo.setLambda(vpAdaptiveGain(gains_.adaptive_at_zero, gains_.adaptive_at_infinity, gains_.adaptive_slope));
  else if (spec_.kind == BaselineKind::Pbvs || spec_.kind == BaselineKind::PbvsCdMc)
    servo.setLambda(gains_.pbvs);
  else
    servo.setLambda(gains_.ibvs);

  if (spec_.kind == BaselineKind::Pbvs || spec_.kind == BaselineKind::PbvsCdMc)
  {
    task->cd_m_o = toVisp(squarePoseFromCorners(at_target, side_));
    const vpHomogeneousMatrix identity;
    task->theta_u.buildFrom(identity);
    if (spec_.kind == BaselineKind::Pbvs)
    {
      task->desired_translation.buildFrom(task->cd_m_o);
      task->translation.buildFrom(task->cd_m_o);
      servo.addFeature(task->translation, task->desired_translation);
    }
    else
    {
      task->displacement.buildFrom(identity);
      servo.addFeature(task->displacement);
    }
    servo.addFeature(task->theta_u);
  }
  else
  {
    const std::array<double, 4> z = depths(estimate_at_target, true_corners);
    for (std::size_t i = 0; i < 4; ++i)
    {
      const Eigen::Vector2d& c = at_target.corners[i];
      const double x = (c.x() - at_target.cx) / at_target.fx, y = (c.y() - at_target.cy) / at_target.fy;
      task->desired_points[i].buildFrom(x, y, z[i]);
      task->points[i].buildFrom(x, y, z[i]);
      servo.addFeature(task->points[i], task->desired_points[i]);
    }
  }
  task_ = std::move(task);
}

CameraIncrement VispBaseline::update(const features::QuadFeatures& features, const estimation::FuzzyEstimate& estimate,
                                     const std::optional<std::array<Eigen::Vector3d, 4>>& true_corners)
{
  if (!task_)
    throw std::logic_error("VispBaseline " + spec_.name + ": update() before teach()");
  CameraIncrement increment;
  last_update_us_ = last_control_law_us_ = 0.0;
  if (!usable(features, estimate))
    return increment;  // the square is lost: stop
  const auto start = std::chrono::steady_clock::now();
  if (spec_.kind == BaselineKind::Pbvs || spec_.kind == BaselineKind::PbvsCdMc)
  {
    const vpHomogeneousMatrix c_m_o = toVisp(squarePoseFromCorners(features, side_));
    const vpHomogeneousMatrix cd_m_c = task_->cd_m_o * c_m_o.inverse();
    if (spec_.kind == BaselineKind::Pbvs)
      task_->translation.buildFrom(c_m_o);
    else
      task_->displacement.buildFrom(cd_m_c);
    task_->theta_u.buildFrom(cd_m_c);
  }
  else
  {
    const std::array<double, 4> z = depths(estimate, true_corners);
    for (std::size_t i = 0; i < 4; ++i)
    {
      const Eigen::Vector2d& c = features.corners[i];
      task_->points[i].buildFrom((c.x() - features.cx) / features.fx, (c.y() - features.cy) / features.fy, z[i]);
    }
  }
  const auto law_start = std::chrono::steady_clock::now();
  const vpColVector q_dot = task_->servo.computeControlLaw();
  last_control_law_us_ = microsSince(law_start);
  last_error_norm_ = task_->servo.getError().frobeniusNorm();
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
  for (unsigned int axis = 0, column = 0; axis < 6; ++axis)
    if (axes_.actuated[axis])
      v(axis) = q_dot[column++];
  increment.translation = visual_period_ * v.head<3>();
  increment.rotation = visual_period_ * v.tail<3>();
  last_update_us_ = microsSince(start);
  return increment;
}

}  // namespace baselines
}  // namespace fuzzy_visual_servo
