#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "fuzzy_visual_servo/sim/bullet_scara.h"
#include "fuzzy_visual_servo/sim/scara_model.h"

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
constexpr double EPS = 1e-9;  ///< kinematic round trip [m], [rad]

double wrapAngle(double a)
{
  return std::atan2(std::sin(a), std::cos(a));
}

class ScaraModelTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    urdf_path_ = std::string(FVS_SOURCE_DIR) + "/urdf/scara.urdf";
    model_.reset(new ScaraModel(ScaraModel::fromUrdfFile(urdf_path_)));
    std::ifstream file(urdf_path_);
    std::stringstream text;
    text << file.rdbuf();
    urdf_text_ = text.str();
    // Elbow-right home posture, the branch the simulator starts on.
    seed_ << 1.8, -1.6, 0.3, 0.0;
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i)
    {
      JointVector q;
      for (int j = 0; j < 4; ++j)
      {
        const JointInfo& info = model_->joints()[j];
        q[j] = std::uniform_real_distribution<double>(info.lower, info.upper)(rng);
      }
      random_joints_.push_back(q);
    }
  }

  /// Poses on a grid over a box and a yaw range (the end points included).
  static std::vector<CameraPose> grid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double yaw_lo,
                                      double yaw_hi)
  {
    std::vector<CameraPose> poses;
    constexpr int kSteps = 6;
    for (int i = 0; i <= kSteps; ++i)
      for (int j = 0; j <= kSteps; ++j)
        for (int k = 0; k <= kSteps; ++k)
          for (int m = 0; m <= kSteps; ++m)
          {
            CameraPose p;
            p.position = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(i, j, k) / kSteps);
            p.yaw = yaw_lo + (yaw_hi - yaw_lo) * m / kSteps;
            poses.push_back(p);
          }
    return poses;
  }

  std::string replaced(const std::string& from, const std::string& to) const
  {
    std::string text = urdf_text_;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  }

  std::string urdf_path_;
  std::string urdf_text_;
  std::unique_ptr<ScaraModel> model_;
  JointVector seed_;
  std::vector<JointVector> random_joints_;
};

TEST_F(ScaraModelTest, ReadsTheFourJointsFromTheUrdf)
{
  const auto names = model_->jointNames();
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(names[0], "theta1");
  EXPECT_EQ(names[1], "theta2");
  EXPECT_EQ(names[2], "d3");
  EXPECT_EQ(names[3], "theta4");
  EXPECT_TRUE(model_->joints()[2].prismatic);
  EXPECT_DOUBLE_EQ(model_->joints()[2].upper, 0.46);
  EXPECT_DOUBLE_EQ(model_->joints()[0].effort, 300.0);
}

TEST_F(ScaraModelTest, ClosedFormChainMatchesTheTreeWalk)
{
  for (const JointVector& q : random_joints_)
  {
    const Eigen::Isometry3d a = model_->opticalFramePose(q);
    const Eigen::Isometry3d b = model_->linkPose(q, ScaraModel::kOpticalFrame);
    EXPECT_LT((a.translation() - b.translation()).norm(), EPS);
    EXPECT_LT((a.linear() - b.linear()).norm(), EPS);
  }
}

TEST_F(ScaraModelTest, OpticalFrameLooksHorizontallyWithYDown)
{
  for (const JointVector& q : random_joints_)
  {
    const Eigen::Isometry3d t = model_->opticalFramePose(q);
    const CameraPose pose = model_->forward(q);
    EXPECT_LT((t.linear() - ScaraModel::opticalRotation(pose.yaw)).norm(), EPS);
  }
}

TEST_F(ScaraModelTest, InverseKinematicsRoundTripsOverThePaperWorkspace)
{
  const auto poses = grid({ 0.08, 0.45, 0.05 }, { 0.40, 0.72, 0.20 }, -M_PI / 4.0, M_PI / 4.0);
  for (const CameraPose& pose : poses)
  {
    JointVector q;
    ASSERT_TRUE(model_->inverse(pose, seed_, &q)) << pose.position.transpose() << " yaw " << pose.yaw;
    EXPECT_TRUE(model_->withinLimits(q));
    const CameraPose back = model_->forward(q);
    EXPECT_LT((back.position - pose.position).norm(), EPS);
    EXPECT_LT(std::fabs(wrapAngle(back.yaw - pose.yaw)), EPS);
  }
}

TEST_F(ScaraModelTest, InverseKinematicsReachesTheTrackingExperimentRegion)
{
  // Fig. 11: the camera starts at (39, 80, 39) cm looking at an object near (43, 55.8, 43) cm,
  // a heading of about -80 degrees.
  const auto poses = grid({ 0.39, 0.55, 0.39 }, { 0.45, 0.80, 0.43 }, -100.0 * M_PI / 180.0, M_PI / 4.0);
  for (const CameraPose& pose : poses)
  {
    JointVector q;
    ASSERT_TRUE(model_->inverse(pose, seed_, &q)) << pose.position.transpose() << " yaw " << pose.yaw;
    EXPECT_LT((model_->forward(q).position - pose.position).norm(), EPS);
  }
}

TEST_F(ScaraModelTest, InverseKinematicsKeepsTheSeedsElbowBranch)
{
  CameraPose pose;
  pose.position = Eigen::Vector3d(0.25, 0.6, 0.1);
  JointVector right, left;
  ASSERT_TRUE(model_->inverse(pose, seed_, &right));
  JointVector mirrored = seed_;
  mirrored[0] = 0.2;
  mirrored[1] = 1.6;
  ASSERT_TRUE(model_->inverse(pose, mirrored, &left));
  EXPECT_LT(right[1], 0.0);
  EXPECT_GT(left[1], 0.0);
  // A small move from a solution gives a small joint change.
  CameraPose moved = pose;
  moved.position.x() += 1e-3;
  moved.yaw += 1e-3;
  JointVector next;
  ASSERT_TRUE(model_->inverse(moved, right, &next));
  EXPECT_LT((next - right).norm(), 1e-2);
}

TEST_F(ScaraModelTest, InverseKinematicsRejectsUnreachablePoses)
{
  JointVector q = seed_;
  const JointVector untouched = q;
  CameraPose far;
  far.position = Eigen::Vector3d(1.5, 0.5, 0.1);
  EXPECT_FALSE(model_->inverse(far, seed_, &q));
  CameraPose low;
  low.position = Eigen::Vector3d(0.25, 0.6, -0.2);
  EXPECT_FALSE(model_->inverse(low, seed_, &q));
  CameraPose nan;
  nan.position = Eigen::Vector3d(0.25, std::nan(""), 0.1);
  EXPECT_FALSE(model_->inverse(nan, seed_, &q));
  EXPECT_EQ(q, untouched);
}

TEST_F(ScaraModelTest, InverseKinematicsOfAHugeHeadingIsBoundedAndThatOfItsReducedHeading)
{
  // Issue 26: a heading of 1e17 rad or more made the search over 2 pi turns loop for ever. Any
  // finite heading now answers at once, with the joints of the same heading reduced to [-pi, pi].
  CameraPose pose;
  pose.position = Eigen::Vector3d(0.13, 0.585, 0.108);
  for (double yaw : { 1e300, 1e17, -1e17, 4.0e15, -7.5 })
  {
    pose.yaw = yaw;
    JointVector huge, reduced;
    const bool reached = model_->inverse(pose, seed_, &huge);
    ASSERT_EQ(reached, model_->inverse(pose.reduced(), seed_, &reduced)) << "yaw " << yaw;
    if (reached)
    {
      EXPECT_LT((huge - reduced).norm(), 1e-9) << "yaw " << yaw;
    }
    EXPECT_LE(std::fabs(pose.reduced().yaw), M_PI) << "yaw " << yaw;
  }
  pose.yaw = 0.3;
  EXPECT_EQ(pose.reduced().yaw, 0.3);  // the identity within [-pi, pi]
}

TEST_F(ScaraModelTest, MassMatrixIsSymmetricPositiveDefinite)
{
  for (const JointVector& q : random_joints_)
  {
    const Eigen::Matrix4d m = model_->massMatrix(q);
    EXPECT_LT((m - m.transpose()).norm(), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(m).eigenvalues().minCoeff(), 0.0);
  }
}

TEST_F(ScaraModelTest, GravityLoadsOnlyTheQuillWithTheWeightBelowIt)
{
  double carried = 0.0;
  for (const LinkInfo& link : model_->links())
    if (link.has_inertial && (link.name == "link3" || link.name == "link4" || link.name == "camera_link"))
      carried += link.mass;
  const Eigen::Vector3d gravity(0.0, 0.0, -9.81);
  for (const JointVector& q : random_joints_)
  {
    const JointVector tau = model_->gravityCompensation(q, gravity);
    EXPECT_NEAR(tau[0], 0.0, 1e-9);
    EXPECT_NEAR(tau[1], 0.0, 1e-9);
    EXPECT_NEAR(tau[3], 0.0, 1e-9);
    // d3 points down, so holding the quill up takes a negative force along it.
    EXPECT_NEAR(tau[2], -carried * 9.81, 1e-9);
  }
}

TEST_F(ScaraModelTest, BulletLinkFramesMatchTheUrdfKinematics)
{
  BulletScara bullet(*model_, Eigen::Vector3d(0.0, 0.0, -9.81));
  for (std::size_t i = 0; i < 20; ++i)
  {
    const JointVector& q = random_joints_[i];
    bullet.setJointState(q, JointVector::Zero());
    for (const LinkInfo& link : model_->links())
    {
      const Eigen::Isometry3d expected = model_->linkPose(q, link.name);
      const Eigen::Isometry3d actual = bullet.linkPose(link.name);
      // Bullet holds single-precision state.
      EXPECT_LT((actual.translation() - expected.translation()).norm(), 1e-5) << link.name;
      EXPECT_LT((actual.linear() - expected.linear()).norm(), 1e-5) << link.name;
    }
  }
}

TEST_F(ScaraModelTest, BulletAccelerationMatchesTheModelInertia)
{
  // Without gravity or damping, one step from rest under effort tau gives qd = dt M^-1 tau.
  BulletScara bullet(*model_, Eigen::Vector3d::Zero());
  const double dt = 1e-3;
  for (std::size_t i = 0; i < 10; ++i)
  {
    const JointVector& q = random_joints_[i];
    bullet.setJointState(q, JointVector::Zero());
    JointVector tau;
    tau << 2.0, -1.0, 0.5, 0.01;
    // Damping acts on velocity, which is zero during this step.
    bullet.step(tau, dt);
    const JointVector expected = dt * model_->massMatrix(q).ldlt().solve(tau);
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(bullet.jointVelocities()[j], expected[j], 1e-4 * expected.cwiseAbs().maxCoeff()) << j;
  }
}

TEST_F(ScaraModelTest, RejectsUrdfsThatAreNotSuchAScara)
{
  EXPECT_THROW(ScaraModel::fromUrdfFile(urdf_path_ + ".missing"), std::runtime_error);
  try
  {
    ScaraModel::fromUrdfFile(urdf_path_ + ".missing");
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("scara.urdf.missing"), std::string::npos);
  }
  const std::string tilted = replaced("<axis xyz=\"0 0 1\"/>\n    <limit lower=\"-2.6\"",
                                      "<axis xyz=\"1 0 0\"/>\n    <limit lower=\"-2.6\"");
  EXPECT_THROW(ScaraModel::fromUrdfString(tilted, "tilted"), std::runtime_error);
  std::string no_camera = urdf_text_;
  for (std::size_t at = no_camera.find("camera_optical_frame"); at != std::string::npos;
       at = no_camera.find("camera_optical_frame"))
    no_camera.replace(at, std::string("camera_optical_frame").size(), "lens");
  EXPECT_THROW(ScaraModel::fromUrdfString(no_camera, "no_camera"), std::runtime_error);
  const std::string looking_down =
      replaced("rpy=\"-1.5707963267948966 0 -1.5707963267948966\"", "rpy=\"3.141592653589793 0 0\"");
  EXPECT_THROW(ScaraModel::fromUrdfString(looking_down, "looking_down"), std::runtime_error);
  const std::string revolute_quill = replaced("type=\"prismatic\"", "type=\"revolute\"");
  EXPECT_THROW(ScaraModel::fromUrdfString(revolute_quill, "revolute_quill"), std::runtime_error);
}

}  // namespace
}  // namespace sim
}  // namespace fuzzy_visual_servo
