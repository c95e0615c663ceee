#ifndef FUZZY_VISUAL_SERVO_SIM_CAMERA_FAULTS_H
#define FUZZY_VISUAL_SERVO_SIM_CAMERA_FAULTS_H

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>

#include "fuzzy_visual_servo/sim/scara_simulator.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// Faults of the camera and its link, between the exposure and the delivery of an image (issue
/// 13). Image noise and blur are the renderer's (RenderSettings::noise_sigma, blur_sigma); these
/// are the rest. All off by default. Ranges in docs/file_formats.md ("Faults").
struct FaultSettings
{
  double drop_probability = 0.0;    ///< chance an exposure is never delivered [0, 0.9]
  int delay_samples = 0;            ///< every image arrives this many visual samples late [0, 10] (its stamp stays its exposure's)
  double repeat_probability = 0.0;  ///< chance the camera delivers its previous frame again (same stamp, same pixels) instead of the new one [0, 0.9]
  /// First exposure with the square hidden, counted from 1 after a reset, or (occlusion_from_d)
  /// after the image on which the servo entered D->T; 0 = no occlusion.
  int occlusion_start = 0;
  int occlusion_samples = 1;        ///< exposures it stays hidden [1, 10000], -1 = for good (cfg/ScaraSim.cfg's default too)
  bool occlusion_from_d = false;    ///< occlusion_start counts from D (headless runs only: ScaraSim does not see the phase)
  /// Every image late by a further uniform random 0..jitter_ms, its stamp still its exposure's
  /// (issue 22): it reaches the servo within its sample when the lateness is under one visual
  /// period, whole samples later otherwise; [0, 2000] [ms].
  double jitter_ms = 0.0;
  /// A change of light (issue 23): from this exposure on (counted as occlusion_start, from 1
  /// after a reset, or after D with exposure_from_d), every image's grey levels are multiplied by
  /// 2^exposure_ev and saturate at 0 and 255, as a camera's gain or shutter step; 0 = none.
  int exposure_start = 0;
  double exposure_ev = 0.0;         ///< the step [stops, EV], [-6, 6]
  bool exposure_from_d = false;     ///< exposure_start counts from D (headless runs only)
  std::uint64_t seed = 1;           ///< of the drop and repeat draws (and, from their own stream, the jitter's)

  bool any() const
  {
    return drop_probability > 0.0 || delay_samples > 0 || repeat_probability > 0.0 || occlusion_start > 0 ||
           jitter_ms > 0.0 || (exposure_start > 0 && exposure_ev != 0.0);
  }
};

/// @throws std::invalid_argument "<what>: <field> ..." for a value out of its range.
void validateFaultSettings(const FaultSettings& settings, const std::string& what);

/// Camera faults and render settings from "key=value,..." (the `experiment servo --fault`
/// syntax): drop=P, delay=K, jitter=MS, repeat=P, occlude=N[@S | @D+S] (N samples from exposure S, or S
/// samples after D; N = "forever" for good; S defaults to 1), exposure=EV[@S | @D+S] (a step of EV
/// stops from then on), noise=SIGMA, blur=SIGMA, seed=N.
/// `render` is changed only for noise and blur.
/// @throws std::invalid_argument naming the key for an unknown key, a malformed or out-of-range value.
FaultSettings parseFaultSpec(const std::string& spec, RenderSettings* render);

/// What the faults did since the reset.
struct FaultCounts
{
  std::size_t exposures = 0;  ///< images the simulator took
  std::size_t delivered = 0;  ///< images the camera handed on (a repeated one included)
  std::size_t dropped = 0;
  std::size_t repeated = 0;
  std::size_t occluded = 0;   ///< exposures with the square hidden
  std::size_t relit = 0;      ///< exposures taken after the exposure step
  /// Images a later one overtook on the link (jitter): delivered together, only the newest is kept.
  std::size_t overtaken = 0;
};

/// Applies FaultSettings to the stream of exposures. Per exposure: occludesNext() before it is
/// rendered (the simulator then renders it without the square, ScaraSimulator::setObjectHidden),
/// then deliver() with it. Deterministic for a seed. Not thread-safe.
class CameraFaults
{
public:
  explicit CameraFaults(const FaultSettings& settings = FaultSettings());

  /// The visual period the exposures come at [s] (the jitter's unit of lateness; default 0.16).
  /// @throws std::invalid_argument unless positive and finite.
  void setVisualPeriod(double seconds);

  /// @throws std::invalid_argument (validateFaultSettings); nothing changed then.
  void setSettings(const FaultSettings& settings);
  const FaultSettings& settings() const { return settings_; }

  /// Forgets every exposure and count and restarts the draws from the seed (a simulator reset).
  void reset();
  /// The servo entered D->T on the image of the last exposure: an occlusion_from_d occlusion is
  /// scheduled from there (the first call after a reset counts).
  void markD();

  /// Whether the square is hidden in the next exposure.
  bool occludesNext() const;
  /// Whether the next exposure is taken after the exposure step.
  bool relightsNext() const;
  /// Hands on the exposure just taken (which must follow occludesNext()): what the camera delivers
  /// now, if anything.
  std::optional<VisualSample> deliver(VisualSample exposure);

  const FaultCounts& counts() const { return counts_; }

private:
  FaultSettings settings_;
  std::mt19937_64 random_;
  std::mt19937_64 jitter_random_;  ///< its own stream: the drop and repeat draws stay as without jitter
  double visual_period_ = 0.16;    ///< [s]
  /// An image on the link and when it reaches the servo.
  struct InFlight
  {
    std::size_t due = 0;     ///< the exposure within whose sample it arrives
    double arrival = 0.0;    ///< sim time it arrives [s]
    VisualSample image;
  };
  std::deque<InFlight> in_flight_;  ///< in the order put on the link
  std::optional<VisualSample> last_sent_;  ///< the frame the camera last put on the link
  std::optional<std::size_t> d_exposure_;
  FaultCounts counts_;
  /// Whether the next exposure lies in the `samples` (-1: for good) from `start` (0: never),
  /// counted from the reset or, with from_d, from D.
  bool nextWithin(int start, int samples, bool from_d) const;
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_CAMERA_FAULTS_H
