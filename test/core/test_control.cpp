// The two-phase control law on synthetic estimates: phases, limits, a lost target, arrival.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fuzzy_visual_servo/control/servo_controller.h"

namespace fvs = fuzzy_visual_servo;
using fvs::control::ServoController;
using fvs::control::ServoPhase;

namespace
{
constexpr double kArea = 750.0 * 750.0 * 0.04 * 0.04;  // F3 * Z^2 of the 4 cm square [px^2 m^2]
constexpr double kTarget = 0.247;

fvs::io::RuleTable rangeTable()
{
  std::vector<double> f3, z;
  for (double d = 0.40; d >= 0.13; d -= 0.01)
  {
    f3.push_back(kArea / (d * d));
    z.push_back(d);
  }
  return fvs::io::RuleTable{ "range_from_f3", { "F3_hat", "px^2" }, { "Z", "m" }, fvs::fuzzy::TakagiSugenoTable(f3, z),
                             {} };
}

fvs::learning::FmfnnSet networks()
{
  const double f3_d = kArea / (0.267 * 0.267), f3_t = kArea / (kTarget * kTarget);
  return fvs::learning::FmfnnSet({ 500.0 }, { fvs::learning::Fmfnn::initial(f3_d, f3_t, 0.011, {}) });
}

/// Features and estimate of the square seen at depth z with gaze angle g_beta and relative yaw beta.
std::pair<fvs::features::ImageFeatures, fvs::estimation::PoseEstimate> view(double z, double g_beta, double beta)
{
  fvs::features::ImageFeatures f;
  f.valid = true;
  f.f3 = kArea / (z * z) * std::cos(beta);
  f.f1 = 750.0 * std::tan(g_beta);
  fvs::estimation::PoseEstimate e;
  e.valid = true;
  e.z = z;
  e.g_beta = g_beta;
  e.beta = beta;
  e.f3_hat = kArea / (z * z);
  return { f, e };
}

class ControlTest : public ::testing::Test
{
protected:
  fvs::control::ServoParameters parameters()
  {
    fvs::control::ServoParameters p;
    p.f3_at_d = kArea / (0.267 * 0.267);
    return p;
  }
  ServoController controller_{ networks(), rangeTable(), parameters() };
};

TEST_F(ControlTest, IdleUntilStartedAndPhasesFollowTheArea)
{
  auto [far_f, far_e] = view(0.35, 0.0, 0.0);
  EXPECT_EQ(controller_.update(far_f, far_e).increment.translation.norm(), 0.0);
  EXPECT_EQ(controller_.phase(), ServoPhase::Idle);
  controller_.start();
  const auto a_to_d = controller_.update(far_f, far_e);
  EXPECT_EQ(a_to_d.status.phase, ServoPhase::AToD);
  // Along the line of sight at full speed (Fig. 1, A -> D).
  EXPECT_NEAR(a_to_d.increment.translation.z(), 0.011, 1e-12);
  auto [near_f, near_e] = view(0.26, 0.0, 0.0);
  EXPECT_EQ(controller_.update(near_f, near_e).status.phase, ServoPhase::DToT);
}

TEST_F(ControlTest, CommandsStayWithinTheRobotsLimits)
{
  std::mt19937 rng(5);
  const auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  controller_.start();
  for (int i = 0; i < 500; ++i)
  {
    auto [f, e] = view(u(0.2, 0.4), u(-0.5, 0.5), u(-0.4, 0.4));
    e.g_alpha = u(-0.2, 0.2);
    e.gamma = u(-0.3, 0.3);
    const auto c = controller_.update(f, e).increment;
    EXPECT_LE(c.translation.cwiseAbs().maxCoeff(), 0.011 + 1e-15);
    EXPECT_LE(std::abs(c.rotation.y()), controller_.parameters().max_rotation + 1e-15);
    // Pitch and roll cannot be executed by the SCARA: never commanded.
    EXPECT_EQ(c.rotation.x(), 0.0);
    EXPECT_EQ(c.rotation.z(), 0.0);
  }
}

TEST_F(ControlTest, LostTargetStopsAndResumesThePhaseItLeft)
{
  controller_.start();
  auto [f, e] = view(0.26, 0.05, 0.02);
  controller_.update(f, e);
  ASSERT_EQ(controller_.phase(), ServoPhase::DToT);
  fvs::features::ImageFeatures lost;
  lost.reason = "cut_by_border";
  for (int i = 0; i < 3; ++i)
  {
    const auto c = controller_.update(lost, fvs::estimation::PoseEstimate());
    EXPECT_EQ(c.status.phase, ServoPhase::Lost);
    EXPECT_EQ(c.increment.translation.norm(), 0.0);
    EXPECT_EQ(c.increment.rotation.norm(), 0.0);
  }
  EXPECT_EQ(controller_.update(f, e).status.phase, ServoPhase::DToT);
}

TEST_F(ControlTest, GazeTurnsTowardTheSquareAtMostOneStepPerSample)
{
  controller_.start();
  // Far off to the right: turn in place first (Eq. 14 with g_beta_m), positive = to the right.
  auto [f, e] = view(0.35, 0.3, 0.0);
  const auto c = controller_.update(f, e).increment;
  EXPECT_EQ(c.translation.norm(), 0.0);
  EXPECT_DOUBLE_EQ(c.rotation.y(), controller_.parameters().max_rotation);
}

TEST_F(ControlTest, AtTheTargetItArrivesAndStops)
{
  controller_.start();
  auto [f, e] = view(kTarget, 0.0, 0.0);
  ServoPhase phase = ServoPhase::Idle;
  for (int i = 0; i < 20 && phase != ServoPhase::Arrived; ++i)
    phase = controller_.update(f, e).status.phase;
  EXPECT_EQ(phase, ServoPhase::Arrived);
  EXPECT_EQ(controller_.update(f, e).increment.translation.norm(), 0.0);
}

TEST_F(ControlTest, StepNeverOvershootsTheTarget)
{
  controller_.start();
  auto [f, e] = view(kTarget + 0.002, 0.0, 0.0);  // 2 mm before T, in D->T
  const auto c = controller_.update(f, e);
  EXPECT_EQ(c.status.phase, ServoPhase::DToT);
  EXPECT_LE(c.increment.translation.z(), 0.002 + 1e-12);
}

TEST(ControlParameters, GainOutsideTheUnitIntervalIsRefused)
{
  fvs::control::ServoParameters p;
  p.kp = 1.5;
  EXPECT_THROW(ServoController(networks(), rangeTable(), p), std::invalid_argument);
}

}  // namespace
