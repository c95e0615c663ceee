#include "fuzzy_visual_servo/experiments/training.h"

#include <algorithm>
#include <cmath>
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
    // D: where the reference starts to decelerate; the image nearest that instant.
    const double t_d = r.move.deceleration_start_time;
    std::size_t d = 0;
    for (std::size_t k = 1; k < r.time.size(); ++k)
      if (std::abs(r.time[k] - t_d) <= std::abs(r.time[d] - t_d))
        d = k;
    if (d == 0)
      throw std::runtime_error("linear move from " + describe(start) +
                               ": D is at the first image, so delta_F3 at D is not measured (start farther from T)");
    r.index_of_d = d;
    r.speed_at_d = (r.distance_to_target[d - 1] - r.distance_to_target[d]) / period;
    r.trajectory = learning::DesiredTrajectory::fromLinearMove(r.f3, r.distance_to_target, d);
    recordings.push_back(std::move(r));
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

std::size_t fullSpeedClass(const learning::TrajectoryLibrary& library)
{
  if (library.size() == 0)
    throw std::invalid_argument("fullSpeedClass: empty trajectory library");
  std::size_t best = 0;
  for (std::size_t i = 1; i < library.size(); ++i)
    if (library.trajectory(i).approachStepAtD() > library.trajectory(best).approachStepAtD())
      best = i;
  return best;
}

std::size_t trialsToConverge(const std::vector<double>& final_errors, double tolerance)
{
  std::size_t first = final_errors.size();
  while (first > 0 && final_errors[first - 1] < tolerance)
    --first;
  return first == final_errors.size() ? 0 : first + 1;
}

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
  TrainingResult result{ learning::initialFmfnnSet(library, options.layout, options.slope), {}, 0 };
  bool all_converged = true;
  for (std::size_t c = 0; c < library.size(); ++c)
  {
    const learning::DesiredTrajectory& trajectory = library.trajectory(c);
    learning::OnlineLearning::Options learning_options;
    learning_options.trajectory_class = static_cast<int>(c);
    learning_options.parameters = options.learning;
    learning_options.hold_samples = options.hold_samples;
    learning::OnlineLearning learning(library, result.networks, learning_options);
    ServoRunner runner(rig, learning::FmfnnSet({ library.deltaF3Keys()[c] }, { result.networks.network(c) }),
                       rig.servoParameters(*learning.f3AtD()));
    const std::size_t length = learning.trialLength(c);
    ClassTraining training;
    std::vector<double> final_errors;
    for (std::size_t trial = 1; trial <= options.trials; ++trial)
    {
      runner.begin(starts[c], 0.0);
      learning.beginTrial();
      TrialResult t;
      t.trajectory_class = c;
      t.trial = trial;
      double squared = 0.0;
      double last_f3 = 0.0;
      while (learning.inTrial())
      {
        if (t.samples.size() >= options.max_a_to_d_samples + 2 * length)
          throw std::runtime_error("class " + std::to_string(c) + " trial " + std::to_string(trial) + " from " +
                                   describe(starts[c]) + ": D->T not completed after " +
                                   std::to_string(t.samples.size()) + " visual samples (F3 never reached F3^D " +
                                   std::to_string(trajectory.f3_at_d) + " px^2, or the square was lost)");
        std::optional<double> reference;
        std::optional<learning::TrajectorySample> learning_sample;
        ServoSample s = runner.step([&](double f3) {
          const learning::TrajectorySample record = learning.step(f3, runner.controller().status().delta_f3);
          reference = record.f3_reference;
          learning_sample = record;
          squared += std::pow(record.f3_reference - record.f3, 2);
          last_f3 = record.f3;
          // delta_X3 of §3: the controller moves it toward the square along the line of sight.
          return record.commanded_dx3;
        });
        s.f3_reference = reference;
        s.learning_sample = learning_sample;
        t.samples.push_back(std::move(s));
      }
      t.rms_f3_error = std::sqrt(squared / static_cast<double>(length));
      t.final_f3_error = std::abs(last_f3 - trajectory.f3_at_t);
      final_errors.push_back(t.final_f3_error);
      if (progress)
        progress(t);
      training.trials.push_back(std::move(t));
    }
    training.trials_to_converge = trialsToConverge(final_errors, options.convergence_fraction * trajectory.f3_at_t);
    all_converged = all_converged && training.trials_to_converge > 0;
    result.trials_to_converge = std::max(result.trials_to_converge, training.trials_to_converge);
    result.networks = learning.networks();
    result.classes.push_back(std::move(training));
  }
  if (!all_converged)
    result.trials_to_converge = 0;
  return result;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
