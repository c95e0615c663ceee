#ifndef FUZZY_VISUAL_SERVO_TOOLS_TOOL_SUPPORT_H
#define FUZZY_VISUAL_SERVO_TOOLS_TOOL_SUPPORT_H

// Command-line plumbing shared by the package's tools: --key value options with typed reads,
// and the default locations of the package's files.
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ros/init.h>
#include <ros/package.h>

#include "fuzzy_visual_servo/learning/fmfnn_trainer.h"

namespace fuzzy_visual_servo
{
namespace tools
{
/// A file of this package (source or install space), e.g. packageFile("config/scenario_paper.yaml").
inline std::string packageFile(const std::string& relative)
{
  const std::string root = ros::package::getPath("fuzzy_visual_servo");
  if (root.empty())
    throw std::runtime_error("cannot find package fuzzy_visual_servo (source devel/setup.bash) to locate " + relative);
  return root + "/" + relative;
}

/// A command line that does not parse; tools answer it with their usage and exit status 2.
struct UsageError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// `--key value` and `--flag` options; anything else is a positional argument. Unknown keys and
/// malformed values throw UsageError naming the option.
class Options
{
public:
  /// The options that may be given more than once, each time adding to a list.
  inline static const std::set<std::string> kRepeatable = { "--start", "--bag", "--config" };

  Options(int argc, char** argv, const std::set<std::string>& valued, const std::set<std::string>& flags = {})
  {
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (flags.count(a))
        values_[a].push_back("");
      else if (a.rfind("--", 0) != 0)
        positional_.push_back(a);
      else if (valued.count(a))
      {
        if (i + 1 >= argc)
          throw UsageError(a + " needs a value");
        // Issue 26, row 11: an option given twice was the last one, without a word. Only the
        // options that list things (kRepeatable) may be given more than once.
        if (values_.count(a) && !kRepeatable.count(a))
          throw UsageError(a + ": given twice ('" + values_[a].back() + "' and '" + argv[i + 1] +
                           "'); give it once");
        values_[a].push_back(argv[++i]);
      }
      else
        throw UsageError("unknown option " + a);
    }
  }

  bool has(const std::string& key) const { return values_.count(key) > 0; }
  std::string get(const std::string& key, const std::string& fallback) const
  {
    return has(key) ? values_.at(key).back() : fallback;
  }
  /// The option's value, or this package's file `relative` (looked up only when needed).
  std::string path(const std::string& key, const std::string& relative) const
  {
    return has(key) ? values_.at(key).back() : packageFile(relative);
  }
  std::vector<std::string> all(const std::string& key) const
  {
    return has(key) ? values_.at(key) : std::vector<std::string>{};
  }
  /// A finite number, or fallback when the option is absent.
  double number(const std::string& key, double fallback) const
  {
    if (!has(key))
      return fallback;
    const std::string& text = values_.at(key).back();
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
      throw UsageError(key + ": not a finite number: '" + text + "'");
    return v;
  }
  /// A finite number in [lowest, highest], or fallback when the option is absent.
  double number(const std::string& key, double fallback, double lowest, double highest) const
  {
    const double v = number(key, fallback);
    if (has(key) && !(v >= lowest && v <= highest))
      throw UsageError(key + ": " + values_.at(key).back() + " is outside [" + std::to_string(lowest) + ", " +
                       std::to_string(highest) + "]");
    return v;
  }
  /// A whole number >= minimum, or fallback when the option is absent.
  std::size_t count(const std::string& key, std::size_t fallback, std::size_t minimum = 0) const
  {
    const double v = number(key, static_cast<double>(fallback));
    if (!(v >= static_cast<double>(minimum)) || v != std::floor(v) || v > 1e9)
      throw UsageError(key + ": expected a whole number >= " + std::to_string(minimum));
    return static_cast<std::size_t>(v);
  }
  const std::vector<std::string>& positional() const { return positional_; }

private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

/// Comma-separated finite numbers, e.g. "0.1,-0.2,0.3".
/// @throws UsageError naming the option for an item that is no number, or a trailing comma.
inline std::vector<double> parseNumbers(const std::string& key, const std::string& text)
{
  std::vector<double> values;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
  {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw UsageError(key + ": not a number: '" + item + "' in '" + text + "'");
    values.push_back(v);
  }
  if (text.empty() || text.back() == ',')
    throw UsageError(key + ": expected comma-separated numbers, got '" + text + "'");
  return values;
}

/// A position "x,y,z" [m].
/// @throws UsageError naming the option.
inline Eigen::Vector3d parsePoint(const std::string& key, const std::string& text)
{
  const std::vector<double> v = parseNumbers(key, text);
  if (v.size() != 3)
    throw UsageError(key + ": expected x,y,z in metres, got '" + text + "'");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// Runs a tool's body: usage errors print the message and the usage and give exit status 2,
/// other exceptions the message and status 1; otherwise the body's status.
template <class Body>
int runTool(const char* name, const char* usage, Body body)
{
  try
  {
    return body();
  }
  catch (const UsageError& e)
  {
    std::cerr << name << ": " << e.what() << "\n" << usage;
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

/// Provenance date: $SOURCE_DATE_EPOCH when set (reproducible builds), else today, UTC.
inline std::string provenanceDate()
{
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"))
    t = std::time_t(std::strtoll(epoch, nullptr, 10));
  char buffer[16];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d", std::gmtime(&t));
  return buffer;
}

/// --date YYYY-MM-DD (a real calendar day), else provenanceDate().
/// @throws UsageError naming --date for anything else.
inline std::string provenanceDate(const Options& o)
{
  if (!o.has("--date"))
    return provenanceDate();
  const std::string text = o.get("--date", "");
  std::tm day{};
  std::istringstream in(text);
  in >> std::get_time(&day, "%Y-%m-%d");
  std::tm check = day;
  check.tm_isdst = 0;
  const bool parsed = !in.fail() && in.peek() == std::char_traits<char>::eof() && text.size() == 10;
  // A day that does not exist (2026-02-30) comes back from timegm as another one.
  char round_trip[16] = "";
  if (parsed)
  {
    const std::time_t t = timegm(&check);
    std::strftime(round_trip, sizeof round_trip, "%Y-%m-%d", std::gmtime(&t));
  }
  if (!parsed || text != round_trip)
    throw UsageError("--date: '" + text + "' is no calendar day YYYY-MM-DD");
  return text;
}

/// Eq. (11)'s learning parameters from `--rule`, `--eta` and `--credit-delay` over `defaults`
/// (what a table records, or the trainer's own), validated; every error a usage error naming
/// the option (`experiment train`, `retrain`).
inline learning::LearningParameters learningParametersFrom(const Options& o, learning::LearningParameters p)
{
  try
  {
    if (o.has("--rule"))
      p.rule = learning::parseLearningRule(o.get("--rule", ""));
  }
  catch (const std::invalid_argument& e)
  {
    throw UsageError(std::string("--rule: ") + e.what());
  }
  p.eta = o.number("--eta", p.eta);
  p.credit_delay = o.count("--credit-delay", p.credit_delay);
  try
  {
    p.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw UsageError(e.what());
  }
  return p;
}

/// The last path component.
inline std::string baseName(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// The command line of a ROS node, checked before ros::init and any master: --help (or -h)
/// prints `usage` and gives 0; an argument that is no ROS remapping (name:=value, which
/// ros::init takes) prints why and the usage and gives 2; otherwise nothing (run the node).
inline std::optional<int> answerNodeArguments(int argc, char** argv, const std::string& tool, const std::string& usage)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
    {
      std::cout << usage;
      return 0;
    }
    if (arg.find(":=") == std::string::npos)
    {
      std::cerr << tool << ": unexpected argument " << arg << " (only ROS remappings name:=value)\n" << usage;
      return 2;
    }
  }
  return std::nullopt;
}

/// main() of a ROS node: answerNodeArguments(), then ros::init as `tool` and body(), whose
/// std::exception is printed as "tool: what" with exit status 1.
template <class Body>
int runNode(int argc, char** argv, const std::string& tool, const std::string& usage, Body body,
            std::uint32_t init_options = 0)
{
  if (const auto status = answerNodeArguments(argc, argv, tool, usage))
    return *status;
  ros::init(argc, argv, tool, init_options);
  try
  {
    return body();
  }
  catch (const std::exception& e)
  {
    std::cerr << tool << ": " << e.what() << "\n";
    return 1;
  }
}

/// Ends the roslaunch that started this node as Ctrl-C does, with SIGINT, so that a launch ends
/// without the red death of a required process; nothing where the parent is no roslaunch.
inline void endParentLaunch(const std::string& tool)
{
  const pid_t parent = getppid();
  std::ifstream cmdline("/proc/" + std::to_string(parent) + "/cmdline");
  const std::string text((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
  if (text.find("roslaunch") == std::string::npos)
  {
    std::cerr << tool << ": ~end_launch, but the parent process " << parent << " is no roslaunch; not ending it\n";
    return;
  }
  std::cout << tool << ": ending the launch" << std::endl;
  kill(parent, SIGINT);
}

}  // namespace tools
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_TOOLS_TOOL_SUPPORT_H
