#ifndef FUZZY_VISUAL_SERVO_LEARNING_FMFNN_FILE_H
#define FUZZY_VISUAL_SERVO_LEARNING_FMFNN_FILE_H

#include <cstddef>
#include <string>

#include "fuzzy_visual_servo/io/provenance.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// A learnt FmfnnSet with the name and provenance its file stores ("fmfnn" tables). File
/// layout, in the conventions of io::RuleTable files:
///
///     schema_version: 1
///     name: approach_fmfnn
///     provenance: {tool: ..., parameters: {eta: ..., trials: ..., ...}, scenario: ..., date: ...}
///     network_count: 2
///     networks:
///       - delta_f3: 823.4                  # δF3 at D of the class [px²/sample], strictly increasing
///         slope: 1.0                       # k of g(u) = k u, Eq. (7)
///         centres: [10662.6, ...]          # basis function centres over F3 [px²]
///         weights: [0.0108, ...]           # lambda_i [m / k]
///       - ...
///
/// Network i commands δX3 = k sum_j weights[j] Phi_j(F3) [m]. Readers accept the keys in any
/// order; unknown keys are errors. Writers put each network's weights last and state
/// network_count, so that a file cut anywhere is rejected.
struct FmfnnSetFile
{
  std::string name;  ///< identifier, [A-Za-z_][A-Za-z0-9_]*
  io::Provenance provenance;
  FmfnnSet set;

  bool operator==(const FmfnnSetFile& other) const
  {
    return name == other.name && provenance == other.provenance && set == other.set;
  }
  bool operator!=(const FmfnnSetFile& other) const { return !(*this == other); }
};

/// Schema version this build reads and writes.
constexpr int kFmfnnSetSchemaVersion = 1;

/// Stores how a set was made in provenance.parameters: the layout of its initial networks
/// (rule_count, lower_margin, upper_margin, spacing_ratio, set_point_step_fraction), the slope,
/// the learning parameters (learning_rule, eta, credit_delay) and the number of trials. Numbers
/// at full precision; a tool adds its own parameters (e.g. a seed) beside them.
/// Stores the learning parameters (learning_rule, eta, credit_delay) in provenance.parameters,
/// as recordTraining() does and recordedLearningParameters() reads them.
void recordLearning(const LearningParameters& learning, io::Provenance* provenance);

void recordTraining(const FmfnnLayout& layout, double slope, const LearningParameters& learning, std::size_t trials,
                    io::Provenance* provenance);

/// Loads and validates an FMFNN set file.
/// @throws std::runtime_error when the file cannot be read, io::FileFormatError naming the file
///         and the field (e.g. "networks[0].weights") otherwise.
FmfnnSetFile loadFmfnnSet(const std::string& path);

/// As loadFmfnnSet(), from text; source names the text in error messages.
FmfnnSetFile parseFmfnnSet(const std::string& text, const std::string& source);

/// YAML text of a set; the same set always gives the same bytes, and parsing it gives back
/// exactly the same doubles.
/// @throws std::invalid_argument "fmfnn set: name: ..." when name is no identifier.
std::string formatFmfnnSet(const FmfnnSetFile& file);

/// Writes formatFmfnnSet() atomically (io::writeFileAtomically()); an invalid set is refused
/// before anything is written.
/// @throws std::invalid_argument for an invalid set, std::runtime_error when writing fails;
///         path is then unchanged.
void saveFmfnnSet(const FmfnnSetFile& file, const std::string& path);

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_FMFNN_FILE_H
