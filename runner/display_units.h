#pragma once
// Engineering units for what people read (plots): a quantity stored in SI ("m", "s", "N/m",
// "Pa", "J", "N") is shown in the unit that suits its range, so that an axis reads
// "tool_travel [mm]" from 0 to 4, not "[m]" from 0 to 0.004. Only display: the store, csv and
// json keep SI.
#include <string>

namespace demcal::runner {

struct DisplayUnit {
  double factor = 1.0;  // shown value = SI value * factor
  std::string unit;     // "mm"
};

// The unit to show values of `si_unit` whose largest magnitude is `max_abs` in (0 or not finite:
// the base of the family), the largest unit in which it reads at least 1 (lengths: 0.1, so a
// 0.4 mm depth of cut reads in mm): m -> um / mm / m; s -> ns / us / ms / s; Pa -> kPa / MPa / GPa;
// J -> uJ / mJ / J; N -> N / kN; N/m (a force per width) -> N/mm. Any other unit is kept.
[[nodiscard]] DisplayUnit display_unit(const std::string& si_unit, double max_abs);

}  // namespace demcal::runner
