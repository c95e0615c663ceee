#ifndef FUZZY_VISUAL_SERVO_LEARNING_RETRAINING_H
#define FUZZY_VISUAL_SERVO_LEARNING_RETRAINING_H

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzzy_visual_servo/io/provenance.h"
#include "fuzzy_visual_servo/learning/desired_trajectory.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// The recorded D->T samples of one approach: one trial of one trajectory class, in the order
/// they were taken (e.g. the FeatureTrajectorySample messages of one servo in a bag).
struct RecordedSegment
{
  std::string source;                ///< where the samples were read, e.g. "run.bag, topic trajectory_samples"
  std::size_t trial = 0;             ///< trial number as recorded
  std::size_t trajectory_class = 0;  ///< class of the samples; meaningless when there are none
  std::vector<TrajectorySample> samples;

  /// "<source>, trial N, class C" (without the class when there are no samples), for messages.
  std::string describe() const;
};

/// Refuses a recording given twice by content (issue 26, row 10: a copy of a bag under another
/// name trained twice): two segments whose samples are all equal (a real run never repeats
/// another sample for sample, image noise alone differs).
/// @throws std::invalid_argument naming both segments (RecordedSegment::describe()).
void refuseRepeatedSegments(const std::vector<RecordedSegment>& segments);

/// Cuts recorded samples into segments, keeping their order: a new segment begins wherever the
/// trial or the class changes, so a trial number that comes back after another trial (a
/// controller restarted during the recording) is a segment of its own.
std::vector<RecordedSegment> splitIntoSegments(const std::vector<TrajectorySample>& samples, const std::string& source);

/// Number of Eq. (11) updates a replay of samples makes: one per sample preceded by
/// credit_delay consecutive samples (in t) of the same segment; after a gap learning resumes
/// only credit_delay samples later (FmfnnTrainer::replay()).
std::size_t countUpdates(const std::vector<TrajectorySample>& samples, std::size_t credit_delay);

/// Throws std::invalid_argument unless network i of the set belongs to class i of the library:
/// as many networks as classes and the same delta F3 keys.
/// @param what names the two, e.g. "new.yaml and the reference trajectories of run.bag".
void requireMatchingClasses(const FmfnnSet& networks, const TrajectoryLibrary& library, const std::string& what);

/// Checks the segments before anything is learnt. Each problem is an std::invalid_argument
/// naming the segment (source, trial, class) and the field:
/// - no segment at all;
/// - an empty segment, or one too short to learn from: fewer than credit_delay + 1 consecutive
///   samples give no update of Eq. (11);
/// - a class outside the library, samples of another trial or class inside a segment;
/// - t not strictly increasing;
/// - f3 or f3_reference not a finite area > 0;
/// - f3_reference not the library's F3^R(t) of the class: the samples were recorded against
///   another trajectory library, and Eq. (11) would learn toward the wrong reference.
void validateSegments(const std::vector<RecordedSegment>& segments, const TrajectoryLibrary& library,
                      const LearningParameters& learning);

/// What replaying one segment did.
struct SegmentReport
{
  std::string source;
  std::size_t trial = 0;
  std::size_t trajectory_class = 0;
  std::size_t samples = 0;
  std::size_t updates = 0;      ///< Eq. (11) updates made
  /// Samples the segment's t skips (from its first t to its last): lost between the controller
  /// and the recording; learning resumes credit_delay samples after each gap [samples].
  std::size_t missing = 0;
  double rms_f3_error = 0.0;    ///< recorded, over the segment: F3^R(t) − F3(t) [px²]
  double final_f3_error = 0.0;  ///< recorded, |F3 − F3^T| at the last sample [px²]
};

/// What open-loop retraining did, for its summary line.
struct RetrainingSummary
{
  std::size_t samples = 0;   ///< samples replayed
  std::size_t updates = 0;   ///< Eq. (11) updates
  std::vector<SegmentReport> segments;
  std::vector<std::size_t> segments_per_class;
  /// Recorded RMS F3 error [px²] over the first, and over the last, segment of every class that
  /// has one: how the error of the recorded runs evolved. The error of the retrained table
  /// itself needs a closed loop (the simulator, or the robot after reload_tables).
  double rms_f3_error_first = 0.0;
  double rms_f3_error_last = 0.0;
  /// Largest change of a rule's command k lambda_i [m].
  double max_step_change = 0.0;
};

struct RetrainingResult
{
  FmfnnSet networks;
  RetrainingSummary summary;
};

/// Open-loop retraining (§3, Eq. 11 without a plant): one FmfnnTrainer per class, starting from
/// the networks given, replays the segments of its class in the order given
/// (FmfnnTrainer::replay()), each segment as a trial of its own. Replaying the records of an
/// online training from the same initial networks therefore gives its weights bit for bit.
/// Everything is validated (requireMatchingClasses(), validateSegments()) before anything is
/// learnt; progress is called after each segment.
/// @throws std::invalid_argument as the validations and LearningParameters::validate().
RetrainingResult retrainOpenLoop(const FmfnnSet& initial, const TrajectoryLibrary& library,
                                 const std::vector<RecordedSegment>& segments, const LearningParameters& learning,
                                 const std::function<void(const SegmentReport&)>& progress = nullptr);

/// The learning parameters recorded with a table (recordTraining(): learning_rule, eta,
/// credit_delay), each defaulting to fallback's when the provenance lacks it.
/// @param source the file the provenance was read from, named in a message (io::parameterField())
/// @throws std::invalid_argument "<source>: provenance.parameters.<key>: ..." for a value that
///         does not parse.
LearningParameters recordedLearningParameters(const io::Provenance& provenance, const LearningParameters& fallback,
                                              const std::string& source);

/// A count recorded with a table (e.g. "trials", "hold_samples"), fallback when it is absent.
/// @throws std::invalid_argument "<source>: provenance.parameters.<key>: ..." for a value that
///         is not a count.
std::size_t recordedCount(const io::Provenance& provenance, const std::string& key, std::size_t fallback,
                          const std::string& source);

/// The layout and slope recorded with a table (recordTraining()), each defaulting to fallback's.
/// @throws std::invalid_argument "<source>: provenance.parameters.<key>: ..." for a value that
///         does not parse.
FmfnnLayout recordedLayout(const io::Provenance& provenance, const FmfnnLayout& fallback, const std::string& source);
double recordedSlope(const io::Provenance& provenance, double fallback, const std::string& source);

/// Stores the start L_i of each class of a trajectory library in its provenance, as parameters
/// "start_<i>" = "x,y,z" [m] at full precision, so that the library's file (and the
/// reference_trajectories message made from it) says where to servo from to retrain in the
/// simulator.
void recordStarts(const std::vector<Eigen::Vector3d>& starts, io::Provenance* provenance);

/// The starts recordStarts() stored, one per class; nullopt for a class without one.
/// @throws std::invalid_argument "<source>: provenance.parameters.start_<i>: ..." for a value
///         that is not three finite numbers.
std::vector<std::optional<Eigen::Vector3d>> recordedStarts(const io::Provenance& provenance, std::size_t classes,
                                                           const std::string& source);

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_RETRAINING_H
