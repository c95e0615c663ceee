#include "fuzzy_visual_servo/experiments/ablation.h"

#include <cmath>
#include <stdexcept>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "report_support.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
namespace
{
using report_support::kMillimetre;
const std::string kConstantPrefix = "constant:";
}  // namespace

std::string NetworkChoice::name() const
{
  switch (kind)
  {
    case Kind::Learned:
      return "learned";
    case Kind::Initial:
      return "initial";
    case Kind::Constant:
    {
      std::string mm = io::formatDouble(constant_step * kMillimetre);
      if (mm.size() > 2 && mm.compare(mm.size() - 2, 2, ".0") == 0)
        mm.resize(mm.size() - 2);
      return kConstantPrefix + mm;
    }
  }
  return "unknown";
}

NetworkChoice NetworkChoice::parse(const std::string& text)
{
  NetworkChoice c;
  if (text == "learned")
    return c;
  if (text == "initial")
  {
    c.kind = Kind::Initial;
    return c;
  }
  if (text.compare(0, kConstantPrefix.size(), kConstantPrefix) == 0)
  {
    const std::string number = text.substr(kConstantPrefix.size());
    char* end = nullptr;
    const double mm = std::strtod(number.c_str(), &end);
    if (!number.empty() && *end == '\0' && std::isfinite(mm))
    {
      c.kind = Kind::Constant;
      c.constant_step = mm / kMillimetre;
      return c;
    }
  }
  throw std::invalid_argument("network: \"" + text + "\" is none of learned, initial, constant:MM (MM in millimetres)");
}

learning::FmfnnSet chooseNetworks(const NetworkChoice& choice, const learning::FmfnnSetFile& learned,
                                  const learning::TrajectoryLibrary& library)
{
  learning::requireMatchingClasses(learned.set, library, "the networks and the trajectory library");
  switch (choice.kind)
  {
    case NetworkChoice::Kind::Learned:
      return learned.set;
    case NetworkChoice::Kind::Initial:
      return learning::initialFmfnnSet(library, learning::recordedLayout(learned.provenance, learning::FmfnnLayout(), learned.name),
                                       learning::recordedSlope(learned.provenance, 1.0, learned.name));
    case NetworkChoice::Kind::Constant:
      return learning::constantFmfnnSet(learned.set, choice.constant_step);
  }
  throw std::invalid_argument("chooseNetworks: unknown choice");
}

std::vector<AblationRun> runAblation(ExperimentRig& rig, const std::vector<control::ServoParameters>& laws,
                                     const std::vector<NetworkChoice>& networks,
                                     const std::vector<sim::CameraPose>& starts,
                                     const learning::FmfnnSetFile& learned, const learning::TrajectoryLibrary& library,
                                     const ServoRunOptions& options)
{
  ServoRunOptions run_options = options;
  run_options.library = &library;
  std::vector<AblationRun> rows;
  for (const control::ServoParameters& law : laws)
    for (const NetworkChoice& choice : networks)
    {
      ServoRunner runner(rig, chooseNetworks(choice, learned, library), library, law);
      for (const sim::CameraPose& start : starts)
        rows.push_back({ law.law, choice, runServo(runner, start, run_options) });
    }
  return rows;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
