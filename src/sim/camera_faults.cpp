#include "fuzzy_visual_servo/sim/camera_faults.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
void requireRange(double value, double lo, double hi, const std::string& what, const char* field)
{
  if (!(std::isfinite(value) && value >= lo && value <= hi))
  {
    std::ostringstream m;
    m << what << ": " << field << " " << value << " is outside [" << lo << ", " << hi << "]";
    throw std::invalid_argument(m.str());
  }
}

double parseNumber(const std::string& key, const std::string& text)
{
  std::size_t used = 0;
  double value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception&)
  {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value))
    throw std::invalid_argument("fault " + key + ": '" + text + "' is not a finite number");
  return value;
}

int parseCount(const std::string& key, const std::string& text)
{
  const double value = parseNumber(key, text);
  if (value != std::floor(value) || std::abs(value) > 1e9)
    throw std::invalid_argument("fault " + key + ": '" + text + "' is not a whole number");
  return static_cast<int>(value);
}
/// The start of an occlusion or exposure step, "KEY=...@S" or "...@D+S" (S from 1, samples after
/// D with the second form); 1 when there is no '@' (`at` is npos).
int parseStart(const std::string& key, const std::string& value, std::size_t at, bool* from_d)
{
  *from_d = false;
  if (at == std::string::npos)
    return 1;
  std::string start = value.substr(at + 1);
  if (start.rfind("D+", 0) == 0)
  {
    *from_d = true;
    start = start.substr(2);
  }
  const int first = parseCount(key, start);
  if (first < 1)
    throw std::invalid_argument("fault " + key + ": the start '" + value.substr(at + 1) + "' must be 1 or later");
  return first;
}

}  // namespace

void validateFaultSettings(const FaultSettings& s, const std::string& what)
{
  requireRange(s.drop_probability, 0.0, 0.9, what, "drop_probability");
  requireRange(s.repeat_probability, 0.0, 0.9, what, "repeat_probability");
  requireRange(s.delay_samples, 0, 10, what, "delay_samples [visual samples]");
  requireRange(s.jitter_ms, 0.0, 2000.0, what, "jitter_ms [ms]");
  requireRange(s.occlusion_start, 0, 1e6, what, "occlusion_start [visual samples]");
  if (s.occlusion_start > 0 && s.occlusion_samples != -1)
    requireRange(s.occlusion_samples, 1, 10000, what, "occlusion_samples [visual samples] (-1 = for good)");
  requireRange(s.exposure_start, 0, 1e6, what, "exposure_start [visual samples]");
  requireRange(s.exposure_ev, -6.0, 6.0, what, "exposure_ev [EV]");
}

FaultSettings parseFaultSpec(const std::string& spec, RenderSettings* render)
{
  FaultSettings s;
  RenderSettings r = render ? *render : RenderSettings();
  if (spec.empty())
    throw std::invalid_argument("fault '': empty, expected key=value,... (drop, delay, jitter, repeat, occlude, exposure, noise, blur, seed)");
  std::istringstream in(spec);
  std::string item;
  std::set<std::string> seen;
  while (std::getline(in, item, ','))
  {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("fault '" + item + "': expected key=value (drop, delay, jitter, repeat, occlude, exposure, noise, blur, seed)");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    // Issue 26: "drop=0.1,drop=0.2" was the last one's without a word.
    if (!seen.insert(key).second)
      throw std::invalid_argument("fault '" + key + "': given twice in '" + spec + "'");
    if (key == "drop")
      s.drop_probability = parseNumber(key, value);
    else if (key == "repeat")
      s.repeat_probability = parseNumber(key, value);
    else if (key == "delay")
      s.delay_samples = parseCount(key, value);
    else if (key == "jitter")
      s.jitter_ms = parseNumber(key, value);
    else if (key == "seed")
    {
      const double seed = parseNumber(key, value);
      if (seed < 0 || seed != std::floor(seed) || seed > 1e15)
        throw std::invalid_argument("fault seed: '" + value + "' is not a whole number >= 0");
      s.seed = static_cast<std::uint64_t>(seed);
    }
    else if (key == "noise" || key == "blur")
    {
      const double sigma = parseNumber(key, value);
      requireRange(sigma, 0.0, key == "noise" ? 50.0 : 5.0, "fault " + key, "sigma");
      (key == "noise" ? r.noise_sigma : r.blur_sigma) = sigma;
    }
    else if (key == "occlude")
    {
      const std::size_t at = value.find('@');
      const std::string count = value.substr(0, at);
      s.occlusion_samples = count == "forever" ? -1 : parseCount(key, count);
      s.occlusion_start = parseStart(key, value, at, &s.occlusion_from_d);
    }
    else if (key == "exposure")
    {
      const std::size_t at = value.find('@');
      s.exposure_ev = parseNumber(key, value.substr(0, at));
      s.exposure_start = parseStart(key, value, at, &s.exposure_from_d);
    }
    else
      throw std::invalid_argument("fault '" + key + "': unknown (drop, delay, jitter, repeat, occlude, exposure, noise, "
                                  "blur, seed)");
  }
  validateFaultSettings(s, "fault '" + spec + "'");
  if (render)
    *render = r;
  return s;
}

CameraFaults::CameraFaults(const FaultSettings& settings)
{
  setSettings(settings);
}

void CameraFaults::setSettings(const FaultSettings& settings)
{
  validateFaultSettings(settings, "camera faults");
  settings_ = settings;
  reset();
}

void CameraFaults::setVisualPeriod(double seconds)
{
  if (!(seconds > 0.0) || !std::isfinite(seconds))
    throw std::invalid_argument("camera faults: visual period " + std::to_string(seconds) +
                                " s: must be positive and finite");
  visual_period_ = seconds;
}

void CameraFaults::reset()
{
  random_.seed(settings_.seed);
  jitter_random_.seed(settings_.seed ^ 0x9e3779b97f4a7c15ULL);
  in_flight_.clear();
  last_sent_.reset();
  d_exposure_.reset();
  counts_ = FaultCounts();
}

void CameraFaults::markD()
{
  if (!d_exposure_)
    d_exposure_ = counts_.exposures;
}

bool CameraFaults::nextWithin(int start, int samples, bool from_d) const
{
  if (start <= 0)
    return false;
  const std::size_t next = counts_.exposures + 1;
  std::size_t first = static_cast<std::size_t>(start);
  if (from_d)
  {
    if (!d_exposure_)
      return false;
    first += *d_exposure_;
  }
  return next >= first && (samples < 0 || next < first + static_cast<std::size_t>(samples));
}

bool CameraFaults::occludesNext() const
{
  return nextWithin(settings_.occlusion_start, settings_.occlusion_samples, settings_.occlusion_from_d);
}

bool CameraFaults::relightsNext() const
{
  return settings_.exposure_ev != 0.0 && nextWithin(settings_.exposure_start, -1, settings_.exposure_from_d);
}

std::optional<VisualSample> CameraFaults::deliver(VisualSample exposure)
{
  if (occludesNext())
    ++counts_.occluded;
  if (relightsNext())
  {
    // The step acts at the exposure: grey levels times 2^EV, saturating as an 8-bit sensor does.
    ++counts_.relit;
    cv::Mat relit;
    exposure.image.convertTo(relit, -1, std::exp2(settings_.exposure_ev), 0.0);
    exposure.image = relit;
  }
  const std::size_t number = ++counts_.exposures;
  // Both draws on every exposure, so that one fault's setting does not shift the other's sequence.
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const bool drop = uniform(random_) < settings_.drop_probability;
  const bool repeat = uniform(random_) < settings_.repeat_probability;
  if (drop)
    ++counts_.dropped;
  else
  {
    // Late by the delay's whole samples and the jitter's draw; within the sample it arrives in
    // when that is under a period (a whole multiple counts as that many samples: 1e-9 absorbs
    // the rounding of K T / T).
    double late = settings_.delay_samples * visual_period_;
    if (settings_.jitter_ms > 0.0)
      late += 1e-3 * settings_.jitter_ms * uniform(jitter_random_);
    InFlight f;
    f.due = number + static_cast<std::size_t>(std::floor(late / visual_period_ + 1e-9));
    f.arrival = exposure.time + late;
    if (repeat && last_sent_)
    {
      ++counts_.repeated;
      f.image = *last_sent_;
    }
    else
    {
      last_sent_ = exposure;
      f.image = std::move(exposure);
    }
    in_flight_.push_back(std::move(f));
  }
  // In the order put on the link (one that arrives before an earlier one waits for it); of
  // those due by now, the servo takes the newest.
  std::optional<InFlight> due;
  double arrival = -std::numeric_limits<double>::infinity();
  while (!in_flight_.empty() && in_flight_.front().due <= number)
  {
    if (due)
      ++counts_.overtaken;
    due = std::move(in_flight_.front());
    in_flight_.pop_front();
    arrival = std::max(arrival, due->arrival);
  }
  if (!due)
    return std::nullopt;
  VisualSample out = std::move(due->image);
  out.delivery_delay = arrival - out.time;
  ++counts_.delivered;
  return out;
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
