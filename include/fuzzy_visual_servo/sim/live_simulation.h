#ifndef FUZZY_VISUAL_SERVO_SIM_LIVE_SIMULATION_H
#define FUZZY_VISUAL_SERVO_SIM_LIVE_SIMULATION_H

#include <cstdint>
#include <optional>
#include <string>

#include "fuzzy_visual_servo/sim/camera_faults.h"
#include "fuzzy_visual_servo/sim/pipeline_sync.h"
#include "fuzzy_visual_servo/sim/scara_simulator.h"

namespace fuzzy_visual_servo
{
namespace sim
{
/// What a camera sees at one visual sample and what it delivers of it through its faults.
struct Exposure
{
  double time = 0.0;  ///< the run's time of the exposure [s]
  CameraPose camera;  ///< the camera's pose at the exposure
  /// What the camera delivers at this sample: this exposure, an earlier one (delayed or
  /// repeated), or nothing (dropped, or held back by a delay).
  std::optional<VisualSample> delivered;
};

/// The simulation as a robot and its camera run it for a pipeline, ROS-free, for the ScaraSim
/// nodelet and the headless rig alike: the ScaraSimulator, the camera faults between its
/// renderer and the pipeline (an occlusion hides the square from the exposure, the rest decide
/// what is delivered), the clock of successive runs and the pacing at a real-time factor.
///
/// The simulator's own time restarts at zero at every reset; the clock (integer nanoseconds,
/// what ROS stamps with) does not: each reset starts the new run on the first whole second at
/// least one second after the last clock reading of the run before, so that a clock, TF and a
/// recorded bag only ever go forward and the runs are easy to tell apart. Not thread-safe.
class LiveSimulation
{
public:
  /// @throws as ScaraSimulator
  LiveSimulation(const Scenario& scenario, const std::string& urdf_path);

  ScaraSimulator& simulator() { return simulator_; }
  const ScaraSimulator& simulator() const { return simulator_; }
  CameraFaults& faults() { return faults_; }
  const CameraFaults& faults() const { return faults_; }

  /// One control period of the robot.
  struct Step
  {
    double time = 0.0;              ///< the run's time after the step [s]
    std::int64_t clock = 0;         ///< the clock then [ns]
    std::optional<Exposure> image;  ///< on a visual sample, the exposure
  };
  Step step();

  /// The control periods up to the next visual sample (the headless rig's step), and its exposure.
  Exposure stepToExposure();

  /// The camera at rest at `start`, the faults restarted (an occlusion counts from the new
  /// run's first image, nothing delayed survives) and the clock of the new run's time 0.
  /// @return that clock [ns], a whole second
  /// @throws std::invalid_argument as ScaraSimulator::reset, with nothing changed
  std::int64_t reset(const CameraPose& start);

  /// The clock [ns] at the run's time t [s]: the run's epoch plus t, rounded to the nanosecond as
  /// ROS adds a duration of t seconds to a time.
  std::int64_t clockAt(double t) const;
  /// The clock of the current run's time 0 [ns].
  std::int64_t epoch() const { return epoch_; }

  /// After `step`, holds the caller back so that the run's time advances `real_time_factor` times
  /// as fast as wall time (0: as fast as it can); restartPacing() after a pause. Touches only the
  /// pacing, so that the simulation thread can pace without the lock the rest is under.
  void pace(const Step& step, double real_time_factor) { pacer_.pace(step.time, real_time_factor); }
  void restartPacing() { pacer_.restart(); }

private:
  Exposure expose();

  ScaraSimulator simulator_;
  CameraFaults faults_;
  RealTimePacer pacer_;
  std::int64_t epoch_ = 0;       ///< [ns]
  std::int64_t last_clock_ = 0;  ///< the clock after the last step [ns]
};

}  // namespace sim
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SIM_LIVE_SIMULATION_H
