// The experiment tool's options by subcommand, and where a subcommand writes (Outputs).
#ifndef FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_OUTPUTS_H
#define FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_OUTPUTS_H

#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/estimation/fuzzy_pose_estimator.h"
#include "fuzzy_visual_servo/io/output_path.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/experiment_bag.h"
#include "../tool_support.h"

namespace experiment_tool
{
namespace fvs = fuzzy_visual_servo;
namespace ex = fuzzy_visual_servo::experiments;
namespace fs = std::filesystem;

// The options that take a value, by the subcommands that read them, and the flags.
inline const std::set<std::string> kCommon = { "--out", "--scenario", "--urdf", "--rules-dir", "--bag" };
// The servo's law files, for servo, track and ablation.
inline const std::set<std::string> kLaw = { "--laws-dir", "--plant-model" };
inline const std::set<std::string> kTrain = { "--trials", "--rule", "--eta", "--credit-delay", "--rules", "--hold",
                                       "--date", "--tables-out" };
inline const std::set<std::string> kLearnt = { "--fmfnn", "--trajectories" };
inline const std::set<std::string> kBenchmark = { "--starts", "--seed", "--controllers", "--fault", "--network", "--ibvs-gain",
                                           "--pbvs-gain", "--adaptive-gain", "--max-samples" };
inline const std::set<std::string> kFlags = { "--force", "--full-frame" };

/// a with b's options too.
inline std::set<std::string> with(std::set<std::string> a, const std::set<std::string>& b)
{
  a.insert(b.begin(), b.end());
  return a;
}

// train's and plants' ablation of the trials that predict a late plant's delay.
inline const std::set<std::string> kTrainFlags = with(kFlags, { "--paper-trials" });

/// The files a subcommand reads, by option, with the package's defaults.
inline const std::map<std::string, std::string> kInputDefaults = { { "--scenario", "config/scenario_paper.yaml" },
                                                            { "--urdf", "urdf/scara.urdf" },
                                                            { "--fmfnn", "config/rules/fmfnn.yaml" },
                                                            { "--trajectories", "config/rules/trajectories.yaml" } };

/// Where a subcommand writes, all of it checked before anything runs and written only once
/// everything ran: the output folder (--out, or the first runs/<name>-<n> that does not exist
/// yet), created with its first file, other files it names, and --bag. Nothing is written over
/// an input or over anything that is not a regular file, and a bag over nothing at all unless
/// --force (io::requireOutputPath()). A subcommand that fails leaves no folder and no bag.
class Outputs
{
public:
  /// @param reads the options naming files the subcommand reads (kInputDefaults), besides the
  ///        estimator's tables in --rules-dir and, with laws, the law files in --laws-dir
  Outputs(const fvs::tools::Options& o, const std::string& name, const std::vector<std::string>& reads, bool laws)
  {
    for (const std::string& key : reads)
      inputs_.push_back(o.path(key, kInputDefaults.at(key)));
    const fvs::estimation::EstimatorTablePaths tables =
        fvs::estimation::EstimatorTablePaths::inDirectory(o.path("--rules-dir", "config/rules"));
    inputs_.insert(inputs_.end(), { tables.yaw, tables.pitch, tables.range });
    if (laws)
      for (const char* law : { "paper", "predictive" })
        inputs_.push_back(o.path("--laws-dir", "config") + "/law_" + law + ".yaml");
    if (o.has("--out"))
    {
      folder_ = o.get("--out", "");
      if (folder_.empty())
        throw fvs::tools::UsageError("--out: an empty path names no folder");
    }
    else
      for (int n = 1; folder_.empty() || fs::exists(fs::symlink_status(folder_)); ++n)
        folder_ = fs::path("runs") / (name + "-" + std::to_string(n));
    const fs::file_status status = fs::symlink_status(folder_);
    if (fs::exists(status) && !fs::is_directory(status))
      throw fvs::tools::UsageError("--out " + folder_.string() + ": exists and is not a directory");
    if (o.has("--bag"))
    {
      bag_ = o.get("--bag", "");
      std::vector<std::string> taken = inputs_;
      taken.push_back(folder_.string());
      check(bag_, taken, o.has("--force") ? fvs::io::Replace::RegularFile : fvs::io::Replace::Nothing, "--bag");
      const fs::path parent = fs::path(bag_).parent_path();
      if (!parent.empty() && !fs::is_directory(parent))
        throw fvs::tools::UsageError("--bag " + bag_ + ": no directory " + parent.string());
      force_bag_ = o.has("--force");
    }
  }

  /// A file the subcommand will write outside the folder (train's --tables-out), checked now.
  std::string claim(const fs::path& path) const
  {
    check(path.string(), inputs_, fvs::io::Replace::RegularFile, "output");
    return path.string();
  }

  /// The files the subcommand will write into the folder, checked now, before anything runs.
  void claimInFolder(const std::vector<std::string>& files) const
  {
    for (const std::string& file : files)
      claim(folder_ / file);
  }

  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;

  /// A subcommand that ends by an exception (a full disk, a failed run) leaves nothing new
  /// behind: the files this object created and the folder, when it created it, are removed.
  /// Files it replaced are already replaced (atomically) and stay.
  ~Outputs()
  {
    if (std::uncaught_exceptions() <= exceptions_at_start_)
      return;
    std::error_code ignored;
    for (const fs::path& path : created_)
      fs::remove(path, ignored);
    if (created_folder_)
      fs::remove(folder_, ignored);  // only when empty
  }

  /// Writes `text` to `file` in the output folder, creating the folder.
  void write(const std::string& file, const std::string& text) const
  {
    const fs::path path = folder_ / file;
    check(path.string(), inputs_, fvs::io::Replace::RegularFile, "output");
    if (!fs::exists(fs::symlink_status(folder_)))
    {
      fs::create_directories(folder_);
      created_folder_ = true;
    }
    const bool is_new = !fs::exists(fs::symlink_status(path));
    fvs::io::writeFileAtomically(path.string(), text);
    if (is_new)
      created_.push_back(path);
  }

  const fs::path& folder() const { return folder_; }
  bool hasBag() const { return !bag_.empty(); }
  /// The --bag, opened now: write the runs into it and close it.
  std::unique_ptr<fvs::bag_io::ExperimentBag> openBag(const fvs::learning::TrajectoryLibraryFile& library,
                                                      const std::string& library_path,
                                                      const fvs::sim::Scenario& scenario) const
  {
    return std::make_unique<fvs::bag_io::ExperimentBag>(bag_, library, library_path, scenario, force_bag_);
  }
  const std::string& bag() const { return bag_; }

private:
  static void check(const std::string& path, const std::vector<std::string>& not_these, fvs::io::Replace replace,
                    const std::string& what)
  {
    try
    {
      fvs::io::requireOutputPath(path, not_these, replace, what);
    }
    catch (const std::invalid_argument& e)
    {
      throw fvs::tools::UsageError(e.what());
    }
  }

  std::vector<std::string> inputs_;
  fs::path folder_;
  std::string bag_;
  bool force_bag_ = false;
  const int exceptions_at_start_ = std::uncaught_exceptions();
  mutable std::vector<fs::path> created_;
  mutable bool created_folder_ = false;
};

}  // namespace experiment_tool

#endif  // FUZZY_VISUAL_SERVO_TOOLS_EXPERIMENT_OUTPUTS_H
