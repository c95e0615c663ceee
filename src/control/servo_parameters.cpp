// The servo's parameters and names: the phases and laws by name, and the parameters of a
// plant model, of the networks' plant and of a learning trial.
#include "fuzzy_visual_servo/control/servo_controller.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fuzzy_visual_servo
{
namespace control
{
ServoParameters withPlantModel(ServoParameters p, const Plant& model)
{
  p.sample_period = model.visual_period;
  p.command_delay_samples = model.command_delay_samples;
  p.lag_pole = model.lag_pole;
  return p;
}

ServoParameters withNetworksLearntOn(ServoParameters p, const Plant& learnt)
{
  p.network_latency_samples = networkCommandDelay(learnt);
  p.network_lag_pole = learnt.lag_pole;
  return p;
}

ServoParameters learningTrialParameters(ServoParameters p, const io::RuleTable& range,
                                        const learning::DesiredTrajectory& trajectory)
{
  p.law = ControlLaw::Paper;
  if (p.predictive_trials && p.command_delay_samples > kNetworkCommandDelaySamples)
  {
    p.law = ControlLaw::Predictive;
    p.network_latency_samples = kNetworkCommandDelaySamples;
    p.network_lag_pole = p.lag_pole;
  }
  p.predict_target_motion = false;
  p.f3_at_d = trajectory.f3_at_d;
  p.approach_step = std::min(p.max_translation, closingForDeltaF3(range, trajectory.f3_at_d, trajectory.delta_f3_at_d));
  return p;
}

const char* phaseName(ServoPhase phase)
{
  switch (phase)
  {
    case ServoPhase::Idle:
      return "IDLE";
    case ServoPhase::AToD:
      return "A_TO_D";
    case ServoPhase::DToT:
      return "D_TO_T";
    case ServoPhase::Arrived:
      return "ARRIVED";
    case ServoPhase::Lost:
      return "LOST";
  }
  return "UNKNOWN";
}

std::string toString(ControlLaw law)
{
  switch (law)
  {
    case ControlLaw::Paper:
      return "paper";
    case ControlLaw::Predictive:
      return "predictive";
  }
  throw std::invalid_argument("ControlLaw: unknown value " + std::to_string(static_cast<int>(law)));
}

ControlLaw parseControlLaw(const std::string& text)
{
  for (ControlLaw law : { ControlLaw::Paper, ControlLaw::Predictive })
    if (text == toString(law))
      return law;
  throw std::invalid_argument("law: \"" + text + "\" is neither paper nor predictive");
}

}  // namespace control
}  // namespace fuzzy_visual_servo
