#include "runner/calibration_noise.h"

#include <cmath>

#include "runner/calibration_driver.h"

namespace demcal::runner {

std::vector<double> noise_replicate_point(const studies::Calibration& settings, const std::vector<double>& u0, int k) {
  const double step = settings.noise ? settings.noise->perturbation * k : 0.0;
  std::vector<double> x(settings.free.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = u0[i] + step <= 1.0 ? u0[i] + step : u0[i] - step;
    x[i] = from_scaled(settings.free[i], u);
  }
  return x;
}

namespace {

std::optional<double> sample_deviation(const std::vector<double>& v) {
  double sum = 0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) sum += x, ++n;
  }
  if (n < 2) return std::nullopt;
  const double mean = sum / n;
  double ss = 0;
  for (double x : v) {
    if (std::isfinite(x)) ss += (x - mean) * (x - mean);
  }
  return std::sqrt(ss / (n - 1));
}

}  // namespace

NoiseSummary summarize_noise(const std::vector<std::vector<double>>& simulated, const std::vector<double>& objectives) {
  NoiseSummary s;
  // A replicate counts when its objective is finite (every target simulated).
  std::vector<std::size_t> ok;
  for (std::size_t r = 0; r < objectives.size() && r < simulated.size(); ++r) {
    if (std::isfinite(objectives[r])) ok.push_back(r);
  }
  s.replicates = static_cast<int>(ok.size());
  if (ok.size() < 2) return s;
  const std::size_t targets = simulated[ok[0]].size();
  for (std::size_t t = 0; t < targets; ++t) {
    std::vector<double> v;
    for (std::size_t r : ok) v.push_back(t < simulated[r].size() ? simulated[r][t] : std::nan(""));
    s.target_noise.push_back(sample_deviation(v).value_or(std::nan("")));
  }
  std::vector<double> f;
  for (std::size_t r : ok) f.push_back(objectives[r]);
  s.objective_noise = sample_deviation(f);
  return s;
}

double noise_floor(const studies::Calibration& settings, const NoiseSummary& noise) {
  bool per_target = noise.target_noise.size() == settings.targets.size() && !settings.targets.empty();
  double floor = 0;
  for (std::size_t t = 0; per_target && t < settings.targets.size(); ++t) {
    per_target = std::isfinite(noise.target_noise[t]);
    if (per_target) floor += settings.targets[t].residual_weight() * noise.target_noise[t] * noise.target_noise[t];
  }
  return per_target ? floor : noise.objective_noise.value_or(0.0);
}

}  // namespace demcal::runner
