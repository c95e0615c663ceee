#ifndef FUZZY_VISUAL_SERVO_EXPERIMENTS_ABLATION_H
#define FUZZY_VISUAL_SERVO_EXPERIMENTS_ABLATION_H

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
/// Which networks give the D->T step: the learnt ones, the coarse rules of Eq. (3) they were
/// learnt from, or a network that knows nothing (every weight the same step). The last two are
/// the ablations that show whether the learnt tables matter.
struct NetworkChoice
{
  enum class Kind
  {
    Learned,   ///< the tables file (`learned`)
    Initial,   ///< Eq. (3)'s rules before learning, laid out as the tables file records (`initial`)
    Constant,  ///< every weight giving `constant_step` (`constant:MM`, MM in millimetres)
  };
  Kind kind = Kind::Learned;
  double constant_step = 0.0;  ///< [m]

  /// "learned", "initial" or "constant:11" (the step in millimetres, as few digits as exact).
  std::string name() const;
  /// @throws std::invalid_argument naming the text when it is none of the forms, or the step is
  ///         not a finite number.
  static NetworkChoice parse(const std::string& text);
};

/// The networks of a choice: `learned` itself, initialFmfnnSet() of the library with the layout
/// and slope `learned` records, or constantFmfnnSet() of `learned`.
/// @throws std::invalid_argument when the set and the library do not belong together.
learning::FmfnnSet chooseNetworks(const NetworkChoice& choice, const learning::FmfnnSetFile& learned,
                                  const learning::TrajectoryLibrary& library);

/// One row of the ablation: a law and a choice of networks, servoing from one start.
struct AblationRun
{
  control::ControlLaw law = control::ControlLaw::Paper;
  NetworkChoice network;
  ServoRun run;
};

/// Servos from every start with every law and every choice of networks (laws outermost), each
/// law's parameters from `laws` (e.g. the law files), F3^D as given.
std::vector<AblationRun> runAblation(ExperimentRig& rig, const std::vector<control::ServoParameters>& laws,
                                     const std::vector<NetworkChoice>& networks,
                                     const std::vector<sim::CameraPose>& starts,
                                     const learning::FmfnnSetFile& learned, const learning::TrajectoryLibrary& library,
                                     const ServoRunOptions& options = ServoRunOptions());

}  // namespace experiments
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_EXPERIMENTS_ABLATION_H
