#include "fuzzy_visual_servo/experiments/servo_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "fuzzy_visual_servo/control/settled_arrival.h"

namespace fuzzy_visual_servo
{
namespace experiments
{
ServoRunner::ServoRunner(ExperimentRig& rig, std::shared_ptr<const control::ServoTables> tables,
                         const control::ServoParameters& parameters,
                         std::optional<learning::OnlineLearning::Options> learning)
  : rig_(rig), session_(std::move(tables), parameters, std::move(learning))
{
}

ServoRunner::ServoRunner(ExperimentRig& rig, learning::FmfnnSet networks, learning::TrajectoryLibrary library,
                         const control::ServoParameters& parameters)
  : ServoRunner(rig, control::makeServoTables(std::move(networks), std::move(library), rig.tables().range), parameters)
{
}

void ServoRunner::begin(const Eigen::Vector3d& position, double yaw,
                        const std::function<void(sim::ScaraSimulator&)>& arrange_scene)
{
  begin(sim::CameraPose::heading(position, yaw), arrange_scene);
}

void ServoRunner::begin(const sim::CameraPose& start, const std::function<void(sim::ScaraSimulator&)>& arrange_scene)
{
  rig_.placeCamera(start, arrange_scene);
  session_.start();
  begun_ = true;
  index_ = 0;
}

void ServoRunner::beginEvaluation(const Eigen::Vector3d& position, double yaw, learning::StepChange change)
{
  rig_.placeCamera(position, yaw);
  session_.startEvaluation(change);
  begun_ = true;
  index_ = 0;
}

ServoSample ServoRunner::step()
{
  if (!begun_)
    throw std::logic_error("ServoRunner: begin() was not called");
  const Observation o = rig_.observe();
  ServoSample s;
  s.index = ++index_;
  // Ground truth now, which is the exposure's unless the image is a delayed or repeated one.
  s.time = rig_.simulator().time();
  s.camera = rig_.simulator().cameraPose();
  s.image_time = o.sample.time;
  control::SessionSample out;
  if (o.delivered)
  {
    const auto start = std::chrono::steady_clock::now();
    // The image reaches the servo its delivery delay after its exposure (a delay or jitter
    // fault), within this sample or at its start.
    out = session_.update(o.features, o.estimate, o.sample.time, o.sample.time + o.sample.delivery_delay);
    s.compute_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  }
  else
  {
    // No image, no command: the robot runs out what it was commanded (as ScaraSim without a
    // camera_motion answering an image).
    s.delivered = false;
    out.command.status = session_.controller().status();
    out.trial = session_.trial();
  }
  if (out.command.status.phase == control::ServoPhase::DToT)
    rig_.faults().markD();
  s.features_valid = o.features.valid;
  s.status = out.command.status;
  s.features = o.features;
  s.estimate = o.estimate;
  s.camera_optical = rig_.simulator().cameraOpticalPose();
  s.object_pose = rig_.simulator().objectPose();
  s.object_centre = s.object_pose.translation();
  s.desired = rig_.desiredCameraPose();
  s.command = out.command.increment;
  if (out.f3_reference > 0.0)
    s.f3_reference = out.f3_reference;
  s.trajectory_sample = out.trajectory_sample;
  s.trial = out.trial;
  s.trial_ended = out.trial_ended;
  if (o.delivered)
    rig_.simulator().command(s.command);
  return s;
}

double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double length_squared = ab.squaredNorm();
  if (length_squared == 0.0)
    return (p - a).norm();
  const double s = std::clamp((p - a).dot(ab) / length_squared, 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

namespace
{
/// Mean and largest distance of the samples [from, to) from the segment d-t.
std::pair<double, double> pathError(std::vector<ServoSample>::const_iterator from,
                                    std::vector<ServoSample>::const_iterator to, const Eigen::Vector3d& d,
                                    const Eigen::Vector3d& t)
{
  double sum = 0.0, largest = 0.0;
  for (auto it = from; it != to; ++it)
  {
    const double e = distanceToSegment(it->camera.position, d, t);
    sum += e;
    largest = std::max(largest, e);
  }
  return { to > from ? sum / static_cast<double>(to - from) : 0.0, largest };
}
}  // namespace

double blendedReference(const learning::TrajectoryLibrary& library, const learning::ClassBracket& b, double tau)
{
  const double lower = library.trajectory(b.lower).referenceSinceCrossing(tau);
  if (b.upper_weight == 0.0)
    return lower;
  return (1.0 - b.upper_weight) * lower + b.upper_weight * library.trajectory(b.upper).referenceSinceCrossing(tau);
}

namespace
{
/// RMS of the network input area against the blended F3^R over D->T samples [first, end), in %
/// of F3^T, aligned on the crossing of F3^D (interpolated between the two samples around it).
/// How long the blended F3^R lasts after the crossing of F3^D [visual samples].
double referenceDuration(const learning::TrajectoryLibrary& library, const learning::ClassBracket& b)
{
  double duration = 0.0;
  for (std::size_t c : { b.lower, b.upper })
  {
    const learning::DesiredTrajectory& t = library.trajectory(c);
    duration = std::max(duration, t.crossing_offset + static_cast<double>(t.size() - 1));
  }
  return duration;
}

std::pair<double, std::size_t> referenceError(const std::vector<ServoSample>& samples,
                                              std::vector<ServoSample>::const_iterator first,
                                              const learning::TrajectoryLibrary& library,
                                              const learning::ClassBracket& b)
{
  const auto end = samples.end();
  const double f3_at_d = library.trajectory(b.lower).f3_at_d;
  const double f3_at_t = (1.0 - b.upper_weight) * library.trajectory(b.lower).f3_at_t +
                         b.upper_weight * library.trajectory(b.upper).f3_at_t;
  const auto crossed = std::find_if(first, end, [&](const ServoSample& s) { return s.status.f3_equivalent >= f3_at_d; });
  if (crossed == end)
    return { std::numeric_limits<double>::quiet_NaN(), 0 };
  double crossing = static_cast<double>(crossed - samples.begin());
  const double after = crossed->status.f3_equivalent;
  if (crossed != samples.begin() && std::prev(crossed)->status.f3_equivalent < f3_at_d)
  {
    const double before = std::prev(crossed)->status.f3_equivalent;
    crossing -= (after - f3_at_d) / (after - before);
  }
  else
  {
    // The servo began beyond F3^D: it is compared from where F3^R reached its first area.
    double lo = 0.0, hi = referenceDuration(library, b);
    if (blendedReference(library, b, hi) <= after)
      lo = hi;
    for (int i = 0; i < 50 && hi - lo > 1e-9; ++i)
    {
      const double mid = 0.5 * (lo + hi);
      (blendedReference(library, b, mid) < after ? lo : hi) = mid;
    }
    crossing -= lo;
  }
  const double duration = referenceDuration(library, b);
  double squared = 0.0;
  std::size_t n = 0;
  for (auto it = crossed; it != end; ++it, ++n)
  {
    const double tau = static_cast<double>(it - samples.begin()) - crossing;
    if (tau > duration + 1e-9)  // the last sample of F3^R, against rounding of the crossing
      break;
    squared += std::pow(it->status.f3_equivalent - blendedReference(library, b, tau), 2);
  }
  return { 100.0 * std::sqrt(squared / static_cast<double>(n)) / f3_at_t, n };
}
}  // namespace

ServoMetrics servoMetrics(const std::vector<ServoSample>& samples, const Eigen::Vector3d& a,
                          std::size_t command_delay_samples, const learning::TrajectoryLibrary* library)
{
  if (samples.empty())
    throw std::invalid_argument("servoMetrics: no samples");
  const auto first_dt = std::find_if(samples.begin(), samples.end(), [](const ServoSample& s) {
    return s.status.phase == control::ServoPhase::DToT;
  });
  if (first_dt == samples.end())
    throw std::invalid_argument("servoMetrics: the servo never reached D->T (F3 stayed below F3^D)");
  const auto d = first_dt + std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(command_delay_samples),
                                                     samples.end() - 1 - first_dt);
  // Arrived: the run ends in ARRIVED; from the first sample of that last stretch (an arrival
  // the images took back does not count).
  const auto arrived_at_end = [](const ServoSample& s) { return s.status.phase == control::ServoPhase::Arrived; };
  const auto last_other = std::find_if_not(samples.rbegin(), samples.rend(), arrived_at_end);
  const auto arrival = samples.back().status.phase != control::ServoPhase::Arrived ? samples.end()
                                                                                   : last_other.base();

  ServoMetrics m;
  m.a = a;
  m.d = d->camera.position;
  m.d_switch = first_dt->camera.position;
  m.t = samples.back().desired.position;
  m.samples_a_to_d = static_cast<std::size_t>(first_dt - samples.begin());
  m.arrived = arrival != samples.end();
  m.samples_to_arrive = m.arrived ? arrival->index : 0;
  m.final_error = samples.back().positionError();
  m.final_yaw_error = std::abs(std::remainder(samples.back().camera.yaw - samples.back().desired.yaw, 2.0 * M_PI));
  m.final_pitch_error = std::abs(samples.back().camera.pitch - samples.back().desired.pitch);
  m.final_roll_error = std::abs(std::remainder(samples.back().camera.roll - samples.back().desired.roll, 2.0 * M_PI));

  double length = 0.0;
  Eigen::Vector3d previous = a;
  for (auto it = samples.begin(); it != d + 1; ++it)
  {
    length += (it->camera.position - previous).norm();
    previous = it->camera.position;
  }
  const double straight = (m.d - a).norm();
  m.ad_path_ratio = straight > 0.0 ? length / straight : 1.0;

  const auto dt_end = m.arrived ? std::max(arrival + 1, d + 1) : samples.end();
  std::tie(m.dt_path_error_mean, m.dt_path_error_max) = pathError(d, dt_end, m.d, m.t);
  std::tie(m.dt_path_error_mean_from_switch, m.dt_path_error_max_from_switch) =
      pathError(first_dt, dt_end, m.d_switch, m.t);

  const Eigen::Vector3d along = (m.t - m.d).normalized();
  for (auto it = d; it != dt_end; ++it)
    m.overshoot = std::max(m.overshoot, (it->camera.position - m.t).dot(along));
  // The bracket the library's keys give for the delta F3 identified at D (the networks have the
  // same keys); a status from a message (ServoState) carries delta F3 but not the bracket.
  m.eq12 = library ? library->bracket(first_dt->status.delta_f3) : first_dt->status.bracket;
  for (auto it = first_dt; it != dt_end; ++it)
    m.cap_bound_samples += it->status.limited ? 1 : 0;
  if (library)
    std::tie(m.f3_rms_error_pct, m.f3_reference_samples) = referenceError(samples, first_dt, *library, m.eq12);
  for (const ServoSample& s : samples)
  {
    m.largest_translation_command = std::max(m.largest_translation_command, s.command.translation.cwiseAbs().maxCoeff());
    m.largest_rotation_command = std::max(m.largest_rotation_command, s.command.rotation.cwiseAbs().maxCoeff());
    m.samples_without_image += s.delivered ? 0 : 1;
    m.lost_samples += s.status.phase == control::ServoPhase::Lost ? 1 : 0;
  }
  m.final_phase = samples.back().status.phase;
  return m;
}

namespace
{
/// Whether the desired trajectory of a servo that has reached D->T has ended by its last image
/// (referenceError() has all it compares).
bool referenceEnded(const std::vector<ServoSample>& samples, const learning::TrajectoryLibrary& library)
{
  const auto first_dt = std::find_if(samples.begin(), samples.end(), [](const ServoSample& s) {
    return s.status.phase == control::ServoPhase::DToT;
  });
  if (first_dt == samples.end())
    return true;
  const learning::ClassBracket b = library.bracket(first_dt->status.delta_f3);
  const double f3_at_d = library.trajectory(b.lower).f3_at_d;
  const auto crossed =
      std::find_if(first_dt, samples.end(), [&](const ServoSample& s) { return s.status.f3_equivalent >= f3_at_d; });
  return crossed != samples.end() &&
         static_cast<double>(samples.end() - crossed) > referenceDuration(library, b) + 1.0;
}
}  // namespace

ServoRun runServo(ServoRunner& runner, const Eigen::Vector3d& start, double yaw, const ServoRunOptions& options)
{
  return runServo(runner, sim::CameraPose::heading(start, yaw), options);
}

ServoRun runServo(ServoRunner& runner, const sim::CameraPose& start_pose, const ServoRunOptions& options)
{
  ServoRun run = recordServo(runner, start_pose, options);
  run.metrics = servoMetrics(run.samples, start_pose.position,
                             static_cast<std::size_t>(runner.rig().scenario().timing.command_delay_samples),
                             options.library);
  return run;
}

ServoRun recordServo(ServoRunner& runner, const sim::CameraPose& start_pose, const ServoRunOptions& options)
{
  const Eigen::Vector3d& start = start_pose.position;
  ServoRun run;
  run.start = start;
  run.start_yaw = start_pose.yaw;
  run.start_pitch = start_pose.pitch;
  run.start_roll = start_pose.roll;
  runner.begin(start_pose);
  control::SettledArrival settled(options.settle_samples);
  while (run.samples.size() < options.max_samples)
  {
    run.samples.push_back(runner.step());
    const ServoSample& s = run.samples.back();
    if (s.index == 1 && !s.features_valid && !runner.rig().faults().settings().any())
      throw std::invalid_argument("start " + describePose(start_pose) + ": the target is not detected in the first image");
    if (settled.add(s.status.phase == control::ServoPhase::Arrived) &&
        (!options.library || referenceEnded(run.samples, *options.library)))
      break;
  }
  run.faults = runner.rig().faults().counts();
  run.saturated_commands = runner.rig().simulator().commandStatistics().saturated;
  return run;
}

}  // namespace experiments
}  // namespace fuzzy_visual_servo
