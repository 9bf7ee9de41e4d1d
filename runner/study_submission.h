#pragma once
// `demcal submit`: a study file is loaded, validated against the registered scenarios,
// expanded, and every point resolved (defaults < preset < the point's values); only then is
// anything written, in one transaction. A refused study leaves the database as it was.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "db/store.h"
#include "solver/scenarios/scenario_registry.h"
#include "studies/study.h"

namespace demcal::runner {

struct PreparedPoint {
  std::int64_t idx = 0;
  std::string scenario;
  std::string parameters_json;  // every resolved parameter, canonical JSON
  std::string config_hash;
  std::string snapshots;        // the study's snapshot schedule, "" for none
};

struct PreparedStudy {
  db::StudyRow row;
  std::vector<PreparedPoint> points;
};

// An input error (exit status 2): one message naming the file, the JSON path and the rule.
struct InputError {
  std::string message;
};

// A stored calibration's settings, read again from the text it ran with (its resumed
// settings, else its study's submitted file) against the built-in scenarios; nullopt and *why
// when that text no longer parses or has no calibrate block.
std::optional<studies::Calibration> stored_calibration_settings(const db::CalibrationRow& calibration,
                                                                const db::StudyRow& study, std::string* why);

// Reads and validates the file; nothing is written.
std::variant<PreparedStudy, InputError> prepare_study(const std::string& path,
                                                       const solver::ScenarioRegistry& registry);

// A calibration's box put to the scenarios' checks (Scenario::check) before it starts: the
// start and every corner of the free parameters' box (up to 12 free parameters; beyond, the
// start and each parameter's two ends with the others at their starts), each experiment of
// the targets. A refusal there would end evaluations mid-calibration, so it is refused now:
// the message names the file, the corner's values and the rule. nullopt: none refused.
std::optional<InputError> check_calibration_box(const studies::Study& study, const std::string& path,
                                                const solver::ScenarioRegistry& registry);

struct SubmitReceiptView {
  std::int64_t study_id = 0;
  std::size_t points = 0;
};

// Stores a prepared study; the DbError's message when the store refuses.
std::variant<SubmitReceiptView, InputError> store_study(db::Store& store, const PreparedStudy& study);

}  // namespace demcal::runner
