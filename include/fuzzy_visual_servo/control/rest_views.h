#ifndef FUZZY_VISUAL_SERVO_CONTROL_REST_VIEWS_H
#define FUZZY_VISUAL_SERVO_CONTROL_REST_VIEWS_H

#include <cstddef>
#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fuzzy_visual_servo/estimation/fuzzy_estimate.h"

namespace fuzzy_visual_servo
{
namespace control
{
/// What the images taken while the camera stands still estimate, the last `capacity` of them:
/// they all see the same pose, so their mean is the estimate with the image noise averaged
/// down, and their scatter says how far that mean may still be off (its standard error,
/// s / sqrt(n), s the sample standard deviation). The ServoController keeps the images at rest
/// near T here: it arrives on their mean, holds still to take another while the mean cannot
/// tell noise from an offset, and corrects toward the mean rather than the last image.
class RestViews
{
public:
  /// One image's estimate and T in its camera frame [m].
  struct View
  {
    estimation::FuzzyEstimate estimate;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
  };

  /// A bound of each quantity the arrival checks: |mean| plus `standard_errors` times its
  /// standard error, at least 0 (with one view, the view's own values: no error).
  struct Bound
  {
    double distance = 0.0;                ///< of T [m]
    estimation::FuzzyEstimate angles;  ///< beta, g_beta, alpha, g_alpha and gamma [rad]; the rest 0
  };

  /// @throws std::invalid_argument for a capacity of 0
  explicit RestViews(std::size_t capacity);

  /// Adds a view; the oldest goes once there are `capacity`.
  void add(const estimation::FuzzyEstimate& estimate, const Eigen::Vector3d& target);
  void clear() { views_.clear(); }
  /// Expresses every view in another camera frame: `to_new` maps a point's coordinates in the
  /// views' frame to the new one (the camera's motion since, taken back). Each estimate becomes
  /// the one of its square's pose in the new frame (estimation::estimateOfPose) and T moves
  /// with it, so that views taken before a known motion average with the views after it.
  void moveFrame(const Eigen::Isometry3d& to_new);
  std::size_t size() const { return views_.size(); }
  bool empty() const { return views_.empty(); }

  /// The mean estimate (angles, z, f3_hat; valid), T's mean, and the bound. Need a view.
  /// @throws std::logic_error when empty
  estimation::FuzzyEstimate meanEstimate() const;
  Eigen::Vector3d meanTarget() const;
  /// @param standard_errors 1 for an upper bound, -1 for a lower one
  Bound bound(double standard_errors) const;
  /// Each quantity's standard error times `standard_errors` (distance: targetError()).
  Bound errors(double standard_errors) const;
  /// How many standard errors make a one-sided bound that holds as often as one standard error
  /// does for a known scatter (84 %): Student's t at 0.8413 with n - 1 degrees of freedom (1.84
  /// for two views, 1.11 for six, 1.03 for sixteen), since the scatter is itself estimated from
  /// the views; 1 for fewer than two.
  double standardErrorsFor84Percent() const;
  /// The standard error of T's mean [m] (the root of the sum of its components' squared ones);
  /// 0 with one view.
  double targetError() const;

private:
  std::size_t capacity_;
  std::deque<View> views_;
};

}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_CONTROL_REST_VIEWS_H
