#ifndef FUZZY_VISUAL_SERVO_ROS_RECONFIGURE_H
#define FUZZY_VISUAL_SERVO_ROS_RECONFIGURE_H

// dynamic_reconfigure callbacks that say what is in effect: a refused configuration is written
// back as the one in effect, so that `dynparam get` and parameter_updates never show a value the
// nodelet does not use (issue 26); and a server that says what it clamped (issue 24).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <boost/any.hpp>
#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/console.h>
#include <ros/ros.h>

namespace fuzzy_visual_servo
{
/// The names of the double parameters of `config` that are not finite. dynamic_reconfigure
/// clamps to each parameter's range, but NaN passes every comparison and so every clamp.
template <class Config>
std::vector<std::string> nonFiniteParameters(const Config& config)
{
  std::vector<std::string> names;
  for (const auto& description : Config::__getParamDescriptions__())
  {
    boost::any value;
    description->getValue(config, value);
    if (const double* d = boost::any_cast<double>(&value))
      if (!std::isfinite(*d))
        names.push_back(description->name);
  }
  return names;
}

/// Keeps the configuration in effect for a nodelet's reconfigure callback. apply(config) puts a
/// configuration into effect and throws std::exception to refuse it (nothing changed then); a
/// configuration with a non-finite double is refused before it. On a refusal the error is logged
/// once, naming the parameters, and the configuration in effect is written back into `config`,
/// which dynamic_reconfigure then publishes as the current one.
template <class Config>
class ReconfigureInEffect
{
public:
  /// @param name the nodelet's name, for the log
  explicit ReconfigureInEffect(std::string name) : name_(std::move(name)), in_effect_(Config::__getDefault__()) {}

  template <class Apply>
  void operator()(Config& config, Apply apply)
  {
    const std::vector<std::string> bad = nonFiniteParameters(config);
    std::string why;
    if (!bad.empty())
    {
      why = "not finite:";
      for (const std::string& n : bad)
        why += " " + n;
    }
    else
    {
      try
      {
        apply(config);
        in_effect_ = config;
        applied_ = true;
        return;
      }
      catch (const std::exception& e)
      {
        why = e.what();
      }
    }
    ROS_ERROR_NAMED(name_, "parameters refused, the values in effect kept (and reported): %s", why.c_str());
    config = in_effect_;
    if (!applied_)
      apply(config);  // the first configuration refused: the cfg's defaults go into effect
    applied_ = true;
  }

private:
  std::string name_;
  Config in_effect_;  ///< the last configuration applied; the cfg's defaults before any
  bool applied_ = false;
};

/// What dynamic_reconfigure's clamping to each parameter's range changed in `requested`: one
/// line per parameter, "NAME REQUESTED is outside [MIN, MAX]: clamped to VALUE"; empty when
/// nothing was clamped (NaN passes the clamp and is for ReconfigureInEffect to refuse).
template <class Config>
std::string clampedParameters(const Config& requested, const Config& clamped)
{
  std::string text;
  const auto number = [](const boost::any& v) -> std::optional<double> {
    if (const double* d = boost::any_cast<double>(&v))
      return *d;
    if (const int* i = boost::any_cast<int>(&v))
      return double(*i);
    return std::nullopt;
  };
  for (const auto& description : Config::__getParamDescriptions__())
  {
    boost::any before, after, low, high;
    description->getValue(requested, before);
    description->getValue(clamped, after);
    description->getValue(Config::__getMin__(), low);
    description->getValue(Config::__getMax__(), high);
    const std::optional<double> b = number(before), a = number(after);
    if (!b || !a || *a == *b || (std::isnan(*a) && std::isnan(*b)))
      continue;
    char line[256];
    std::snprintf(line, sizeof line, "%s %.9g is outside [%.9g, %.9g]: clamped to %.9g", description->name.c_str(), *b,
                  *number(low), *number(high), *a);
    text += (text.empty() ? "" : "; ") + std::string(line);
  }
  return text;
}

/// dynamic_reconfigure's server protocol (~set_parameters, the latched ~parameter_descriptions
/// and ~parameter_updates, the values on the parameter server), as dynamic_reconfigure::Server
/// serves it, which dynparam and rqt_reconfigure talk to; the one difference: a value outside
/// its range is not clamped in silence, the nodelet warns once per request naming the parameter,
/// the value asked and the value in effect (issue 24). dynamic_reconfigure::Server clamps before
/// its callback sees the request, so the request is read here.
template <class Config>
class ReconfigureServer
{
public:
  using Callback = std::function<void(Config&, uint32_t level)>;

  /// Reads the parameters on the server (the cfg's defaults for those not set), clamps and
  /// applies them through `callback`, then offers ~set_parameters.
  ReconfigureServer(const ros::NodeHandle& pnh, Callback callback) : pnh_(pnh), callback_(std::move(callback))
  {
    std::lock_guard<std::mutex> lock(mutex_);
    descriptions_ = pnh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true);
    descriptions_.publish(Config::__getDescriptionMessage__());
    updates_ = pnh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
    Config initial = Config::__getDefault__();
    initial.__fromServer__(pnh_);
    apply(initial, ~0u);
    service_ = pnh_.advertiseService("set_parameters", &ReconfigureServer::set, this);
  }

private:
  bool set(dynamic_reconfigure::Reconfigure::Request& request, dynamic_reconfigure::Reconfigure::Response& response)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Config requested = config_;
    requested.__fromMessage__(request.config);
    const uint32_t level = config_.__level__(requested);
    apply(requested, level);
    config_.__toMessage__(response.config);
    return true;
  }

  /// Clamps (saying what it clamped), calls back and publishes what the callback left in effect.
  void apply(const Config& requested, uint32_t level)
  {
    Config config = requested;
    config.__clamp__();
    const std::string clamped = clampedParameters(requested, config);
    if (!clamped.empty())
      ROS_WARN_NAMED(pnh_.getNamespace(), "%s: %s", pnh_.getNamespace().c_str(), clamped.c_str());
    try
    {
      callback_(config, level);
    }
    catch (const std::exception& e)
    {
      ROS_ERROR_NAMED(pnh_.getNamespace(), "%s: reconfigure callback failed: %s", pnh_.getNamespace().c_str(), e.what());
    }
    config_ = config;
    config_.__toServer__(pnh_);
    dynamic_reconfigure::Config message;
    config_.__toMessage__(message);
    updates_.publish(message);
  }

  ros::NodeHandle pnh_;
  Callback callback_;
  std::mutex mutex_;
  Config config_;
  ros::Publisher descriptions_, updates_;
  ros::ServiceServer service_;
};

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_RECONFIGURE_H
