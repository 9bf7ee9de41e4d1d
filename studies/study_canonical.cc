#include "studies/study_canonical.h"

#include <map>
#include <vector>

#include "studies/json_text.h"
#include "studies/point.h"

namespace demcal::studies {
namespace {

// Members already in their canonical text; std::map sorts the keys.
using Members = std::map<std::string, std::string>;

std::string object(const Members& members) {
  std::string text = "{";
  for (const auto& [key, value] : members) {
    if (text.size() > 1) text += ',';
    text += json_quote(key) + ":" + value;
  }
  return text + "}";
}

template <class T, class F>
std::string list(const std::vector<T>& items, F&& to_text) {
  std::string text = "[";
  for (const T& item : items) {
    if (text.size() > 1) text += ',';
    text += to_text(item);
  }
  return text + "]";
}

std::string scale(Scale s) { return s == Scale::Log ? "\"log\"" : "\"linear\""; }

std::string axes(const std::vector<Axis>& a) {
  return list(a, [](const Axis& axis) {
    return object({{"name", json_quote(axis.name)}, {"values", list(axis.values, to_canonical_text)}});
  });
}

std::string ranges(const std::vector<SampleRange>& r) {
  return list(r, [](const SampleRange& range) {
    return object({{"high", format_number(range.high)},
                   {"low", format_number(range.low)},
                   {"name", json_quote(range.name)},
                   {"scale", scale(range.scale)}});
  });
}

std::string block(const SweepBlock& b) {
  if (const auto* g = std::get_if<GridBlock>(&b)) return object({{"grid", object({{"axes", axes(g->axes)}})}});
  if (const auto* z = std::get_if<ZipBlock>(&b)) return object({{"zip", object({{"axes", axes(z->axes)}})}});
  if (const auto* l = std::get_if<LhsBlock>(&b)) {
    return object({{"lhs", object({{"ranges", ranges(l->ranges)},
                                   {"samples", std::to_string(l->samples)},
                                   {"seed", std::to_string(l->seed)}})}});
  }
  if (const auto* s = std::get_if<SobolBlock>(&b)) {
    return object({{"sobol", object({{"ranges", ranges(s->ranges)},
                                     {"samples", std::to_string(s->samples)},
                                     {"scramble", s->scramble ? "true" : "false"},
                                     {"seed", std::to_string(s->seed)}})}});
  }
  const auto& o = std::get<OneAtATimeBlock>(b);
  return object({{"one_at_a_time", object({{"base", canonical_json(o.base)}, {"vary", axes(o.vary)}})}});
}

std::string calibration(const Calibration& c) {
  Members m;
  m["free"] = list(c.free, [](const FreeParameter& f) {
    return object({{"max", format_number(f.max)},
                   {"min", format_number(f.min)},
                   {"name", json_quote(f.name)},
                   {"scale", scale(f.scale)},
                   {"start", format_number(f.start)}});
  });
  m["targets"] = list(c.targets, [](const Target& t) {
    Members tm{{"parameters", canonical_json(t.parameters)},
               {"quantity", json_quote(t.quantity)},
               {"scenario", json_quote(t.scenario)},
               {"unit", json_quote(t.unit)},
               {"value", format_number(t.value)}};
    if (t.preset) tm["preset"] = json_quote(*t.preset);
    if (t.sigma) tm["sigma"] = format_number(*t.sigma);
    if (t.weight) tm["weight"] = format_number(*t.weight);
    if (!t.note.empty()) tm["note"] = json_quote(t.note);
    if (!t.replicates.empty()) {
      tm["replicates"] = list(t.replicates, [](const Replicate& r) {
        Members rm{{"value", format_number(r.value)}};
        if (r.sigma) rm["sigma"] = format_number(*r.sigma);
        return object(rm);
      });
    }
    return object(tm);
  });
  if (!c.experiments.empty()) {  // absent without named experiments: older canonical texts stay
    m["experiments"] = list(c.experiments, [](const NamedExperiment& e) {
      Members em{{"name", json_quote(e.name)}, {"parameters", canonical_json(e.parameters)}, {"scenario", json_quote(e.scenario)}};
      if (e.preset) em["preset"] = json_quote(*e.preset);
      return object(em);
    });
  }
  m["algorithm"] = json_quote(c.algorithm);
  if (c.local_algorithm) m["local_algorithm"] = json_quote(*c.local_algorithm);
  m["max_evaluations"] = std::to_string(c.max_evaluations);
  if (c.max_time) m["max_time"] = format_number(*c.max_time);
  if (c.f_tolerance) m["f_tolerance"] = format_number(*c.f_tolerance);
  if (c.x_tolerance) m["x_tolerance"] = format_number(*c.x_tolerance);
  if (c.stop_value) m["stop_value"] = format_number(*c.stop_value);
  if (c.population) m["population"] = std::to_string(*c.population);
  m["seed"] = std::to_string(c.seed);
  if (c.starts != 1) m["starts"] = std::to_string(c.starts);  // absent for one start: older canonical texts stay
  if (c.noise) {
    m["noise"] = object({{"perturbation", format_number(c.noise->perturbation)},
                         {"replicates", std::to_string(c.noise->replicates)}});
  }
  if (c.cheap_fidelity) {  // absent for a single fidelity: older canonical texts stay
    Members fm{{"parameters", canonical_json(c.cheap_fidelity->parameters)}};
    if (c.cheap_fidelity->preset) fm["preset"] = json_quote(*c.cheap_fidelity->preset);
    if (!c.cheap_fidelity->note.empty()) fm["note"] = json_quote(c.cheap_fidelity->note);
    // Only where it is not the default: the canonical texts (and so the study hashes) of
    // calibrations stored before the choice existed stay as they were.
    if (c.cheap_fidelity->correction == CheapFidelity::Correction::direct) fm["correction"] = json_quote("direct");
    m["cheap_fidelity"] = object(fm);
    m["max_expensive_evaluations"] = std::to_string(c.max_expensive_evaluations);
  }
  return object(m);
}

}  // namespace

std::string canonical_json(const Study& study) {
  Members m;
  m["name"] = json_quote(study.name);
  if (!study.description.empty()) m["description"] = json_quote(study.description);
  m["scenario"] = json_quote(study.scenario);
  if (study.preset) m["preset"] = json_quote(*study.preset);
  m["parameters"] = canonical_json(study.parameters);
  m["limits"] = object({{"max_points", std::to_string(study.limits.max_points)}});
  if (study.calibrate) {
    m["calibrate"] = calibration(*study.calibrate);
  } else {
    m["sweep"] = list(study.sweep, block);
    if (!study.repeat_seeds.empty()) {
      m["repeat_seeds"] = list(study.repeat_seeds, [](std::int64_t s) { return std::to_string(s); });
    }
  }
  return object(m);
}

}  // namespace demcal::studies
