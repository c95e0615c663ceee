#ifndef FUZZY_VISUAL_SERVO_LEARNING_TRAJECTORY_LIBRARY_FILE_H
#define FUZZY_VISUAL_SERVO_LEARNING_TRAJECTORY_LIBRARY_FILE_H

#include <optional>
#include <string>

#include "fuzzy_visual_servo/common/plant.h"
#include "fuzzy_visual_servo/io/provenance.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// A TrajectoryLibrary with the name and provenance its file stores. File layout, in the
/// conventions of io::RuleTable files:
///
///     schema_version: 1
///     name: approach_l1_to_l4
///     provenance: {tool: ..., parameters: {...}, scenario: ..., date: ...}
///     sample_period: 0.16                  # [s]
///     plant:                               # optional: the plant the trajectories were recorded on
///       visual_period_s: 0.16              # = sample_period
///       command_delay_samples: 1
///       lag_pole_per_s: 6.5
///       rotation_lag_pole_per_s: 6.5
///       max_translation_m: 0.011
///       max_rotation_rad: 0.0873
///     trajectory_count: 2
///     trajectories:
///       - delta_f3_at_d: 823.4             # [px²/sample], strictly increasing down the list
///         f3_at_d: 11223.8                 # [px²]
///         f3_at_t: 14731.7                 # [px²]
///         distance_to_target: [...]        # [m], optional
///         f3: [11223.8, 12131.0, ...]      # [px²], F3^R(t) for t = 0, 1, ...
///       - ...
///
/// Readers accept the keys in any order; unknown keys are errors. Writers put each
/// trajectory's f3 last and state trajectory_count, so that a file cut anywhere, also between
/// two trajectories, is rejected.
struct TrajectoryLibraryFile
{
  std::string name;  ///< identifier, [A-Za-z_][A-Za-z0-9_]*
  io::Provenance provenance;
  TrajectoryLibrary library;
  /// The plant the trajectories were recorded (and the networks learnt) on; none in files made
  /// before the tables recorded it. Its visual period is the library's sample period.
  std::optional<Plant> plant;

  bool operator==(const TrajectoryLibraryFile& other) const
  {
    return name == other.name && provenance == other.provenance && library == other.library && plant == other.plant;
  }
  bool operator!=(const TrajectoryLibraryFile& other) const { return !(*this == other); }
};

/// Schema version this build reads and writes.
constexpr int kTrajectoryLibrarySchemaVersion = 1;

/// Loads and validates a trajectory library file.
/// @throws std::runtime_error when the file cannot be read, io::FileFormatError naming the file
///         and the field (e.g. "trajectories[1].f3[4]") otherwise.
TrajectoryLibraryFile loadTrajectoryLibrary(const std::string& path);

/// As loadTrajectoryLibrary(), from text; source names the text in error messages.
TrajectoryLibraryFile parseTrajectoryLibrary(const std::string& text, const std::string& source);

/// YAML text of a library; the same library always gives the same bytes, and parsing it gives
/// back exactly the same doubles.
/// @throws std::invalid_argument "trajectory library: name: ..." when name is no identifier.
std::string formatTrajectoryLibrary(const TrajectoryLibraryFile& file);

/// Writes formatTrajectoryLibrary() atomically (io::writeFileAtomically()); an invalid library
/// is refused before anything is written.
/// @throws std::invalid_argument for an invalid library, std::runtime_error when writing fails;
///         path is then unchanged.
void saveTrajectoryLibrary(const TrajectoryLibraryFile& file, const std::string& path);

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_TRAJECTORY_LIBRARY_FILE_H
