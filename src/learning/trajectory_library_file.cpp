#include "fuzzy_visual_servo/learning/trajectory_library_file.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "fuzzy_visual_servo/io/yaml_io.h"
#include "learning_file_support.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
DesiredTrajectory readTrajectory(const io::YamlField& entry)
{
  entry.allowOnlyKeys({ "delta_f3_at_d", "f3_at_d", "f3_at_t", "crossing_offset", "distance_to_target", "f3" });
  DesiredTrajectory trajectory;
  trajectory.delta_f3_at_d = entry.child("delta_f3_at_d").asDouble();
  trajectory.f3_at_d = entry.child("f3_at_d").asDouble();
  trajectory.f3_at_t = entry.child("f3_at_t").asDouble();
  // Optional: libraries made before one D was shared by all classes begin each at its own F3^D.
  if (entry.has("crossing_offset"))
    trajectory.crossing_offset = entry.child("crossing_offset").asDouble();
  if (entry.has("distance_to_target"))
    trajectory.distance_to_target = entry.child("distance_to_target").asDoubles();
  trajectory.f3 = entry.child("f3").asDoubles();
  if (const auto problem = trajectory.findProblem())
    file_support::failAt(entry, ".", *problem);
  return trajectory;
}

Plant readPlant(const io::YamlField& field, double sample_period)
{
  field.allowOnlyKeys({ "visual_period_s", "command_delay_samples", "lag_pole_per_s", "rotation_lag_pole_per_s",
                        "max_translation_m", "max_rotation_rad" });
  Plant p;
  p.visual_period = field.child("visual_period_s").asDouble();
  p.command_delay_samples = field.child("command_delay_samples").asInt();
  p.lag_pole = field.child("lag_pole_per_s").asDouble();
  p.rotation_lag_pole = field.child("rotation_lag_pole_per_s").asDouble();
  p.max_translation = field.child("max_translation_m").asDouble();
  p.max_rotation = field.child("max_rotation_rad").asDouble();
  // findPlantProblem() says "field: message": the error names the field in the file.
  const std::string problem = findPlantProblem(p);
  if (!problem.empty())
  {
    const std::size_t colon = problem.find(": ");
    field.child(problem.substr(0, colon)).fail(problem.substr(colon + 2));
  }
  if (p.visual_period != sample_period)
    field.child("visual_period_s").fail("is not the library's sample_period, " + std::to_string(sample_period) + " s");
  return p;
}

void emitPlant(YAML::Emitter& out, const Plant& p)
{
  out << YAML::BeginMap;
  out << YAML::Key << "visual_period_s" << YAML::Value;
  io::emitDouble(out, p.visual_period);
  out << YAML::Key << "command_delay_samples" << YAML::Value << p.command_delay_samples;
  out << YAML::Key << "lag_pole_per_s" << YAML::Value;
  io::emitDouble(out, p.lag_pole);
  out << YAML::Key << "rotation_lag_pole_per_s" << YAML::Value;
  io::emitDouble(out, p.rotation_lag_pole);
  out << YAML::Key << "max_translation_m" << YAML::Value;
  io::emitDouble(out, p.max_translation);
  out << YAML::Key << "max_rotation_rad" << YAML::Value;
  io::emitDouble(out, p.max_rotation);
  out << YAML::EndMap;
}

TrajectoryLibraryFile readLibrary(const io::YamlField& root)
{
  // The version decides what the other fields mean, so it is checked first.
  io::checkSchemaVersion(root, kTrajectoryLibrarySchemaVersion);
  root.allowOnlyKeys(
      { "schema_version", "name", "provenance", "sample_period", "plant", "trajectory_count", "trajectories" });
  std::string name = file_support::readName(root);
  io::Provenance provenance = io::readProvenance(root.child("provenance"));
  const io::YamlField period_field = root.child("sample_period");
  const double sample_period = period_field.asDouble();
  if (!(sample_period > 0.0))
    period_field.fail("a sampling period must be > 0 [s]");
  std::optional<Plant> plant;
  if (root.has("plant"))
    plant = readPlant(root.child("plant"), sample_period);

  const io::YamlField list = file_support::readCountedSequence(root, "trajectory_count", "trajectories");
  std::vector<DesiredTrajectory> trajectories;
  std::vector<double> keys;
  for (std::size_t i = 0; i < list.sequenceSize(); ++i)
  {
    trajectories.push_back(readTrajectory(list.element(i)));
    keys.push_back(trajectories.back().delta_f3_at_d);
  }
  if (const auto problem = findClassKeyProblem(keys))
    file_support::failAt(list, "", { problem->field + ".delta_f3_at_d", problem->message });
  return TrajectoryLibraryFile{ std::move(name), std::move(provenance),
                                TrajectoryLibrary(sample_period, std::move(trajectories)), plant };
}

}  // namespace

TrajectoryLibraryFile loadTrajectoryLibrary(const std::string& path)
{
  return readLibrary(io::YamlField::loadFile(path));
}

TrajectoryLibraryFile parseTrajectoryLibrary(const std::string& text, const std::string& source)
{
  return readLibrary(io::YamlField::parse(text, source));
}

std::string formatTrajectoryLibrary(const TrajectoryLibraryFile& file)
{
  file_support::requireIdentifier(file.name, "trajectory library");
  const TrajectoryLibrary& library = file.library;
  YAML::Emitter out;
  out << YAML::Comment("Desired feature trajectories F3^R(t) [px^2] from D to T, one per start position, "
                       "keyed by delta F3 at D [px^2/sample]");
  out << YAML::BeginMap;
  out << YAML::Key << "schema_version" << YAML::Value << kTrajectoryLibrarySchemaVersion;
  out << YAML::Key << "name" << YAML::Value << file.name;
  out << YAML::Key << "provenance" << YAML::Value;
  io::emitProvenance(out, file.provenance);
  out << YAML::Key << "sample_period" << YAML::Value;
  io::emitDouble(out, library.samplePeriod());
  if (file.plant)
  {
    const std::string problem = findPlantProblem(*file.plant);
    if (!problem.empty())
      throw std::invalid_argument("trajectory library: plant." + problem);
    if (file.plant->visual_period != library.samplePeriod())
      throw std::invalid_argument("trajectory library: plant.visual_period_s is not the sample_period");
    out << YAML::Key << "plant" << YAML::Value;
    emitPlant(out, *file.plant);
  }
  out << YAML::Key << "trajectory_count" << YAML::Value << library.size();
  out << YAML::Key << "trajectories" << YAML::Value << YAML::BeginSeq;
  for (const DesiredTrajectory& trajectory : library.trajectories())
  {
    out << YAML::BeginMap;
    out << YAML::Key << "delta_f3_at_d" << YAML::Value;
    io::emitDouble(out, trajectory.delta_f3_at_d);
    out << YAML::Key << "f3_at_d" << YAML::Value;
    io::emitDouble(out, trajectory.f3_at_d);
    out << YAML::Key << "f3_at_t" << YAML::Value;
    io::emitDouble(out, trajectory.f3_at_t);
    out << YAML::Key << "crossing_offset" << YAML::Value;
    io::emitDouble(out, trajectory.crossing_offset);
    if (!trajectory.distance_to_target.empty())
    {
      out << YAML::Key << "distance_to_target" << YAML::Value;
      io::emitDoubles(out, trajectory.distance_to_target);
    }
    // f3 is last, a flow sequence: a file cut inside this trajectory no longer parses or lacks it.
    out << YAML::Key << "f3" << YAML::Value;
    io::emitDoubles(out, trajectory.f3);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return io::emittedText(out);
}

void saveTrajectoryLibrary(const TrajectoryLibraryFile& file, const std::string& path)
{
  io::writeFileAtomically(path, formatTrajectoryLibrary(file));
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
