// libFuzzer target: the rule-table reader (io/rule_table_file.h) on arbitrary text.
// Refused input: any std::exception from parseRuleTable(). An accepted table must format,
// parse back to itself and format to the same bytes (the file's documented round trip), and
// its table must give finite outputs within the range of its values between, at and beyond
// its centres (TakagiSugenoTable::evaluate(): bounded by the neighbouring outputs).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

#include "fuzz_support.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"

namespace io = fuzzy_visual_servo::io;

namespace
{
const std::string kSource = "fuzz_rule_table.yaml";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text = fvs_fuzz::asText(data, size);
  std::optional<io::RuleTable> parsed;
  if (fvs_fuzz::refused(kSource, [&] { parsed.emplace(io::parseRuleTable(text, kSource)); }))
    return 0;
  const io::RuleTable& table = *parsed;

  // Accepted: from here on anything that throws or differs is a finding.
  const std::string formatted = io::formatRuleTable(table);
  const io::RuleTable again = io::parseRuleTable(formatted, kSource);
  fvs_fuzz::require(again == table, "an accepted rule table does not parse back to itself:\n" + formatted);
  fvs_fuzz::require(io::formatRuleTable(again) == formatted, "formatting a rule table twice gives other bytes");

  const std::vector<double>& c = table.table.centres();
  const double lowest = std::numeric_limits<double>::lowest(), highest = std::numeric_limits<double>::max();
  std::vector<double> probes = { lowest, highest, c.front() - 1.0, c.back() + 1.0 };
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    probes.push_back(c[i]);
    if (i + 1 < c.size())
      probes.push_back(c[i] + 0.5 * (c[i + 1] - c[i]));
  }
  const std::vector<double>& v = table.table.outputs();
  const double v_min = *std::min_element(v.begin(), v.end()), v_max = *std::max_element(v.begin(), v.end());
  for (double x : probes)
  {
    if (!std::isfinite(x))
      continue;
    const double y = table.table.evaluate(x);
    fvs_fuzz::require(std::isfinite(y) && y >= v_min && y <= v_max,
                      "rule table output " + std::to_string(y) + " at x = " + io::formatDouble(x) +
                          " is not finite or not within the outputs");
  }
  return 0;
}
