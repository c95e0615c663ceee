#ifndef FUZZY_VISUAL_SERVO_CONTROL_LAW_FILE_H
#define FUZZY_VISUAL_SERVO_CONTROL_LAW_FILE_H

#include <string>

#include "fuzzy_visual_servo/control/servo_controller.h"

namespace fuzzy_visual_servo
{
namespace control
{
/// The parameters a control-law file sets (config/law_paper.yaml, config/law_predictive.yaml),
/// named as the ServoController nodelet's parameters, so that demo.launch loads the same file
/// into the nodelet that `experiment --law` reads: `law` (paper | predictive, required), and
/// optionally `kp`, `predict_target_motion`, `target_position_gain`, `target_velocity_gain`.
/// Other keys are refused, so that a misspelt parameter cannot go unnoticed.
/// @returns base with the file's values.
/// @throws std::runtime_error when the file cannot be read, io::FileFormatError naming the file
///         and the field for a bad value, std::invalid_argument for values the controller refuses.
ServoParameters applyLawFile(const std::string& path, ServoParameters base);

/// The default law of the experiments and of demo.launch (docs/paper_notes.md says why).
constexpr ControlLaw kDefaultLaw = ControlLaw::Predictive;

}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_CONTROL_LAW_FILE_H
