#pragma once
// From a validated Study to its Points (sweeps) or to one evaluation's experiments
// (calibrations). Deterministic: the same study gives the same points in the same order on
// every machine (no std:: distributions, whose output the standard leaves open).
#include <cstddef>
#include <vector>

#include "studies/point.h"
#include "studies/study.h"

namespace demcal::studies {

// Points a sweep study expands to, saturating at SIZE_MAX; 0 for a calibration.
std::size_t count_points(const Study& study);

// Every point of a sweep study, index 0..n-1: the product of the sweep blocks (first block
// slowest), each point then repeated with every seed of repeat_seeds (innermost). A study
// without sweep gives the one point `parameters`. A calibration gives no points.
// Precondition: `study` came from parse_study (which checked the limit).
std::vector<Point> expand(const Study& study);

// One result an experiment gives a target: expression ref `ref` of target `target`.
struct TargetRead {
  std::size_t target = 0;  // index into calibrate->targets
  std::size_t ref = 0;     // index into that target's expression.refs()
  bool operator==(const TargetRead&) const = default;
};

// One experiment of a calibration evaluation, the targets it measures and the results they
// read from it.
struct Experiment {
  Point point;                       // index = position in the returned list
  std::vector<std::size_t> targets;  // indices into calibrate->targets, each once, ascending
  std::vector<TargetRead> reads;     // in target order, then ref order
};

// The experiments one objective evaluation runs at `free_values` (one per FreeParameter, in
// calibrate->free order, declared unit): every result a target reads comes from its own
// experiment (a bare name) or a named one (name@experiment), and reads of the same scenario,
// preset and parameters share one experiment. Precondition: study.calibrate is set and
// free_values.size() == calibrate->free.size().
// With Fidelity::cheap (calibrate->cheap_fidelity set), every experiment takes the cheap
// fidelity's preset, when it names one, and its parameters over the experiment's own.
std::vector<Experiment> calibration_experiments(const Study& study, const std::vector<double>& free_values,
                                                Fidelity fidelity = Fidelity::expensive);

}  // namespace demcal::studies
