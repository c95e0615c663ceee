// libFuzzer target: the FMFNN file reader (learning/fmfnn_file.h) on arbitrary text.
// Refused input: any std::exception from parseFmfnnSet(). An accepted set must format, parse
// back to itself and format to the same bytes, and command a finite step no larger than
// kMaxNetworkStep (the reader's physical range, docs/file_formats.md) for any area and any
// delta F3, at, between and beyond its centres and keys.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "fuzz_support.h"
#include "fuzzy_visual_servo/io/yaml_io.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"

namespace learning = fuzzy_visual_servo::learning;
namespace io = fuzzy_visual_servo::io;

namespace
{
const std::string kSource = "fuzz_fmfnn.yaml";

/// The values themselves, midpoints between them, beyond both ends and the extremes.
std::vector<double> probesAround(const std::vector<double>& v)
{
  std::vector<double> probes = { std::numeric_limits<double>::lowest(), std::numeric_limits<double>::max(), 0.0,
                                 v.front() - 1.0, v.back() + 1.0 };
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    probes.push_back(v[i]);
    if (i + 1 < v.size())
      probes.push_back(v[i] + 0.5 * (v[i + 1] - v[i]));
  }
  return probes;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text = fvs_fuzz::asText(data, size);
  std::optional<learning::FmfnnSetFile> parsed;
  if (fvs_fuzz::refused(kSource, [&] { parsed.emplace(learning::parseFmfnnSet(text, kSource)); }))
    return 0;
  const learning::FmfnnSetFile& file = *parsed;

  // Accepted: from here on anything that throws or differs is a finding.
  const std::string formatted = learning::formatFmfnnSet(file);
  const learning::FmfnnSetFile again = learning::parseFmfnnSet(formatted, kSource);
  fvs_fuzz::require(again == file, "an accepted FMFNN set does not parse back to itself:\n" + formatted);
  fvs_fuzz::require(learning::formatFmfnnSet(again) == formatted, "formatting an FMFNN set twice gives other bytes");

  const learning::FmfnnSet& set = file.set;
  fvs_fuzz::require(set.size() >= 1 && set.deltaF3Keys().size() == set.size(), "a set without one key per network");
  const std::vector<double> delta_probes = probesAround(set.deltaF3Keys());
  // Bounded work per input: every network's centres, but at most 64 of them each.
  std::vector<double> f3_probes;
  for (const learning::Fmfnn& network : set.networks())
  {
    std::vector<double> c = network.centres();
    if (c.size() > 64)
      c.resize(64);
    const std::vector<double> p = probesAround(c);
    f3_probes.insert(f3_probes.end(), p.begin(), p.end());
  }
  if (f3_probes.size() > 512)
    f3_probes.resize(512);
  for (double d : delta_probes)
    for (double f3 : f3_probes)
    {
      if (!std::isfinite(d) || !std::isfinite(f3))
        continue;
      const double step = set.step(f3, d);
      fvs_fuzz::require(std::isfinite(step) && std::abs(step) <= learning::kMaxNetworkStep * (1.0 + 1e-12),
                        "FMFNN step " + std::to_string(step) + " m at F3 = " + io::formatDouble(f3) +
                            ", delta F3 = " + io::formatDouble(d) + " is not finite or beyond kMaxNetworkStep");
    }
  return 0;
}
