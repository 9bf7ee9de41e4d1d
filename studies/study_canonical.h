#pragma once
// The canonical JSON form of a whole validated study, for the store's studies table: every
// value resolved to the declared unit (unit strings gone, grid ranges expanded), sorted keys,
// numbers in format_number's form. Two files that mean the same study give the same text.
#include <string>

#include "studies/study.h"

namespace demcal::studies {

// {"calibrate":{...},"description":"...","limits":{"max_points":100000},"name":"...",
//  "parameters":{...},"preset":"quick","repeat_seeds":[...],"scenario":"charpy",
//  "sweep":[{"grid":{"axes":[{"name":"max_strain","values":[0.07,0.08]}]}}]}
// Keys whose value is absent (no preset, no calibrate, empty description, no repeat) are left
// out; the order of axes, blocks, free parameters and targets is kept (it defines the points
// and the optimizer's variables). `file` and `point_count` are not part of it.
std::string canonical_json(const Study& study);

}  // namespace demcal::studies
