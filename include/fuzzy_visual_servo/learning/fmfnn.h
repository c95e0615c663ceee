#ifndef FUZZY_VISUAL_SERVO_LEARNING_FMFNN_H
#define FUZZY_VISUAL_SERVO_LEARNING_FMFNN_H

#include <array>
#include <cstddef>
#include <vector>

#include "fuzzy_visual_servo/fuzzy/takagi_sugeno_table.h"
#include "fuzzy_visual_servo/learning/class_keys.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// Layout of a new FMFNN: where its q basis functions Phi_i are centred and how strong its
/// initial rules are. "Fuzzy values to represent the feature trajectory should be given to be
/// dense near the set point" (§3), so the centres run from F3^D (1 − lower_margin) to F3^T with
/// gaps that shrink by spacing_ratio from one to the next, F3^T itself is a centre (its weight
/// is the command at the set point), and one last centre at F3^T (1 + upper_margin) covers an
/// overshoot.
/// The largest step a network may command, |k lambda_i| [m per visual sample]: nine times the
/// robot's 11 mm (§5). A file or a training that gives more is no network of this robot
/// (docs/file_formats.md).
constexpr double kMaxNetworkStep = 0.1;

struct FmfnnLayout
{
  std::size_t rule_count = 11;  ///< q >= 3; the paper's experiment uses 11 rules (Fig. 8)
  double lower_margin = 0.05;   ///< [1] in [0, 1): room below F3^D for a slower arrival at D
  double upper_margin = 0.05;   ///< [1] > 0: room above F3^T for an overshoot
  double spacing_ratio = 0.8;   ///< [1] in (0, 1]: gap_{j+1} / gap_j below F3^T; 1 gives even gaps
  /// [1] in [0, 1): the "Small" step of Eq. (3) at F3^T, as a fraction of the step at D. Eq. (3)
  /// gives large areas a small step, not none, so an initial network with a fraction > 0 stops
  /// beyond the set point, halfway to the last centre, and learning has to find the stop.
  double set_point_step_fraction = 0.1;
};

/// Centres of FmfnnLayout for an approach from F3^D to F3^T [px²], strictly increasing.
/// @throws std::invalid_argument naming the layout field or the area that is out of range
///         (0 < F3^D < F3^T, finite).
std::vector<double> denseCentres(double f3_at_d, double f3_at_t, const FmfnnLayout& layout);

/// One fuzzy-membership-function-based neural network G_i of §3: the approach step per visual
/// sample as a function of the image area,
///   δX3 = g(sum_i lambda_i Phi_i(F3)),  g(u) = k u           Eq. (4), (7)
/// with triangular Phi_i. The weights lambda_i are the singleton outputs of a
/// fuzzy::TakagiSugenoTable over F3, whose memberships sum to one, so its evaluate() is the sum
/// of Eq. (4). lambda_i is in [m] divided by k.
class Fmfnn
{
public:
  /// @param weights centres over F3 [px²] with the weights lambda_i as outputs.
  /// @param slope k of g(u) = k u, finite and > 0: the sign assumption of Eq. (11), a larger
  ///        lambda_i gives a larger step and so a larger area, holds only for k > 0.
  /// @throws std::invalid_argument "Fmfnn: slope: ..." otherwise.
  Fmfnn(fuzzy::TakagiSugenoTable weights, double slope);

  /// Initial network from the coarse rules of Eq. (3), "F3 Small -> δX3 Large, Medium -> Medium,
  /// Large -> Small": with s the step at D and f = layout.set_point_step_fraction, the command
  /// at the centres, k lambda_j = s (f + (1 − f) min(1, (F3^T − c_j) / (F3^T − F3^D))), falls
  /// linearly in F3 from s at F3^D (and below) to the Small step f s at F3^T, Medium halfway, and
  /// the centre above F3^T backs off by −f s. It roughly follows the desired trajectory,
  /// decelerating too early and settling just beyond F3^T; learning corrects both.
  /// @param step_at_d approach step per visual sample at D [m], > 0, e.g.
  ///        DesiredTrajectory::approachStepAtD().
  /// @throws std::invalid_argument for an invalid layout, areas, step or slope.
  static Fmfnn initial(double f3_at_d, double f3_at_t, double step_at_d, const FmfnnLayout& layout,
                       double slope = 1.0);

  /// Approach step δX3 [m] toward the object for the area f3 [px²], Eq. (4), (7); NaN for NaN.
  double step(double f3) const { return slope_ * weights_.evaluate(f3); }

  double slope() const { return slope_; }
  std::size_t size() const { return weights_.size(); }
  const std::vector<double>& centres() const { return weights_.centres(); }
  const std::vector<double>& weights() const { return weights_.outputs(); }
  const fuzzy::TakagiSugenoTable& table() const { return weights_; }

  /// The (at most two) rules firing for f3 and their memberships Phi_i(f3).
  std::array<fuzzy::Membership, 2> activeMemberships(double f3) const { return weights_.activeMemberships(f3); }

  /// Adds delta to lambda_i. @throws as fuzzy::TakagiSugenoTable::setOutput().
  void addToWeight(std::size_t i, double delta) { weights_.setOutput(i, weights_.output(i) + delta); }

  bool operator==(const Fmfnn& other) const { return slope_ == other.slope_ && weights_ == other.weights_; }
  bool operator!=(const Fmfnn& other) const { return !(*this == other); }

private:
  fuzzy::TakagiSugenoTable weights_;
  double slope_;
};

/// The networks G_1 ... G_m of §3, one per trajectory class, keyed by δF3 at D, and their
/// interpolation Psi of Eq. (12) for a δF3 that was not learnt.
class FmfnnSet
{
public:
  /// @param delta_f3 δF3 key of each network [px²/sample], finite, > 0, strictly increasing.
  /// @param networks one per key.
  /// @throws std::invalid_argument "FmfnnSet: <field>: ...".
  FmfnnSet(std::vector<double> delta_f3, std::vector<Fmfnn> networks);

  /// Approach step δX3 [m] for area f3 [px²] on an approach identified by delta_f3
  /// [px²/sample], the δF3 measured at D. Eq. (12) as a convex blend: with
  /// w = (δF3 − δF3^i) / (δF3^{i+1} − δF3^i), δX3 = (1 − w) G_i(F3) + w G_{i+1}(F3), which is
  /// G_i exactly at δF3^i and continuous in δF3. Outside the keys the nearest network is used.
  /// NaN when either input is NaN.
  double step(double f3, double delta_f3) const;

  /// The networks that step() blends for delta_f3.
  ClassBracket bracket(double delta_f3) const { return bracketClass(delta_f3_, delta_f3); }

  std::size_t size() const { return networks_.size(); }
  const std::vector<double>& deltaF3Keys() const { return delta_f3_; }
  const std::vector<Fmfnn>& networks() const { return networks_; }
  const Fmfnn& network(std::size_t i) const { return networks_.at(i); }

  /// Replaces network i, e.g. by the one a trainer has learnt. @throws std::out_of_range.
  void replaceNetwork(std::size_t i, Fmfnn network);

  bool operator==(const FmfnnSet& other) const
  {
    return delta_f3_ == other.delta_f3_ && networks_ == other.networks_;
  }
  bool operator!=(const FmfnnSet& other) const { return !(*this == other); }

private:
  std::vector<double> delta_f3_;
  std::vector<Fmfnn> networks_;
};

/// One initial network (Fmfnn::initial()) per trajectory of the library, each starting from its
/// trajectory's F3^D, F3^T and approachStepAtD().
/// @throws std::invalid_argument as Fmfnn::initial(), std::logic_error when a trajectory has no
///         distances.
FmfnnSet initialFmfnnSet(const TrajectoryLibrary& library, const FmfnnLayout& layout, double slope = 1.0);

/// The networks of `like` with every weight replaced by step / k: a set that commands the same
/// step at every area, for ablations (a network that learnt nothing).
/// @param step [m], finite.
/// @throws std::invalid_argument for a non-finite step.
FmfnnSet constantFmfnnSet(const FmfnnSet& like, double step);

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_FMFNN_H
