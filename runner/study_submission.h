#pragma once
// `demcal submit`: a study file is loaded, validated against the registered scenarios,
// expanded, and every point resolved (defaults < preset < the point's values); only then is
// anything written, in one transaction. A refused study leaves the database as it was.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "db/store.h"
#include "solver/scenarios/scenario_registry.h"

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

// Reads and validates the file; nothing is written.
std::variant<PreparedStudy, InputError> prepare_study(const std::string& path,
                                                       const solver::ScenarioRegistry& registry);

struct SubmitReceiptView {
  std::int64_t study_id = 0;
  std::size_t points = 0;
};

// Stores a prepared study; the DbError's message when the store refuses.
std::variant<SubmitReceiptView, InputError> store_study(db::Store& store, const PreparedStudy& study);

}  // namespace demcal::runner
