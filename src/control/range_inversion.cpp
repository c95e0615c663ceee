#include "range_inversion.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/control/servo_controller.h"

namespace fuzzy_visual_servo
{
namespace control
{
namespace detail
{
fuzzy::TakagiSugenoTable invertRangeTable(const io::RuleTable& range)
{
  const std::vector<double>& f3 = range.table.centres();
  const std::vector<double>& z = range.table.outputs();
  std::vector<double> distances(z.rbegin(), z.rend()), areas(f3.rbegin(), f3.rend());
  try
  {
    return fuzzy::TakagiSugenoTable(distances, areas);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("range table '" + range.name + "': distances must fall strictly as F3 grows (" +
                                e.what() + ")");
  }
}

double areaChangeAtD(const fuzzy::TakagiSugenoTable& area_at_distance, double z_d, double closing)
{
  return area_at_distance.evaluate(z_d) - area_at_distance.evaluate(z_d + closing);
}

double closingForAreaChange(const fuzzy::TakagiSugenoTable& area_at_distance, double z_d, double delta_f3)
{
  double lo = 0.0, hi = 0.1;
  if (!(delta_f3 >= areaChangeAtD(area_at_distance, z_d, lo) && delta_f3 <= areaChangeAtD(area_at_distance, z_d, hi)))
    throw std::invalid_argument("closingForDeltaF3: delta_f3 " + std::to_string(delta_f3) +
                                " px^2/sample is no area change at D of a closing speed up to 0.1 m per sample");
  for (int i = 0; i < 60; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (areaChangeAtD(area_at_distance, z_d, mid) < delta_f3 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace detail

double deltaF3ForClosing(const io::RuleTable& range, double f3_at_d, double closing)
{
  return detail::areaChangeAtD(detail::invertRangeTable(range), range.table.evaluate(f3_at_d), closing);
}

double closingForDeltaF3(const io::RuleTable& range, double f3_at_d, double delta_f3)
{
  return detail::closingForAreaChange(detail::invertRangeTable(range), range.table.evaluate(f3_at_d), delta_f3);
}
}  // namespace control
}  // namespace fuzzy_visual_servo
