// The range table inverted (private to src/control): the area the L path shows at a distance,
// and the closing speeds and area changes at D that it relates.
#ifndef FUZZY_VISUAL_SERVO_SRC_CONTROL_RANGE_INVERSION_H
#define FUZZY_VISUAL_SERVO_SRC_CONTROL_RANGE_INVERSION_H

#include "fuzzy_visual_servo/fuzzy/takagi_sugeno_table.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"

namespace fuzzy_visual_servo
{
namespace control
{
namespace detail
{
/// The range table F3_hat -> Z inverted: Z -> the area the L path shows at that distance.
fuzzy::TakagiSugenoTable invertRangeTable(const io::RuleTable& range);

/// The area change per sample at D (distance z_d) of closing `closing` [m] per sample, on the
/// inverted table: deltaF3ForClosing().
double areaChangeAtD(const fuzzy::TakagiSugenoTable& area_at_distance, double z_d, double closing);

/// The closing distance areaChangeAtD() maps to delta_f3, by bisection (it grows with it).
double closingForAreaChange(const fuzzy::TakagiSugenoTable& area_at_distance, double z_d, double delta_f3);
}  // namespace detail
}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_SRC_CONTROL_RANGE_INVERSION_H
