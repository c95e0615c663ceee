#include "fuzzy_visual_servo/learning/fmfnn_file.h"

#include <cmath>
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
Fmfnn readNetwork(const io::YamlField& entry, double* delta_f3)
{
  entry.allowOnlyKeys({ "delta_f3", "slope", "centres", "weights" });
  *delta_f3 = entry.child("delta_f3").asDouble();
  const io::YamlField slope_field = entry.child("slope");
  const double slope = slope_field.asDouble();
  if (!(slope > 0.0))
    slope_field.fail("k must be > 0: Eq. (11) assumes a larger weight gives a larger step");
  const io::YamlField centres_field = entry.child("centres");
  std::vector<double> centres = centres_field.asDoubles();
  const io::YamlField weights_field = entry.child("weights");
  std::vector<double> weights = weights_field.asDoubles();

  if (centres.size() < 2)
    centres_field.fail(std::to_string(centres.size()) + " centres given, a network needs at least 2");
  for (std::size_t i = 1; i < centres.size(); ++i)
    if (!(centres[i] > centres[i - 1]))
      centres_field.element(i).fail(io::formatDouble(centres[i]) + " is not greater than the centre before it, " +
                                    io::formatDouble(centres[i - 1]) + "; centres must be strictly increasing");
  if (weights.size() != centres.size())
    weights_field.fail(std::to_string(weights.size()) + " weights given for " + std::to_string(centres.size()) +
                       " centres");
  if (!(centres.front() > 0.0))
    centres_field.element(0).fail(io::formatDouble(centres.front()) + " is no area > 0 [px^2]");
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(std::abs(slope * weights[i]) <= kMaxNetworkStep))
      weights_field.element(i).fail("a step k lambda = " + io::formatDouble(slope * weights[i]) + " m per sample is beyond " +
                                    io::formatDouble(kMaxNetworkStep) + " m (docs/file_formats.md)");
  // The checks above are those of the table's constructor, so it only fails for what a file
  // cannot express, e.g. centres so far apart that their distance overflows.
  try
  {
    return Fmfnn(fuzzy::TakagiSugenoTable(std::move(centres), std::move(weights)), slope);
  }
  catch (const std::invalid_argument& e)
  {
    centres_field.fail(e.what());
  }
}

FmfnnSetFile readSet(const io::YamlField& root)
{
  // The version decides what the other fields mean, so it is checked first.
  io::checkSchemaVersion(root, kFmfnnSetSchemaVersion);
  root.allowOnlyKeys({ "schema_version", "name", "provenance", "network_count", "networks" });
  std::string name = file_support::readName(root);
  io::Provenance provenance = io::readProvenance(root.child("provenance"));

  const io::YamlField list = file_support::readCountedSequence(root, "network_count", "networks");
  std::vector<Fmfnn> networks;
  std::vector<double> keys;
  for (std::size_t i = 0; i < list.sequenceSize(); ++i)
  {
    double delta_f3 = 0.0;
    networks.push_back(readNetwork(list.element(i), &delta_f3));
    keys.push_back(delta_f3);
  }
  if (const auto problem = findClassKeyProblem(keys))
    file_support::failAt(list, "", { problem->field + ".delta_f3", problem->message });
  return FmfnnSetFile{ std::move(name), std::move(provenance), FmfnnSet(std::move(keys), std::move(networks)) };
}

}  // namespace

void recordLearning(const LearningParameters& learning, io::Provenance* provenance)
{
  provenance->parameters["learning_rule"] = toString(learning.rule);
  provenance->setParameter("eta", learning.eta);
  provenance->parameters["credit_delay"] = std::to_string(learning.credit_delay);
}

void recordTraining(const FmfnnLayout& layout, double slope, const LearningParameters& learning, std::size_t trials,
                    io::Provenance* provenance)
{
  provenance->parameters["rule_count"] = std::to_string(layout.rule_count);
  provenance->setParameter("lower_margin", layout.lower_margin);
  provenance->setParameter("upper_margin", layout.upper_margin);
  provenance->setParameter("spacing_ratio", layout.spacing_ratio);
  provenance->setParameter("set_point_step_fraction", layout.set_point_step_fraction);
  provenance->setParameter("slope", slope);
  recordLearning(learning, provenance);
  provenance->parameters["trials"] = std::to_string(trials);
}

FmfnnSetFile loadFmfnnSet(const std::string& path)
{
  return readSet(io::YamlField::loadFile(path));
}

FmfnnSetFile parseFmfnnSet(const std::string& text, const std::string& source)
{
  return readSet(io::YamlField::parse(text, source));
}

std::string formatFmfnnSet(const FmfnnSetFile& file)
{
  file_support::requireIdentifier(file.name, "fmfnn set");
  const FmfnnSet& set = file.set;
  YAML::Emitter out;
  out << YAML::Comment("FMFNN set, Eq. (4), (7), (12): network i commands dX3 = slope * sum_j weights[j] "
                       "Phi_j(F3) [m], F3 in [px^2], for approaches with delta F3 at D near delta_f3");
  out << YAML::BeginMap;
  out << YAML::Key << "schema_version" << YAML::Value << kFmfnnSetSchemaVersion;
  out << YAML::Key << "name" << YAML::Value << file.name;
  out << YAML::Key << "provenance" << YAML::Value;
  io::emitProvenance(out, file.provenance);
  out << YAML::Key << "network_count" << YAML::Value << set.size();
  out << YAML::Key << "networks" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < set.size(); ++i)
  {
    const Fmfnn& network = set.network(i);
    out << YAML::BeginMap;
    out << YAML::Key << "delta_f3" << YAML::Value;
    io::emitDouble(out, set.deltaF3Keys()[i]);
    out << YAML::Key << "slope" << YAML::Value;
    io::emitDouble(out, network.slope());
    out << YAML::Key << "centres" << YAML::Value;
    io::emitDoubles(out, network.centres());
    // weights is last, a flow sequence: a file cut inside this network no longer parses or lacks it.
    out << YAML::Key << "weights" << YAML::Value;
    io::emitDoubles(out, network.weights());
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return io::emittedText(out);
}

void saveFmfnnSet(const FmfnnSetFile& file, const std::string& path)
{
  // What could not be read back is not written: a file is never replaced by an invalid one.
  const std::string text = formatFmfnnSet(file);
  try
  {
    parseFmfnnSet(text, path + " (not written)");
  }
  catch (const std::runtime_error& e)
  {
    throw std::invalid_argument(e.what());
  }
  io::writeFileAtomically(path, text);
}

}  // namespace learning
}  // namespace fuzzy_visual_servo
