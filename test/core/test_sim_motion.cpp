#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "fuzzy_visual_servo/sim/linear_move.h"
#include "fuzzy_visual_servo/sim/target_object.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr double EPS = 1e-9;

class MotionTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    start_.position = Eigen::Vector3d(0.130, 0.558, 0.108);
    target_.position = Eigen::Vector3d(0.253, 0.558, 0.108);
  }

  CameraPose start_;
  CameraPose target_;
  const double v_max_ = 0.011 / 0.160;  // [m/s]
  const double w_max_ = 0.0873 / 0.160;  // [rad/s]
};

TEST_F(MotionTest, TrapezoidCruisesAtTheMaximumRateBetweenItsCorners)
{
  const TrapezoidalProfile p(0.5, 2.0);
  EXPECT_NEAR(p.accelerationEnd(), 0.25, EPS);
  EXPECT_NEAR(p.duration(), 1.0 / 0.5 + 0.25, EPS);
  EXPECT_NEAR(p.rate(0.5 * (p.accelerationEnd() + p.decelerationStart())), 0.5, EPS);
  EXPECT_NEAR(p.position(p.duration()), 1.0, EPS);
  // Position is continuous and its slope is the rate.
  double previous = 0.0;
  for (double t = 0.0; t <= p.duration(); t += 1e-3)
  {
    EXPECT_NEAR(p.position(t) - previous, p.rate(t - 5e-4) * 1e-3, 1e-6);
    EXPECT_LE(p.rate(t), 0.5 + EPS);
    previous = p.position(t);
  }
}

TEST_F(MotionTest, ShortPathsGiveATriangularProfile)
{
  const TrapezoidalProfile p(10.0, 4.0);
  EXPECT_NEAR(p.accelerationEnd(), 0.5, EPS);
  EXPECT_NEAR(p.decelerationStart(), 0.5, EPS);
  EXPECT_NEAR(p.position(0.5), 0.5, EPS);
  EXPECT_LT(p.rate(0.5), 10.0);
  EXPECT_THROW(TrapezoidalProfile(0.0, 1.0), std::invalid_argument);
}

TEST_F(MotionTest, LinearMoveRunsAtTheSpeedLimitAndStaysOnTheLine)
{
  const LinearMoveProfile move(start_, target_, 1.0, v_max_, 0.25, w_max_);
  EXPECT_NEAR(move.accelerationEndTime() - move.startTime(), v_max_ / 0.25, EPS);
  const double mid = 0.5 * (move.accelerationEndTime() + move.decelerationStartTime());
  const double speed = (move.reference(mid + 0.01).position - move.reference(mid - 0.01).position).norm() / 0.02;
  EXPECT_NEAR(speed, v_max_, 1e-9);
  for (double t = 0.0; t < move.endTime() + 1.0; t += 0.05)
  {
    const Eigen::Vector3d p = move.reference(t).position;
    EXPECT_NEAR(p.y(), 0.558, EPS);
    EXPECT_NEAR(p.z(), 0.108, EPS);
  }
  EXPECT_LT((move.reference(move.endTime()).position - target_.position).norm(), EPS);
  EXPECT_LT((move.reference(0.5).position - start_.position).norm(), EPS);
}

TEST_F(MotionTest, LinearMoveTurnsTheShortWayAtTheYawRateLimit)
{
  CameraPose turned = start_;
  turned.yaw = 3.0;
  start_.yaw = -3.0;
  const LinearMoveProfile move(start_, turned, 0.0, v_max_, 0.25, w_max_);
  // From -3 to 3 rad the short way runs down through -pi, 0.283 rad.
  EXPECT_NEAR(move.target().yaw - start_.yaw, -(2.0 * M_PI - 6.0), EPS);
  const double mid = 0.5 * (move.accelerationEndTime() + move.decelerationStartTime());
  EXPECT_NEAR(std::fabs(move.reference(mid + 0.01).yaw - move.reference(mid - 0.01).yaw) / 0.02, w_max_, 1e-9);
}

TEST_F(MotionTest, ObjectFrameFacesRobotMinusXAtRest)
{
  const TargetObject object(0.04, Eigen::Vector3d(0.5, 0.558, 0.108), 0.0, 0.0);
  const Eigen::Matrix3d r = object.pose(0.0).linear();
  EXPECT_LT((r.col(0) - Eigen::Vector3d(0, -1, 0)).norm(), EPS);
  EXPECT_LT((r.col(1) - Eigen::Vector3d(0, 0, -1)).norm(), EPS);
  EXPECT_LT((r.col(2) - Eigen::Vector3d(1, 0, 0)).norm(), EPS);
  const auto c = object.corners(0.0);
  // Seen from -X looking along +X: top-left is +Y, +Z.
  EXPECT_LT((c[0] - Eigen::Vector3d(0.5, 0.578, 0.128)).norm(), EPS);
  EXPECT_LT((c[2] - Eigen::Vector3d(0.5, 0.538, 0.088)).norm(), EPS);
}

TEST_F(MotionTest, ObjectYawAndPitchFollowTheDocumentedSigns)
{
  TargetObject object(0.04, Eigen::Vector3d::Zero(), 0.3, 0.0);
  // Counter-clockwise from above: the face normal (-z) turns from -X toward -Y.
  const Eigen::Vector3d normal = -object.pose(0.0).linear().col(2);
  EXPECT_LT(normal.y(), 0.0);
  EXPECT_NEAR(std::atan2(-normal.y(), -normal.x()), 0.3, EPS);
  object.setOrientation(0.0, 0.2);
  // Positive pitch brings the top edge toward a viewer on the -X side.
  const auto c = object.corners(0.0);
  EXPECT_LT(c[0].x(), 0.0);
  EXPECT_GT(c[3].x(), 0.0);
  EXPECT_THROW(object.setOrientation(std::nan(""), 0.0), std::invalid_argument);
}

TEST_F(MotionTest, ObjectTravelsAtItsSpeedAndRestsAtTheEnd)
{
  TargetObject object(0.04, Eigen::Vector3d::Zero(), 0.0, 0.0);
  const Eigen::Vector3d a(0.43, 0.558, 0.43), b(0.447, 0.552, 0.412);
  object.setMotion(a, b, 0.003, 2.0);
  EXPECT_LT((object.centre(1.0) - a).norm(), EPS);
  EXPECT_NEAR((object.centre(3.0) - a).norm(), 0.003, EPS);
  EXPECT_TRUE(object.moving(3.0));
  EXPECT_LT((object.centre(100.0) - b).norm(), EPS);
  EXPECT_FALSE(object.moving(100.0));
  EXPECT_THROW(object.setMotion(a, b, -1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(TargetObject(0.0, a, 0.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
