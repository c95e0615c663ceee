#ifndef FUZZY_VISUAL_SERVO_LEARNING_DESIRED_TRAJECTORY_H
#define FUZZY_VISUAL_SERVO_LEARNING_DESIRED_TRAJECTORY_H

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/learning/class_keys.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// Desired feature trajectory F3^R(t) of §3: the image area of the square measured at every
/// visual sample while the robot's own linear move carries the camera from D (where the move
/// starts to decelerate) to the target T. Sample t is t visual samples after D, so F3^R(0) is
/// measured at D. Different start positions L_i reach D with different speeds; δF3 at D tells
/// them apart.
struct DesiredTrajectory
{
  double delta_f3_at_d = 0.0;  ///< δF3 = F3(t_D) − F3(t_D − 1) [px²/sample], > 0
  double f3_at_d = 0.0;        ///< F3^D, area at D [px²], normally f3[0]
  double f3_at_t = 0.0;        ///< F3^T, area at the target [px²], > F3^D; the set point
  std::vector<double> f3;      ///< F3^R(0..N−1) [px²], N >= 2, each finite and > 0
  /// Distance from the camera to T at each sample [m], each >= 0; empty when not measured.
  std::vector<double> distance_to_target;
  /// How long before f3[0] the area crossed F3^D [visual samples], in [0, 1): 0 when the
  /// trajectory begins exactly at F3^D (the move from L_1, whose D defines F3^D); a move from L_i
  /// that passes the same D crosses it between two images. Lets runs that reach D at another
  /// phase be compared with F3^R on the time since the crossing (referenceSinceCrossing()).
  double crossing_offset = 0.0;

  /// Number of samples N.
  std::size_t size() const { return f3.size(); }

  /// F3^R(t) [px²]; after the last sample the trajectory holds its last value, the camera being
  /// at rest at T.
  double reference(std::size_t t) const { return t < f3.size() ? f3[t] : f3.back(); }

  /// Distance covered in the first visual sample after D [m], distance_to_target[0] −
  /// distance_to_target[1]: the speed with which the move leaves D, from which the initial
  /// network of Eq. (3) starts.
  /// @throws std::logic_error when no distances were recorded.
  double approachStepAtD() const;

  /// F3^R at tau visual samples after the area crossed F3^D [px²], tau >= 0: linear between
  /// F3^D at tau = 0, f3[0] at crossing_offset and the samples after it; held at the last
  /// sample after the end.
  double referenceSinceCrossing(double tau) const;

  /// The first field that breaks the invariant stated at it, if any.
  std::optional<FieldProblem> findProblem() const;

  /// @throws std::invalid_argument "DesiredTrajectory: <field>: <problem>" for findProblem().
  void validate() const;

  /// Cuts the desired trajectory out of the samples of one linear move, §3: the samples from D
  /// on whose area is at least F3^D ("F3's larger than F3^D are memorized"), up to the first one
  /// below it, which only an approach that has turned back produces. F3^T is the last sample
  /// kept, the camera being at rest at T when the recording ends.
  /// @param f3_series F3 at every visual sample of the move [px²].
  /// @param distance_to_target distance to T at the same samples [m], or empty.
  /// @param index_of_d sample D, >= 1 so that δF3 at D exists, e.g. from findDecelerationStart()
  ///        for the move from L_1 and from findSampleReaching() for moves from L_i passing the
  ///        same D.
  /// @throws std::invalid_argument when the series do not allow it (sizes, D out of range, an
  ///         area not growing at D, fewer than two samples kept, a non-finite value).
  static DesiredTrajectory fromLinearMove(const std::vector<double>& f3_series,
                                          const std::vector<double>& distance_to_target, std::size_t index_of_d);

  /// The desired trajectory of a linear move from L_i that passes the D of another move
  /// (§5: "feature trajectories for various robot speeds passing through the position D"):
  /// F3^D is given, D is the first sample reaching it (findSampleReaching()), δF3 at D is
  /// deltaF3AtCrossing() there, so that the key does not depend on when between two images the
  /// move passed D, and F3^R are the samples from there on with F3 >= F3^D.
  /// @throws std::invalid_argument as fromLinearMove(), and when fewer than two samples precede
  ///         D (the move starts too close to D for δF3 to be measured there).
  static DesiredTrajectory fromLinearMovePassing(const std::vector<double>& f3_series,
                                                 const std::vector<double>& distance_to_target, double f3_at_d);

  bool operator==(const DesiredTrajectory& other) const;
  bool operator!=(const DesiredTrajectory& other) const { return !(*this == other); }
};

/// Sample D of a linear move: the last sample reached at top speed, after which the robot
/// decelerates (t_D in Fig. 6). With s_k = d_k − d_{k+1} the distance covered between samples k
/// and k + 1 and s_max the largest, D = k* + 1 for the last k* with s_{k*} >= (1 − tolerance)
/// s_max, so that F3(D) − F3(D − 1) is the area change at top speed.
/// @param distance_to_target distance to T at every visual sample [m], at least 3 samples.
/// @param speed_tolerance relative speed drop [1] in [0, 1) that counts as deceleration; it
///        absorbs the ripple of the speed at cruise.
/// @throws std::invalid_argument for fewer than 3 samples, non-finite distances, a tolerance
///         out of range, or a series that never approaches T.
std::size_t findDecelerationStart(const std::vector<double>& distance_to_target, double speed_tolerance = 0.01);

/// δF3 at the instant a sampled approach crosses f3_threshold [px²/sample]. With k the first
/// sample reaching the threshold and φ = (threshold − F3(k−1)) / (F3(k) − F3(k−1)) in (0, 1] how
/// far into the interval k − 1 .. k the crossing lies, the backward differences at k − 1 and k
/// interpolated at φ: exactly F3(k) − F3(k−1) when F3(k) is the threshold (φ = 1). The raw
/// difference at k would depend on the sampling phase: a move that passes D just after an image
/// shows a difference up to one sample's growth of δF3 (about 10 % near D) larger.
/// @throws std::invalid_argument when k < 2 and φ < 1 (the difference at k − 1 is unknown), when
///         the area does not grow at k, or for non-finite areas.
double deltaF3AtCrossing(const std::vector<double>& f3_series, std::size_t k, double f3_threshold);

/// First sample whose area reaches f3_threshold, e.g. F3^D, for a move from L_i that passes the
/// same D as the move from L_1.
/// @throws std::invalid_argument when no sample does, or when it is sample 0 (δF3 would not
///         exist there).
std::size_t findSampleReaching(const std::vector<double>& f3_series, double f3_threshold);

/// The images of one linear move to T (§5), as recorded in the simulator or on a robot: what
/// cutDesiredTrajectories() takes.
struct LinearMoveSeries
{
  std::string name;  ///< names the move in error messages, e.g. "linear move from (0.13, 0.558, 0.108)"
  std::vector<double> time;                ///< of each image on the move's clock [s]
  std::vector<double> f3;                  ///< area measured in each image [px²]
  std::vector<double> distance_to_target;  ///< camera to T at each image [m]
  /// When the move starts to decelerate on the same clock [s]: t_D of its trapezoidal profile,
  /// for a move executed through a command delay the plan's t_D plus that delay.
  double deceleration_start_time = 0.0;
  /// Leading images taken before the camera started on the move [images]: 0 when the first image
  /// is already taken in motion (the simulator's linear move), the command delay and one more
  /// for a move commanded image by image from rest. They are not images of the move's own before
  /// D (cutDesiredTrajectories()).
  std::size_t images_before_motion = 0;
};

/// What cutDesiredTrajectories() made of one move.
struct CutLinearMove
{
  /// D of this move: for the move that defines D (the first) the image nearest in time to its
  /// t_D, for the others the first image whose area reaches that F3^D.
  std::size_t index_of_d = 0;
  double speed_at_d = 0.0;  ///< distance covered in the sample before D per second [m/s]
  DesiredTrajectory trajectory;  ///< F3^R of the move: from D on, F3 >= F3^D
};

/// Images a linear move takes in motion before D at least, so that its δF3 there is measured in
/// motion (cutDesiredTrajectories()).
constexpr std::size_t kImagesInMotionBeforeD = 3;

/// The desired trajectories of §5 with one D: the first move (L_1) defines it as its image
/// nearest in time to its deceleration_start_time, and F3^D as the area measured there; every
/// move, the first included, passes the same D (DesiredTrajectory::fromLinearMovePassing()). On
/// a robot slower than its plan the camera is still far back when the plan decelerates, and a
/// start close to T may lie past that D: D then moves on along the first move's images to the
/// first one that every move reaches only after `images_before_d` images of its own in motion
/// (after its images_before_motion), so that δF3 there is measured in motion.
/// @param sample_period visual period [s], > 0, for speed_at_d.
/// @throws std::invalid_argument naming the move (LinearMoveSeries::name): series of unequal
///         sizes, a move past D, a move whose trajectory cannot be cut.
std::vector<CutLinearMove> cutDesiredTrajectories(const std::vector<LinearMoveSeries>& moves, double sample_period,
                                                  std::size_t images_before_d = kImagesInMotionBeforeD);

/// Desired trajectories of one linear path, one per start position L_i, keyed by δF3 at D, and
/// the visual sampling period they were recorded with.
class TrajectoryLibrary
{
public:
  /// @param sample_period visual sampling period [s], > 0 (160 ms in the paper).
  /// @param trajectories at least one, each valid, in strictly increasing order of
  ///        delta_f3_at_d.
  /// @throws std::invalid_argument "TrajectoryLibrary: trajectories[i].<field>: <problem>".
  TrajectoryLibrary(double sample_period, std::vector<DesiredTrajectory> trajectories);

  double samplePeriod() const { return sample_period_; }
  std::size_t size() const { return trajectories_.size(); }
  const std::vector<DesiredTrajectory>& trajectories() const { return trajectories_; }
  const DesiredTrajectory& trajectory(std::size_t i) const { return trajectories_.at(i); }
  /// δF3 keys, one per trajectory, strictly increasing [px²/sample].
  const std::vector<double>& deltaF3Keys() const { return keys_; }

  /// The pair of trajectories whose δF3 brackets a measured one, Eq. (12).
  ClassBracket bracket(double delta_f3) const { return bracketClass(keys_, delta_f3); }

  /// The class the servo switches on: the one whose move passes D fastest, i.e. with the largest
  /// approach step at D (the full-speed class of a start far from T); its F3^D is the servo's
  /// threshold (ServoParameters::f3_at_d).
  /// @throws std::logic_error when a trajectory has no distances (DesiredTrajectory::approachStepAtD()).
  std::size_t fullSpeedClass() const;
  /// F3^D of fullSpeedClass() [px²].
  double fullSpeedF3AtD() const { return trajectory(fullSpeedClass()).f3_at_d; }

  bool operator==(const TrajectoryLibrary& other) const;
  bool operator!=(const TrajectoryLibrary& other) const { return !(*this == other); }

private:
  double sample_period_;
  std::vector<DesiredTrajectory> trajectories_;
  std::vector<double> keys_;
};

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_DESIRED_TRAJECTORY_H
