#ifndef FUZZY_VISUAL_SERVO_LEARNING_PLANT_IDENTIFICATION_H
#define FUZZY_VISUAL_SERVO_LEARNING_PLANT_IDENTIFICATION_H

#include <cstddef>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace learning
{
/// One image of a recorded run, as a robot's bag holds it: the distance to the square the
/// estimator read from the image, and the motion along the line of sight commanded in answer to
/// it. Nothing of the simulator's ground truth.
struct IdentificationSample
{
  /// Estimated camera-square distance Z_c* of this image (PoseEstimate.z) [m]; NaN when the
  /// image had no valid estimate (the transitions from and to it are not used).
  double distance = 0.0;
  /// deltaX3 commanded in answer to this image (CameraMotion.translation.z) [m].
  double command = 0.0;
};

/// One run: consecutive images one visual period apart, from the robot at rest (nothing
/// commanded before the first image is still under way).
using IdentificationRun = std::vector<IdentificationSample>;

/// The plant's timing, identified (issue 22, "the plant identified from the recording").
struct PlantIdentification
{
  int command_delay_samples = 0;  ///< samples from an image to the start of its command's execution
  double lag_pole = 0.0;          ///< a of a/(s + a) for the translation along the line of sight [1/s]
  /// Observed over modelled motion (least squares): 1 for an estimator whose distances are to
  /// scale; it absorbs a scale error of the estimate, so the timing is found without it [1].
  double gain = 0.0;
  /// RMS of the observed motion the model leaves unexplained, over the RMS of the observed motion [1].
  double residual = 0.0;
  std::size_t transitions = 0;  ///< image-to-image motions fitted
  double visual_period = 0.0;   ///< of the recording [s]
};

/// The most transitions identifyPlant() needs before it decides; fewer are refused.
constexpr std::size_t kMinIdentificationTransitions = 20;

/// Finds the command delay d (0..max_delay) and lag pole a with which the recorded commands
/// explain the observed approach: the camera's motion between images k and k+1 along its line
/// of sight is modelled as sum_j c_j (1 - q) q^(k - j - d) over the commands c_j with j + d <= k,
/// q = exp(-a T), the model the predictive law plans with (control::ServoController), and
/// compared with z_k - z_(k+1). For each d, a is searched over [0.2, 200] 1/s (a log grid, then a
/// golden-section refinement); the gain is fitted in closed form.
/// @throws std::invalid_argument naming `source` when the recording cannot identify the plant:
///         too few transitions (kMinIdentificationTransitions), no commanded motion, an
///         observed motion that does not follow the commands (gain outside [0.5, 2] or a residual
///         above 0.5), or a period that is not > 0.
PlantIdentification identifyPlant(const std::vector<IdentificationRun>& runs, double visual_period,
                                  const std::string& source, int max_delay = 5);

/// The identified pole as the tables record it: to two significant digits, the precision the
/// identification promises (10 %), so that recordings of one robot give one plant.
double recordedPole(double identified_pole);

/// Where learningParametersFor() is anchored: the rate and credit delay the shipped tables were
/// learnt with on the paper's plant (visual period 0.16 s).
struct CreditAnchor
{
  static constexpr double eta = 1.0e-6;         ///< [m/px^2]
  static constexpr double visual_period = 0.16; ///< [s]
  static constexpr double credit_delay = 3.0;   ///< [samples]
};

/// Eq. (11)'s credit delay d and rate eta for a plant (issue 22, "learning that follows the
/// plant"), over `base` (whose rule is kept):
/// - d: the image at which a command's motion is centred. A command answered to image t starts
///   command_delay_samples later and is followed through a/(s + a) for one sample, so its motion
///   is centred (command_delay_samples + 1/2) T + 1/a after t, and lies between images at the
///   end of a sample: d = round(command_delay_samples + 1 + 1/(a T)), at most
///   LearningParameters::kMaxCreditDelay. The paper's plant: round(1 + 1 + 0.96) = 3.
/// - eta = CreditAnchor::eta (T / CreditAnchor::visual_period) (CreditAnchor::credit_delay / d),
///   1e-6 m/px^2 on the paper's plant, at most LearningParameters::kMaxEta: the weights are steps per sample, so a rate per sample scales with
///   T; the error reaches the rules d samples late, and an integrating correction of a process
///   that answers late is stable only with a gain that falls as the delay grows.
/// @throws std::invalid_argument for a negative delay, or a pole or period that is not finite > 0.
LearningParameters learningParametersFor(int command_delay_samples, double lag_pole, double visual_period,
                                         LearningParameters base = LearningParameters());

/// "command delay 1 sample(s), lag pole 6.52 1/s (gain 0.998, residual 0.031 over 412 transitions)".
std::string describeIdentification(const PlantIdentification& identified);

}  // namespace learning
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_LEARNING_PLANT_IDENTIFICATION_H
