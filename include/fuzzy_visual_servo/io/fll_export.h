#ifndef FUZZY_VISUAL_SERVO_IO_FLL_EXPORT_H
#define FUZZY_VISUAL_SERVO_IO_FLL_EXPORT_H

#include <string>

#include "fuzzy_visual_servo/io/rule_table_file.h"

namespace fuzzy_visual_servo
{
namespace io
{
/// The rule table as a fuzzylite engine in FLL: a Takagi-Sugeno engine with Triangle input
/// terms, Constant output terms, the WeightedAverage defuzzifier and one rule
/// "if <input> is near_i then <output> is near_i" per row.
///
/// fuzzylite then infers what TakagiSugenoTable::evaluate() does, also outside [c_1, c_n]: the
/// input range is [c_1, c_n] with lock-range, so fuzzylite clamps the input as the shoulders
/// do, and the shoulder terms have an infinite outer foot, so they stay flat even if lock-range
/// is turned off. Numbers are written at full precision, not with fuzzylite's 3 decimals.
/// Note that fuzzylite treats inputs within fl::fuzzylite::macheps() (1e-6 by default) of a
/// term's peak as being on it, which moves its result by up to macheps / (distance between
/// centres) times the step between neighbouring outputs there.
/// @throws std::invalid_argument when validateRuleTable() fails.
std::string formatRuleTableFll(const RuleTable& table);

/// Writes formatRuleTableFll() atomically (writeFileAtomically()).
/// @throws std::invalid_argument for an invalid table, std::runtime_error when writing fails.
void exportRuleTableFll(const RuleTable& table, const std::string& path);

}  // namespace io
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_IO_FLL_EXPORT_H
