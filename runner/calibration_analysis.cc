#include "runner/calibration_analysis.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace demcal::runner {

std::vector<double> stored_best_x(const studies::Calibration& c, const std::string& best_parameters_json) {
  const auto best = nlohmann::json::parse(best_parameters_json, nullptr, false);
  std::vector<double> x;
  for (const auto& f : c.free) {
    const bool ok = best.is_object() && best.contains(f.name) && best[f.name].is_number();
    x.push_back(ok ? best[f.name].get<double>() : std::nan(""));
  }
  return x;
}

StoredAnalysis analyse_history(const studies::Calibration& c, const std::vector<db::EvaluationRow>& history,
                               const std::vector<double>& best_x, const std::string& mapping_text) {
  StoredAnalysis a;
  a.best_simulated.assign(c.targets.size(), std::nan(""));
  const bool multi_fidelity = c.cheap_fidelity.has_value();
  std::vector<SampledEvaluation> samples, cheap_samples;
  std::vector<std::vector<double>> replicate_targets;
  std::vector<double> replicate_objectives;
  const int replicates = c.noise ? c.noise->replicates : 0;
  for (const auto& e : history) {
    const auto p = nlohmann::json::parse(e.parameters_json, nullptr, false);
    const auto r = nlohmann::json::parse(e.residuals_json, nullptr, false);
    SampledEvaluation s;
    for (const auto& f : c.free) s.x.push_back(p.is_object() && p.contains(f.name) ? p[f.name].get<double>() : std::nan(""));
    for (std::size_t t = 0; t < c.targets.size(); ++t) {
      const bool ok = r.is_array() && t < r.size() && r[t].at("simulated").is_number();
      s.simulated.push_back(ok ? r[t].at("simulated").get<double>() : std::nan(""));
    }
    const bool cheap = e.fidelity == "cheap";
    if (s.x == best_x && !cheap) a.best_simulated = s.simulated;
    // The replicates: the first R rows (before schema version 5 rows had no role).
    if (multi_fidelity ? e.role == "noise" : e.iteration < replicates) {
      replicate_targets.push_back(s.simulated);
      replicate_objectives.push_back(e.objective.value_or(std::nan("")));
    }
    (cheap ? cheap_samples : samples).push_back(std::move(s));
  }
  if (replicates > 0) {
    a.noise = summarize_noise(replicate_targets, replicate_objectives);
    a.noise_floor = noise_floor(c, a.noise);
  }
  if (!multi_fidelity) {
    a.sensitivity = estimate_sensitivity(c, samples, best_x);
  } else {
    const auto m = nlohmann::json::parse(mapping_text, nullptr, false);
    std::vector<double> p;
    std::vector<std::vector<double>> b;
    // The cheap point that stands for the best expensive run: its extraction's answer, or,
    // where the mapping stopped at that run before extracting (its targets were met), the
    // coarse optimum z*, which is what the mapping's fixed point p(x*) = z* says it is.
    const char* at = nullptr;
    if (m.is_object() && m.contains("broyden")) {
      for (const char* key : {"extracted_at_best", "coarse_optimum"}) {
        if (at == nullptr && m.contains(key) && m[key].is_object()) at = key;
      }
    }
    if (at != nullptr) {
      for (const auto& f : c.free) p.push_back(m[at].value(f.name, std::nan("")));
      b = m["broyden"].get<std::vector<std::vector<double>>>();
    }
    // The direct phase's Jacobian, where it ran, is the expensive model's own (Broyden's
    // secants of the expensive runs, in sigmas over the scaled box): better than the cheap
    // slopes mapped, which carry the cheap model's noise.
    std::vector<std::vector<double>> jacobian;
    if (m.is_object() && m.contains("expensive_jacobian") && m["expensive_jacobian"].is_array()) {
      jacobian = m["expensive_jacobian"].get<std::vector<std::vector<double>>>();
    }
    bool jacobian_ok = jacobian.size() == c.targets.size() && !jacobian.empty();
    for (const auto& row : jacobian) jacobian_ok = jacobian_ok && row.size() == c.free.size();
    if (jacobian_ok) {
      a.sensitivity.available = true;
      a.sensitivity.samples = static_cast<int>(samples.size());
      for (std::size_t t = 0; t < c.targets.size(); ++t) {
        std::vector<double> slope(c.free.size());
        const double scale = std::sqrt(c.targets[t].residual_weight());
        for (std::size_t i = 0; i < c.free.size(); ++i) slope[i] = jacobian[t][i] / scale;
        a.sensitivity.slope.push_back(slope);
        a.sensitivity.in_sigmas.push_back(jacobian[t]);
      }
      a.slope_source = StoredAnalysis::SlopeSource::expensive_secants;
      a.sensitivity_source = "secant slopes of the expensive runs (the direct phase's Broyden Jacobian, from " +
                             std::to_string(samples.size()) + " expensive runs)";
    } else if (p.size() != c.free.size() || b.size() != c.free.size()) {
      a.sensitivity.reason = "no space mapping stored (the calibration did not finish)";
    } else {
      const Sensitivity cheap = estimate_sensitivity(c, cheap_samples, p);
      a.sensitivity = cheap;
      for (std::size_t t = 0; cheap.available && t < c.targets.size(); ++t) {
        for (std::size_t j = 0; j < c.free.size(); ++j) {
          double slope = 0, in_sigmas = 0;
          for (std::size_t i = 0; i < c.free.size(); ++i) {
            slope += cheap.slope[t][i] * b[i][j];
            in_sigmas += cheap.in_sigmas[t][i] * b[i][j];
          }
          a.sensitivity.slope[t][j] = slope;
          a.sensitivity.in_sigmas[t][j] = in_sigmas;
        }
      }
      a.slope_source = StoredAnalysis::SlopeSource::cheap_through_mapping;
      a.sensitivity_source = std::string("slopes of the cheap model around ") +
                             (std::string(at) == "coarse_optimum" ? "its optimum" : "the parameters extracted at the best run") +
                             ", mapped through the space mapping's Broyden matrix";
    }
  }
  a.uncertainty = estimate_uncertainty(c, a.sensitivity, best_x, a.noise.target_noise);
  return a;
}

}  // namespace demcal::runner
