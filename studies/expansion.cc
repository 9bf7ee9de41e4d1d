#include "studies/expansion.h"

#include <cmath>
#include <cstdint>
#include <map>

#include "studies/sweep_lhs.h"
#include "studies/sweep_sobol.h"

namespace demcal::studies {
namespace {

std::size_t saturating_multiply(std::size_t a, std::size_t b) {
  if (a != 0 && b > SIZE_MAX / a) return SIZE_MAX;
  return a * b;
}

std::size_t block_size(const SweepBlock& block) {
  struct {
    std::size_t operator()(const GridBlock& g) const {
      std::size_t n = 1;
      for (const Axis& a : g.axes) n = saturating_multiply(n, a.values.size());
      return n;
    }
    std::size_t operator()(const ZipBlock& z) const { return z.axes.empty() ? 0 : z.axes.front().values.size(); }
    std::size_t operator()(const LhsBlock& l) const { return l.samples; }
    std::size_t operator()(const SobolBlock& s) const { return s.samples; }
    std::size_t operator()(const OneAtATimeBlock& o) const {
      std::size_t n = 1;
      for (const Axis& a : o.vary) n += a.values.size();
      return n;
    }
  } size;
  return std::visit(size, block);
}

// A unit-cube sample mapped into its range.
double from_unit(const SampleRange& r, double u) {
  double x = r.scale == Scale::Linear ? r.low + u * (r.high - r.low)
                                      : std::exp(std::log(r.low) + u * (std::log(r.high) - std::log(r.low)));
  if (r.integer) x = std::round(x);
  // exp/log can land one ulp outside the range the validator checked.
  return std::min(std::max(x, r.low), r.high);
}

std::vector<ParamMap> sampled(const std::vector<SampleRange>& ranges, const std::vector<std::vector<double>>& unit) {
  std::vector<ParamMap> out;
  out.reserve(unit.size());
  for (const std::vector<double>& u : unit) {
    ParamMap m;
    for (std::size_t d = 0; d < ranges.size(); ++d) m[ranges[d].name] = from_unit(ranges[d], u[d]);
    out.push_back(std::move(m));
  }
  return out;
}

// The parameter maps one block contributes, in its order.
std::vector<ParamMap> block_points(const SweepBlock& block) {
  if (const auto* g = std::get_if<GridBlock>(&block)) {
    std::vector<ParamMap> out{ParamMap{}};
    for (const Axis& a : g->axes) {  // each later axis nests inside: the last varies fastest
      std::vector<ParamMap> next;
      next.reserve(out.size() * a.values.size());
      for (const ParamMap& m : out) {
        for (const ParamValue& v : a.values) {
          ParamMap n = m;
          n[a.name] = v;
          next.push_back(std::move(n));
        }
      }
      out = std::move(next);
    }
    return out;
  }
  if (const auto* z = std::get_if<ZipBlock>(&block)) {
    std::vector<ParamMap> out(block_size(block));
    for (const Axis& a : z->axes) {
      for (std::size_t i = 0; i < out.size(); ++i) out[i][a.name] = a.values[i];
    }
    return out;
  }
  if (const auto* l = std::get_if<LhsBlock>(&block)) {
    return sampled(l->ranges, latin_hypercube(l->samples, l->ranges.size(), l->seed));
  }
  if (const auto* s = std::get_if<SobolBlock>(&block)) {
    return sampled(s->ranges, sobol_points(s->samples, s->ranges.size(), s->scramble, s->seed));
  }
  const auto& o = std::get<OneAtATimeBlock>(block);
  std::vector<ParamMap> out{o.base};
  for (const Axis& a : o.vary) {
    for (const ParamValue& v : a.values) {
      ParamMap m = o.base;
      m[a.name] = v;
      out.push_back(std::move(m));
    }
  }
  return out;
}

}  // namespace

std::size_t count_points(const Study& study) {
  if (study.calibrate) return 0;
  std::size_t n = 1;
  for (const SweepBlock& b : study.sweep) n = saturating_multiply(n, block_size(b));
  if (!study.repeat_seeds.empty()) n = saturating_multiply(n, study.repeat_seeds.size());
  return n;
}

std::vector<Point> expand(const Study& study) {
  std::vector<Point> points;
  if (study.calibrate) return points;
  std::vector<ParamMap> maps{study.parameters};
  for (const SweepBlock& b : study.sweep) {  // the first block varies slowest
    const std::vector<ParamMap> inner = block_points(b);
    std::vector<ParamMap> next;
    next.reserve(maps.size() * inner.size());
    for (const ParamMap& outer : maps) {
      for (const ParamMap& delta : inner) {
        ParamMap m = outer;
        for (const auto& [name, v] : delta) m[name] = v;
        next.push_back(std::move(m));
      }
    }
    maps = std::move(next);
  }
  points.reserve(maps.size() * std::max<std::size_t>(1, study.repeat_seeds.size()));
  auto add = [&](ParamMap m) {
    points.push_back(Point{points.size(), study.scenario, study.preset, std::move(m)});
  };
  for (ParamMap& m : maps) {
    if (study.repeat_seeds.empty()) {
      add(std::move(m));
      continue;
    }
    for (const std::int64_t seed : study.repeat_seeds) {
      ParamMap r = m;
      r["seed"] = static_cast<double>(seed);
      add(std::move(r));
    }
  }
  return points;
}

std::vector<Experiment> calibration_experiments(const Study& study, const std::vector<double>& free_values,
                                                Fidelity fidelity) {
  std::vector<Experiment> experiments;
  if (!study.calibrate) return experiments;
  const Calibration& c = *study.calibrate;
  const CheapFidelity* cheap =
      fidelity == Fidelity::cheap && c.cheap_fidelity ? &*c.cheap_fidelity : nullptr;
  std::map<std::string, std::size_t> by_config;  // canonical form -> experiment index
  auto experiment = [&](const std::string& scenario, std::optional<std::string> preset,
                        const ParamMap& over) -> Experiment& {
    ParamMap m = study.parameters;
    for (const auto& [name, v] : over) m[name] = v;
    if (cheap != nullptr) {
      if (cheap->preset) preset = cheap->preset;
      for (const auto& [name, v] : cheap->parameters) m[name] = v;
    }
    for (std::size_t f = 0; f < c.free.size() && f < free_values.size(); ++f) m[c.free[f].name] = free_values[f];
    const std::string key = canonical_config(scenario, preset, m);
    auto [it, inserted] = by_config.emplace(key, experiments.size());
    if (inserted) experiments.push_back(Experiment{Point{experiments.size(), scenario, preset, std::move(m)}, {}, {}});
    return experiments[it->second];
  };
  for (std::size_t t = 0; t < c.targets.size(); ++t) {
    const Target& target = c.targets[t];
    const auto& refs = target.expression.refs();
    for (std::size_t k = 0; k < refs.size(); ++k) {
      const NamedExperiment* named = nullptr;
      for (const NamedExperiment& e : c.experiments) {
        if (e.name == refs[k].experiment) named = &e;
      }
      Experiment& e = named == nullptr ? experiment(target.scenario, target.preset, target.parameters)
                                       : experiment(named->scenario, named->preset, named->parameters);
      if (e.targets.empty() || e.targets.back() != t) e.targets.push_back(t);
      e.reads.push_back({t, k});
    }
  }
  return experiments;
}

double Target::residual_weight() const { return sigma ? 1.0 / (*sigma * *sigma) : weight.value_or(1.0); }

}  // namespace demcal::studies
