#include "studies/catalog.h"

#include <algorithm>
#include <numeric>

namespace demcal::studies {

const ParamSpec* ScenarioSpec::find_param(std::string_view param) const {
  for (const ParamSpec& p : params) {
    if (p.name == param) return &p;
  }
  return nullptr;
}

const QuantitySpec* ScenarioSpec::find_result(std::string_view quantity) const {
  for (const QuantitySpec& q : results) {
    if (q.name == quantity) return &q;
  }
  return nullptr;
}

bool ScenarioSpec::has_preset(std::string_view preset) const {
  return std::find(presets.begin(), presets.end(), preset) != presets.end();
}

std::vector<std::string> ScenarioSpec::param_names() const {
  std::vector<std::string> names;
  for (const ParamSpec& p : params) names.push_back(p.name);
  return names;
}

std::vector<std::string> ScenarioSpec::result_names() const {
  std::vector<std::string> names;
  for (const QuantitySpec& q : results) names.push_back(q.name);
  return names;
}

void Catalog::add(ScenarioSpec spec) {
  for (ScenarioSpec& existing : scenarios_) {
    if (existing.name == spec.name) {
      existing = std::move(spec);
      return;
    }
  }
  scenarios_.push_back(std::move(spec));
}

const ScenarioSpec* Catalog::find(std::string_view scenario) const {
  for (const ScenarioSpec& s : scenarios_) {
    if (s.name == scenario) return &s;
  }
  return nullptr;
}

std::vector<std::string> Catalog::names() const {
  std::vector<std::string> names;
  for (const ScenarioSpec& s : scenarios_) names.push_back(s.name);
  return names;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // One row of the Wagner-Fischer table at a time.
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitute});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> nearest_name(std::string_view wanted, const std::vector<std::string>& known) {
  // A third of the length catches transpositions and a dropped letter in long names
  // ("max_strian", "rod_modulous") without suggesting unrelated short names.
  const std::size_t limit = std::max<std::size_t>(2, wanted.size() / 3);
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  for (const std::string& name : known) {
    const std::size_t d = edit_distance(wanted, name);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best;
}

}  // namespace demcal::studies
