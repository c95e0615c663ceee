#include "fuzzy_visual_servo/experiments/training.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace fuzzy_visual_servo
{
namespace experiments
{
namespace
{
std::string describe(const Eigen::Vector3d& p)
{
  return describePose(p, 0.0);
}
}  // namespace

std::vector<LinearMoveRecording> recordLinearMoves(ExperimentRig& rig, const std::vector<Eigen::Vector3d>& starts,
                                                   const RecordingOptions& options)
{
  const Eigen::Vector3d target = rig.scenario().points.target;
  const double period = rig.scenario().timing.visual_period;
  std::vector<LinearMoveRecording> recordings;
  for (const Eigen::Vector3d& start : starts)
  {
    LinearMoveRecording r;
    r.start = start;
    rig.placeCamera(start, 0.0);
    r.move = rig.simulator().startLinearMove(target);
    std::size_t after_arrival = 0;
    while (after_arrival <= options.settle_samples)
    {
      if (r.f3.size() >= options.max_samples)
        throw std::runtime_error("linear move from " + describe(start) + " has not arrived at T after " +
                                 std::to_string(options.max_samples) + " visual samples");
      const Observation o = rig.observe();
      if (!o.features.valid)
        throw std::runtime_error("linear move from " + describe(start) + ": the square is not detected at t = " +
                                 std::to_string(o.sample.time) + " s (" + o.features.reason + ")");
      r.time.push_back(o.sample.time);
      r.f3.push_back(o.features.f3);
      r.camera.push_back(o.sample.camera.position);
      r.distance_to_target.push_back((o.sample.camera.position - target).norm());
      if (rig.simulator().linearMove()->done)
        ++after_arrival;
    }
    r.move = *rig.simulator().linearMove();
    recordings.push_back(std::move(r));
  }
  std::vector<learning::LinearMoveSeries> series;
  for (const LinearMoveRecording& r : recordings)
    series.push_back({ "linear move from " + describe(r.start), r.time, r.f3, r.distance_to_target,
                       r.move.deceleration_start_time });
  const std::vector<learning::CutLinearMove> cut = learning::cutDesiredTrajectories(series, period);
  for (std::size_t i = 0; i < recordings.size(); ++i)
  {
    recordings[i].trajectory = cut[i].trajectory;
    recordings[i].index_of_d = cut[i].index_of_d;
    recordings[i].speed_at_d = cut[i].speed_at_d;
  }
  return recordings;
}

std::vector<LinearMoveRecording> sortByDeltaF3(std::vector<LinearMoveRecording> recordings)
{
  std::stable_sort(recordings.begin(), recordings.end(), [](const LinearMoveRecording& a, const LinearMoveRecording& b) {
    return a.trajectory.delta_f3_at_d < b.trajectory.delta_f3_at_d;
  });
  for (std::size_t i = 1; i < recordings.size(); ++i)
    if (recordings[i].trajectory.delta_f3_at_d == recordings[i - 1].trajectory.delta_f3_at_d)
      throw std::invalid_argument("the moves from " + describe(recordings[i - 1].start) + " and " +
                                  describe(recordings[i].start) + " reach D with the same delta_F3 (" +
                                  std::to_string(recordings[i].trajectory.delta_f3_at_d) +
                                  " px^2/sample): their desired trajectories cannot be told apart");
  return recordings;
}

learning::TrajectoryLibrary makeLibrary(const std::vector<LinearMoveRecording>& sorted, double sample_period)
{
  std::vector<learning::DesiredTrajectory> trajectories;
  for (const LinearMoveRecording& r : sorted)
    trajectories.push_back(r.trajectory);
  return learning::TrajectoryLibrary(sample_period, std::move(trajectories));
}

std::size_t trialsToConverge(const std::vector<double>& final_errors, double tolerance)
{
  std::size_t first = final_errors.size();
  while (first > 0 && final_errors[first - 1] < tolerance)
    --first;
  return first == final_errors.size() ? 0 : first + 1;
}

namespace
{
/// The servo parameters of a learning trial of class c: the paper's law (nothing predicted),
/// A->D at the class's speed at D.
control::ServoParameters trialParameters(const ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                                         std::size_t c)
{
  const learning::DesiredTrajectory& trajectory = library.trajectory(c);
  return control::learningTrialParameters(rig.servoParameters(trajectory.f3_at_d), rig.tables().range, trajectory);
}

/// A runner whose every begin() is a learning trial of class c over `networks` (the session
/// gives it the trial's parameters), with `hold_samples` after F3^R.
ServoRunner learningRunner(ExperimentRig& rig, const learning::TrajectoryLibrary& library, learning::FmfnnSet networks,
                           std::size_t c, const learning::LearningParameters& parameters, std::size_t hold_samples)
{
  learning::OnlineLearning::Options o;
  o.trajectory_class = static_cast<int>(c);
  o.parameters = parameters;
  o.hold_samples = hold_samples;
  return ServoRunner(rig, control::makeServoTables(std::move(networks), library, rig.tables().range),
                     rig.servoParameters(library.trajectory(c).f3_at_d), o);
}

/// Runs a trial begun on `runner` until it ends (ServoSample::trial_ended), appending every image
/// to `samples`. Returns the errors of its D->T records against F3^R(t).
TrialErrors runTrial(ServoRunner& runner, const Eigen::Vector3d& start, const learning::DesiredTrajectory& trajectory,
                     std::size_t max_samples, const std::string& what, std::vector<ServoSample>* samples)
{
  double squared = 0.0;
  double last_f3 = 0.0;
  std::size_t n = 0;
  for (bool ended = false; !ended;)
  {
    if (samples->size() >= max_samples)
      throw std::runtime_error(what + " from " + describe(start) + ": D->T not completed after " +
                               std::to_string(samples->size()) + " visual samples (F3 never reached F3^D " +
                               std::to_string(trajectory.f3_at_d) + " px^2, or the square was lost)");
    ServoSample s = runner.step();
    if (s.trajectory_sample)
    {
      squared += std::pow(s.trajectory_sample->f3_reference - s.trajectory_sample->f3, 2);
      last_f3 = s.trajectory_sample->f3;
      ++n;
    }
    ended = s.trial_ended;
    samples->push_back(std::move(s));
  }
  return { std::sqrt(squared / static_cast<double>(n)), std::abs(last_f3 - trajectory.f3_at_t) };
}
}  // namespace

double classApproachStep(const ExperimentRig& rig, const learning::TrajectoryLibrary& library, std::size_t c)
{
  return trialParameters(rig, library, c).approach_step;
}

std::vector<Eigen::Vector3d> trainingStarts(ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                                            const Eigen::Vector3d& path_start, const StartSearchOptions& options)
{
  const Eigen::Vector3d target = rig.scenario().points.target;
  const Eigen::Vector3d back = (path_start - target).normalized();  // from T back along the L path
  std::vector<Eigen::Vector3d> starts;
  for (std::size_t c = 0; c < library.size(); ++c)
  {
    const learning::DesiredTrajectory& trajectory = library.trajectory(c);
    if (trajectory.distance_to_target.empty())
      throw std::invalid_argument("trainingStarts: class " + std::to_string(c) +
                                  ": the desired trajectory has no distances to T, so where its D lies is unknown");
    const control::ServoParameters parameters = trialParameters(rig, library, c);
    // Where the class's move took its first image past F3^D; when that image was at F3^D itself
    // (crossing_offset 0, the move that defined D), a little past it, so that the servo's image
    // there is not left to the image noise to fall on either side of F3^D.
    const double d_at_d = std::min(trajectory.distance_to_target.front(),
                                   trajectory.distance_to_target.front() +
                                       trajectory.crossing_offset * parameters.approach_step - options.threshold_margin);
    // A servo with the trial's parameters: only its A->D phase is run.
    ServoRunner runner(rig, learning::initialFmfnnSet(library, learning::FmfnnLayout()), library, parameters);
    // Far enough back to reach D at a steady speed; then moved until the first image with
    // F3 >= F3^D is taken where the class's own move took it.
    double distance = d_at_d + static_cast<double>(options.run_up_samples) * parameters.approach_step;
    double best_error = std::numeric_limits<double>::infinity();
    double best = distance;
    // A trial that predicts a late plant's delay enters D where the area at the networks'
    // horizon crosses F3^D: the camera reaches that place `ahead` samples later (the D->T steps
    // start later still, so those samples are A->D's motion).
    const std::size_t ahead =
        parameters.law == control::ControlLaw::Predictive
            ? static_cast<std::size_t>(parameters.command_delay_samples - parameters.network_latency_samples)
            : 0;
    for (std::size_t i = 0; i < options.iterations; ++i)
    {
      runner.begin(target + distance * back, 0.0);
      std::optional<double> reached;
      std::optional<std::size_t> since_d;
      for (std::size_t k = 0; k < options.max_samples && !reached; ++k)
      {
        const ServoSample s = runner.step();
        if (s.status.phase == control::ServoPhase::DToT || since_d)
        {
          if (since_d.value_or(0) == ahead)
            reached = (s.camera.position - target).norm();
          since_d = since_d.value_or(0) + 1;
        }
      }
      if (!reached)
        throw std::runtime_error("trainingStarts: class " + std::to_string(c) + ": from " +
                                 describe(target + distance * back) + " the square never reached F3^D");
      const double error = *reached - d_at_d;
      if (std::abs(error) < best_error)
      {
        best_error = std::abs(error);
        best = distance;
      }
      if (best_error < options.tolerance)
        break;
      distance -= error;
    }
    starts.push_back(target + best * back);
  }
  return starts;
}

std::vector<double> areaResponseToCommand(ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                                          std::size_t c, const Eigen::Vector3d& start, const learning::Fmfnn& network,
                                          std::size_t at, double change, std::size_t samples)
{
  if (!(change != 0.0) || !std::isfinite(change))
    throw std::invalid_argument("areaResponseToCommand: change: must be a finite step other than 0 [m]");
  const std::size_t length = at + samples;
  // Evaluation runs of `network` as class c's, at least `length` D->T samples long.
  ServoRunner runner = learningRunner(rig, library,
                                      learning::FmfnnSet(library.deltaF3Keys(), std::vector<learning::Fmfnn>(library.size(), network)),
                                      c, learning::LearningParameters(), length);
  const auto areas = [&](double extra) {
    runner.beginEvaluation(start, 0.0, { at, extra });
    std::vector<ServoSample> series;
    std::vector<double> f3;
    for (std::size_t k = 0; f3.size() < length; ++k)
    {
      if (k >= 100 + 2 * length)
        throw std::runtime_error("areaResponseToCommand from " + describe(start) + ": D->T not reached");
      const ServoSample s = runner.step();
      if (s.trajectory_sample)
        f3.push_back(s.trajectory_sample->f3);
    }
    return f3;
  };
  const std::vector<double> nominal = areas(0.0), changed = areas(change);
  std::vector<double> response;
  for (std::size_t k = at; k < length; ++k)
    response.push_back((changed[k] - nominal[k]) / change);
  return response;
}

namespace
{
/// The trials of class c over `networks`, each followed by its evaluation run; appends to
/// `training` as they go, so that a run that fails (std::runtime_error) leaves what came before
/// it. Returns the networks with what the trials taught.
learning::FmfnnSet trainClass(ExperimentRig& rig, const learning::TrajectoryLibrary& library, std::size_t c,
                              const Eigen::Vector3d& start, const TrainingOptions& options,
                              const learning::FmfnnSet& networks,
                              const std::function<void(const TrialResult&)>& progress, ClassTraining* training)
{
  const learning::DesiredTrajectory& trajectory = library.trajectory(c);
  ServoRunner runner = learningRunner(rig, library, networks, c, options.learning, options.hold_samples);
  const learning::OnlineLearning& learning = *runner.session().learning();
  const std::size_t max_samples = options.max_a_to_d_samples + 2 * learning.trialLength(c);
  const auto evaluate = [&](const std::string& what) {
    std::vector<ServoSample> ignored;
    runner.beginEvaluation(start, 0.0);
    return runTrial(runner, start, trajectory, max_samples, what, &ignored);
  };
  try
  {
    if (options.evaluate)
      training->initial_evaluation = evaluate("class " + std::to_string(c) + " initial");
    for (std::size_t trial = 1; trial <= options.trials; ++trial)
    {
      const std::string what = "class " + std::to_string(c) + " trial " + std::to_string(trial);
      TrialResult t;
      t.trajectory_class = c;
      t.trial = trial;
      runner.begin(start, 0.0);
      const TrialErrors errors = runTrial(runner, start, trajectory, max_samples, what, &t.samples);
      t.rms_f3_error = errors.rms_f3_error;
      t.final_f3_error = errors.final_f3_error;
      if (options.evaluate)
        t.evaluation = evaluate(what + " evaluation");
      if (progress)
        progress(t);
      training->trials.push_back(std::move(t));
    }
  }
  catch (const std::runtime_error& e)
  {
    if (options.throw_on_failed_run)
      throw;
    training->failure = e.what();
  }
  return learning.networks();
}
}  // namespace

TrainingResult trainNetworks(ExperimentRig& rig, const learning::TrajectoryLibrary& library,
                             const std::vector<Eigen::Vector3d>& starts, const TrainingOptions& options,
                             const std::function<void(const TrialResult&)>& progress)
{
  if (starts.size() != library.size())
    throw std::invalid_argument("trainNetworks: " + std::to_string(starts.size()) + " starts for " +
                                std::to_string(library.size()) + " trajectory classes");
  if (options.trials == 0)
    throw std::invalid_argument("trainNetworks: trials: must be at least 1");
  options.learning.validate();
  TrainingResult result{ learning::initialFmfnnSet(library, options.layout, options.slope), {}, 0, std::nullopt };
  bool all_converged = true;
  for (std::size_t c = 0; c < library.size(); ++c)
  {
    ClassTraining training;
    result.networks = trainClass(rig, library, c, starts[c], options, result.networks, progress, &training);
    std::vector<double> convergence_errors;
    for (const TrialResult& t : training.trials)
      convergence_errors.push_back(t.evaluation ? t.evaluation->rms_f3_error : t.final_f3_error);
    if (!training.failure.empty())
      convergence_errors.push_back(std::numeric_limits<double>::infinity());
    training.trials_to_converge =
        trialsToConverge(convergence_errors, options.convergence_fraction * library.trajectory(c).f3_at_t);
    all_converged = all_converged && training.trials_to_converge > 0;
    result.trials_to_converge = std::max(result.trials_to_converge, training.trials_to_converge);
    result.classes.push_back(std::move(training));
  }
  if (!all_converged)
    result.trials_to_converge = 0;
  return result;
}

std::vector<learning::IdentificationRun> recordIdentificationMoves(ExperimentRig& rig, std::size_t samples,
                                                                   unsigned seed)
{
  const sim::Scenario& scenario = rig.scenario();
  std::mt19937 random(seed);
  const double per_sample = scenario.timing.visual_period;
  std::vector<learning::IdentificationRun> runs;
  for (std::size_t start : { 0, 2 })
  {
    rig.placeCamera(scenario.points.learning_starts.at(start), 0.0);
    learning::IdentificationRun run;
    for (std::size_t k = 0; k < samples; ++k)
    {
      const Observation o = rig.observe();
      learning::IdentificationSample s;
      s.distance = o.delivered && o.estimate.valid ? o.estimate.z : std::numeric_limits<double>::quiet_NaN();
      CameraIncrement c;
      c.translation.z() = per_sample * (0.00625 + ((random() & 1u) ? 0.025 : -0.025));
      rig.simulator().command(c);
      s.command = c.translation.z();
      run.push_back(s);
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
