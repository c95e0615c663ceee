#include "fuzzy_visual_servo/control/servo_session.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/learning/retraining.h"

namespace fuzzy_visual_servo
{
namespace control
{
void ServoTables::validate() const
{
  const std::string fmfnn_name = paths.fmfnn.empty() ? "the FMFNN set" : paths.fmfnn;
  const std::string library_name =
      paths.trajectory_library.empty() ? "the trajectory library" : paths.trajectory_library;
  learning::requireMatchingClasses(fmfnn.set, trajectories.library,
                                   fmfnn_name + " and " + library_name + " (the files do not belong together)");
  estimation::checkRangeTable(range, paths.range_table.empty() ? "the range table" : paths.range_table);
}

Plant recordedPlant(const ServoTables& tables)
{
  if (tables.trajectories.plant)
    return *tables.trajectories.plant;
  Plant paper;
  paper.visual_period = tables.trajectories.library.samplePeriod();
  return paper;
}

std::shared_ptr<const ServoTables> loadServoTables(const ServoTablePaths& paths)
{
  auto tables = std::make_shared<const ServoTables>(ServoTables{ learning::loadFmfnnSet(paths.fmfnn),
                                                                 learning::loadTrajectoryLibrary(paths.trajectory_library),
                                                                 io::loadRuleTable(paths.range_table), paths });
  tables->validate();
  return tables;
}

std::shared_ptr<const ServoTables> makeServoTables(learning::FmfnnSet networks, learning::TrajectoryLibrary library,
                                                   io::RuleTable range)
{
  auto tables = std::make_shared<const ServoTables>(
      ServoTables{ learning::FmfnnSetFile{ "fmfnn", io::Provenance(), std::move(networks) },
                   learning::TrajectoryLibraryFile{ "trajectories", io::Provenance(), std::move(library), std::nullopt },
                   std::move(range), ServoTablePaths() });
  tables->validate();
  return tables;
}

ServoSession::ServoSession(std::shared_ptr<const ServoTables> tables, const ServoParameters& parameters,
                           std::optional<learning::OnlineLearning::Options> learning, std::size_t trials_before)
  : tables_(std::move(tables))
  , parameters_(parameters)
  , controller_(tables_->fmfnn.set, tables_->range, parameters)
  , recorder_(tables_->trajectories.library, parameters.sample_period)
  , trial_(trials_before)
{
  if (learning)
    learning_.emplace(tables_->trajectories.library, tables_->fmfnn.set, *learning);
}

ServoParameters ServoSession::trialParameters() const
{
  // A learning trial of a given class runs as experiment train runs it: the paper's law, A->D at
  // the class's speed, D->T from its F3^D; any other servo with the parameters set.
  if (learning_ && learning_->trajectoryClass())
    return learningTrialParameters(parameters_, tables_->range,
                                   tables_->trajectories.library.trajectory(*learning_->trajectoryClass()));
  return parameters_;
}

const learning::OnlineLearning& ServoSession::requireLearning(const char* what) const
{
  if (!learning_)
    throw std::logic_error(std::string("ServoSession::") + what + ": the session does not learn");
  return *learning_;
}

std::string ServoSession::start()
{
  controller_.setParameters(trialParameters());
  recorder_.reset();
  last_time_.reset();
  ++trial_;
  if (learning_)
  {
    learning_->beginTrial();
    controller_.startTrial();
    return "learning trial " + std::to_string(trial_);
  }
  controller_.start();
  return "trial " + std::to_string(trial_);
}

std::string ServoSession::startEvaluation(learning::StepChange change)
{
  requireLearning("startEvaluation");
  controller_.setParameters(trialParameters());
  recorder_.reset();
  last_time_.reset();
  ++trial_;
  learning_->beginEvaluation(change);
  controller_.startTrial();
  return "evaluation trial " + std::to_string(trial_);
}

std::string ServoSession::stop()
{
  controller_.stop();
  recorder_.reset();
  if (learning_)
    learning_->abortTrial();  // an unfinished learning trial teaches nothing
  return "stopped in trial " + std::to_string(trial_);
}

SessionSample ServoSession::update(const features::QuadFeatures& features, const estimation::FuzzyEstimate& estimate,
                                   double time, double now)
{
  SessionSample out;
  out.trial = trial_;
  if (!std::isfinite(time))
    throw std::invalid_argument("ServoSession::update: the image time is not finite");
  if (last_time_)
  {
    const double samples = (time - *last_time_) / parameters_.sample_period;
    if (!(samples >= 0.5))
    {
      // A repeated frame (or one older than the last): no motion for it, as for no image.
      out.stale = true;
      out.command.status = controller_.status();
      return out;
    }
    // Beyond a minute without an image the robot model has run out anyway.
    out.missed_samples = static_cast<std::size_t>(std::lround(std::min(samples, 375.0))) - 1;
  }
  controller_.skipSamples(out.missed_samples);
  last_time_ = time;
  // The whole visual samples the image missed: a command computed within the sample its image
  // was taken in still starts on schedule, and one a sample late starts a sample late (1e-6
  // absorbs the rounding of K T / T).
  const double age = std::isfinite(now) ? std::floor((now - time) / parameters_.sample_period + 1e-6) : 0.0;
  const ServoStatus& observed = controller_.observe(
      features, estimate, static_cast<std::size_t>(std::clamp(age, 0.0, static_cast<double>(kMaxImageAgeSamples))));
  std::optional<learning::TrajectorySample> learnt;
  try
  {
    if (controller_.needsTrialStep())
    {
      // The trial's step for the area measured, with the class chosen by the delta F3 at D. A
      // trial that predicts a late plant's delay (learningTrialParameters()) learns on the areas
      // the networks' plant would have shown instead, those at the networks' horizon: error,
      // credit and step alike, so that it is the paper's trial on that plant.
      const bool predicted = controller_.parameters().law == ControlLaw::Predictive;
      learnt = learning_->step(predicted ? observed.f3_at_horizon : features.f3, observed.delta_f3);
      out.command = controller_.act(learnt->commanded_dx3);
    }
    else
    {
      out.command = controller_.act();
    }
  }
  catch (...)
  {
    controller_.discardObservation();  // no motion for this image; the next one is observed afresh
    throw;
  }
  const TrajectorySampleRecorder::Record record = recorder_.observe(out.command.status, time, trial_);
  out.trajectory_sample = learnt ? learnt : record.sample;
  if (out.trajectory_sample)
    out.trajectory_sample->trial = trial_;  // the session's count, as servo_state's
  out.f3_reference = learnt ? learnt->f3_reference : record.f3_reference;
  if (learnt && !learning_->inTrial())
  {
    // The trial's last sample ended it: a learnt network is the class's from now on.
    controller_.setNetworks(learning_->networks());
    controller_.stop();
    out.trial_ended = true;
  }
  return out;
}

void ServoSession::setParameters(const ServoParameters& p)
{
  ServoController probe = controller_;
  probe.setParameters(p);  // valid as the next start() will use it
  ServoParameters running = p;
  running.f3_at_d = controller_.parameters().f3_at_d;
  running.approach_step = controller_.parameters().approach_step;
  running.law = controller_.parameters().law;
  running.predict_target_motion = controller_.parameters().predict_target_motion;
  controller_.setParameters(running);
  parameters_ = p;
}

learning::FmfnnSetFile ServoSession::learnedTables(const std::string& date) const
{
  const learning::OnlineLearning& l = requireLearning("learnedTables");
  learning::FmfnnSetFile file = tables_->fmfnn;
  file.set = l.networks();
  file.provenance.tool = "fuzzy_visual_servo/ServoController online learning";
  file.provenance.parameters["initial_table"] = tables_->paths.fmfnn;
  file.provenance.parameters["learning_trials"] = std::to_string(l.completedTrials());
  learning::recordLearning(l.options().parameters, &file.provenance);
  file.provenance.date = date;
  return file;
}

}  // namespace control
}  // namespace fuzzy_visual_servo
