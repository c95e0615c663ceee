// What the experiment tool's subcommands share: the rig, the learnt tables, the law and the
// networks from the options, and the checked parsing of the options they have in common.
#ifndef FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_COMMON_H
#define FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_COMMON_H

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/control/servo_session.h"
#include "fuzzy_visual_servo/experiments/ablation.h"
#include "fuzzy_visual_servo/experiments/experiment_rig.h"
#include "fuzzy_visual_servo/experiments/report.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "outputs.h"

namespace experiment_tool
{

struct Setup
{
  std::string scenario_file;
  std::unique_ptr<ex::ExperimentRig> rig;
};

/// The rig of --scenario, --urdf and the estimator's tables in --rules-dir (--full-frame: no
/// feature tracking).
Setup makeRig(const fvs::tools::Options& o);

/// The learnt networks with their trajectory library, and F3^D of its full-speed class, the
/// servo's switching threshold.
struct LearntTables
{
  std::string fmfnn_path, library_path;
  fvs::learning::FmfnnSetFile file;
  fvs::learning::TrajectoryLibraryFile library;
  double f3_at_d;
  fvs::Plant plant;  ///< the plant the tables were learnt on (control::recordedPlant())
};

LearntTables loadLearntTables(const fvs::tools::Options& o);

/// The scenario's servo parameters with a law file's: law_<name>.yaml in --laws-dir (default the
/// package's config/), the plant model of --plant-model.
fvs::control::ServoParameters lawParameters(const fvs::tools::Options& o, const ex::ExperimentRig& rig,
                                            const LearntTables& learnt, const std::string& name);

/// The package's default law, by name.
std::string defaultLaw();

/// --network, checked.
ex::NetworkChoice parseNetwork(const std::string& text);

/// Every --start, or the scenario's test starts A1..A4.
std::vector<fvs::sim::CameraPose> parseStarts(const fvs::tools::Options& o, const ex::ExperimentRig& rig);

/// --fault SPEC, when given: the camera faults from now on, and the noise and blur it sets.
void applyFaults(const fvs::tools::Options& o, ex::ExperimentRig& rig);

/// --bag, when given: the runs (each as the next trial) with the library they used.
void writeBag(const Outputs& out, const fvs::learning::TrajectoryLibraryFile& library, const std::string& library_path,
              const fvs::sim::Scenario& scenario, const std::vector<const std::vector<ex::ServoSample>*>& runs);

/// summary.json and a Markdown table into the output folder, the table also printed unless not `print`.
void writeSummaryAndTable(const Outputs& out, const std::string& summary, const std::string& table,
                          const std::string& table_file, bool print = true);

/// What servo and track run on: the rig, the learnt tables, the law and the networks chosen.
struct ServoSetup
{
  Setup setup;
  LearntTables learnt;
  std::string law;
  fvs::control::ServoParameters parameters;
  ex::NetworkChoice network;

  fvs::learning::FmfnnSet networks() const
  {
    return ex::chooseNetworks(network, learnt.file, learnt.library.library);
  }
  /// The run settings summary.json records.
  ex::RunSettings settings() const
  {
    return { { "scenario", setup.scenario_file }, { "fmfnn", learnt.fmfnn_path },
             { "trajectories", learnt.library_path }, { "law", law },
             { "network", network.name() } };
  }
};

ServoSetup makeServoSetup(const fvs::tools::Options& o);

/// The most learning trials one subcommand runs (--trials): a run stays bounded work.
constexpr std::size_t kMaxTrials = 1000;

/// --trials (default `fallback`), at most kMaxTrials.
std::size_t trialCount(const fvs::tools::Options& o, std::size_t fallback);

}  // namespace experiment_tool

#endif  // FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_COMMON_H
