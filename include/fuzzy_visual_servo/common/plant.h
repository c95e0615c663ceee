#ifndef FUZZY_VISUAL_SERVO_COMMON_PLANT_H
#define FUZZY_VISUAL_SERVO_COMMON_PLANT_H

#include <string>
#include <vector>

namespace fuzzy_visual_servo
{
/// The robot and camera as the control loop sees them (issue 22, "the plant as data"): how often
/// an image comes, how many samples a command waits before it is executed, how each axis follows
/// its commands, and how far it may move per sample. The learned tables record the plant they
/// were learned on (learning::TrajectoryLibraryFile::plant), the predictive law models it.
struct Plant
{
  double visual_period = 0.16;  ///< time between two images [s]
  /// Samples from the image a command answers to the start of its execution [visual samples].
  int command_delay_samples = 1;
  double lag_pole = 6.5;           ///< each translation follows its commands as a/(s + a) [1/s]
  double rotation_lag_pole = 6.5;  ///< the same for the rotations [1/s]
  double max_translation = 0.011;  ///< largest translation per axis per sample [m]
  double max_rotation = 0.0872664625997165;  ///< largest rotation per axis per sample [rad]

  bool operator==(const Plant& other) const
  {
    return visual_period == other.visual_period && command_delay_samples == other.command_delay_samples &&
           lag_pole == other.lag_pole && rotation_lag_pole == other.rotation_lag_pole &&
           max_translation == other.max_translation && max_rotation == other.max_rotation;
  }
  bool operator!=(const Plant& other) const { return !(*this == other); }
};

/// The longest command delay, from the image a command answers to the start of its execution,
/// that a scenario may give the simulated robot and the predictive law models [visual samples].
constexpr int kMaxCommandDelaySamples = 10;

/// The command delay the FMFNN learns with [visual samples]: the paper's one (§5). A learning
/// trial on a plant with a longer delay predicts the rest of it away with the plant's model
/// (control::learningTrialParameters), so that the static map Psi from area to step is learnt
/// as on a plant with this delay and the plant's own lags; the loop it closes is then stable
/// where Psi's own would ring (docs/paper_notes.md, "Trials that predict the delay").
constexpr int kNetworkCommandDelaySamples = 1;

/// The command delay the networks learnt on `plant` see: the plant's own, at most
/// kNetworkCommandDelaySamples [visual samples].
int networkCommandDelay(const Plant& plant);

/// The first field of `plant` out of range, as "field: message" with the field's file name
/// (visual_period_s, command_delay_samples, lag_pole_per_s, rotation_lag_pole_per_s,
/// max_translation_m, max_rotation_rad); empty when it is valid.
std::string findPlantProblem(const Plant& plant);

/// The fields in which two plants differ, each "name a vs b" in the file's units
/// (e.g. "command_delay_samples 1 vs 2"); empty when they are the same.
std::vector<std::string> plantDifferences(const Plant& a, const Plant& b);

/// One line: "visual period 0.16 s, command delay 1 sample(s), lag poles 6.5 / 6.5 1/s, at most
/// 0.011 m and 0.0873 rad per sample".
std::string describePlant(const Plant& plant);

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_COMMON_PLANT_H
