// The experiment tool's subcommands (usage in main.cpp), and what `plants` reads of `train`
// and `benchmark`.
#ifndef FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_SUBCOMMANDS_H
#define FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_SUBCOMMANDS_H

#include "fuzzy_visual_servo/experiments/benchmark.h"
#include "fuzzy_visual_servo/learning/plant_identification.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "common.h"

namespace experiment_tool
{

/// What one `train` found and wrote (`plants` reads it).
struct TrainOutcome
{
  std::string fmfnn, trajectories;                 ///< the tables written
  fvs::learning::PlantIdentification identified;
  fvs::learning::LearningParameters learning;      ///< Eq. (11) as trained
  std::size_t trials_to_converge = 0;              ///< 0: a class has not converged
  double worst_final_rms_percent = 0.0;            ///< the classes' last frozen-run RMS, the worst [% of F3^T]
};

/// `train`: writes the tables; with `verbose`, every trial and class on stdout.
TrainOutcome trainTables(const fvs::tools::Options& o, bool verbose);

/// `benchmark`: writes its files and returns what it measured; with `verbose`, progress on
/// stderr and the table on stdout.
ex::BenchmarkResult benchmarkTables(const fvs::tools::Options& o, bool verbose);

// Each subcommand, with its options parsed: the tool's exit status.
int train(const fvs::tools::Options& o);
int learningRules(const fvs::tools::Options& o);
int servo(const fvs::tools::Options& o);
int ablation(const fvs::tools::Options& o);
int track(const fvs::tools::Options& o);
int compare(const fvs::tools::Options& o);
int benchmark(const fvs::tools::Options& o);
int plants(const fvs::tools::Options& o);

}  // namespace experiment_tool

#endif  // FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_SUBCOMMANDS_H
