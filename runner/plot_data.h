#pragma once
// The three plots of issue 8, built from the store: a series of a point, a result of a study
// against a parameter (optionally coloured by another), and a calibration's objective and free
// parameters against the evaluation number. Each returns the Plot or the message naming what
// is missing (the unknown series, parameter or result, with the known ones).
#include <cstdint>
#include <string>
#include <variant>

#include "db/store.h"
#include "runner/plotting.h"

namespace demcal::runner {

std::variant<Plot, std::string> series_plot(db::Store& store, std::int64_t point_id, const std::string& series);
std::variant<Plot, std::string> study_plot(db::Store& store, std::int64_t study_id, const std::string& x,
                                           const std::string& y, const std::string& color);
std::variant<Plot, std::string> calibration_plot(db::Store& store, std::int64_t calibration_id);

// The best point's parameters with their 1-sigma uncertainty (calibration_analysis.h), as
// error bars relative to the best value [%], one legend entry per parameter naming its
// best value and sigma in its unit; `why` says why not, where the stored evaluations do not
// give an uncertainty.
std::variant<Plot, std::string> uncertainty_plot(db::Store& store, std::int64_t calibration_id);

// The SI unit a study's scenario declares for parameter `name` ("" when unknown or dimensionless).
std::string parameter_unit(const std::string& scenario, const std::string& name);

}  // namespace demcal::runner
