#ifndef FUZZY_VISUAL_SERVO_ROS_RECONFIGURE_H
#define FUZZY_VISUAL_SERVO_ROS_RECONFIGURE_H

// dynamic_reconfigure callbacks that say what is in effect: a refused configuration is written
// back as the one in effect, so that `dynparam get` and parameter_updates never show a value the
// nodelet does not use (issue 26).
#include <cmath>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include <boost/any.hpp>
#include <ros/console.h>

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

}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ROS_RECONFIGURE_H
