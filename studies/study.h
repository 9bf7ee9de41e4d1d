#pragma once
// A validated study: what a study file says, resolved to SI numbers and checked against a
// Catalog. parse_study (study_parser.h) is the only way to make one that expand() may trust.
// docs/study-format.md describes the file format key by key.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "studies/param_value.h"
#include "studies/target_expression.h"

namespace demcal::studies {

enum class Scale { Linear, Log };

// One swept parameter and its values, in file order (grid from/to/steps already expanded).
struct Axis {
  std::string name;
  std::vector<ParamValue> values;
};

// Cartesian product of the axes; the last axis varies fastest.
struct GridBlock {
  std::vector<Axis> axes;
};

// Axes of equal length taken together: point i takes values[i] of every axis.
struct ZipBlock {
  std::vector<Axis> axes;
};

// A sampled parameter: [low, high] in the declared unit, sampled uniformly in the value
// (Linear) or in its logarithm (Log). Integer parameters are rounded to the nearest integer.
struct SampleRange {
  std::string name;
  double low = 0.0;
  double high = 0.0;
  Scale scale = Scale::Linear;
  bool integer = false;
};

// Latin hypercube: `samples` points, one per stratum in every dimension (sweep_lhs.h).
struct LhsBlock {
  std::size_t samples = 0;
  std::uint64_t seed = 0;
  std::vector<SampleRange> ranges;
};

// Sobol' sequence with Joe-Kuo direction numbers, from its first point (the origin) on;
// `scramble` applies a random digital shift drawn from `seed` (sweep_sobol.h).
struct SobolBlock {
  std::size_t samples = 0;
  std::uint64_t seed = 0;
  bool scramble = false;
  std::vector<SampleRange> ranges;
};

// Dakota's centred parameter study: the base point, then each parameter of `vary` alone at
// its values (base excluded), the others held at base. `base` holds a value for every name
// in `vary` (from the block's "base" or else the study's "parameters").
struct OneAtATimeBlock {
  ParamMap base;
  std::vector<Axis> vary;
};

using SweepBlock = std::variant<GridBlock, ZipBlock, LhsBlock, SobolBlock, OneAtATimeBlock>;

// ---- calibrate (issue 6) ----------------------------------------------------------------

// A parameter the optimizer moves, in its declared unit. The optimizer works on the scaled
// variable: (x - min) / (max - min) for Linear, log(x / min) / log(max / min) for Log.
struct FreeParameter {
  std::string name;
  double min = 0.0;
  double max = 0.0;
  double start = 0.0;  // min <= start <= max
  Scale scale = Scale::Linear;
};

// One measurement of a replicated target as the file gives it (value and sigma in the
// target's unit; sigma absent when the file states none).
struct Replicate {
  double value = 0.0;
  std::optional<double> sigma;
};

// A named experiment of a calibration, which a target's quantity reads as "result@name":
// `scenario` (default: the study's) at `preset` (default: the study's) with the study's
// parameters, then `parameters` over them, then the free parameters over all.
struct NamedExperiment {
  std::string name;
  std::string scenario;
  std::optional<std::string> preset;
  ParamMap parameters;
};

// One measured quantity. Its `quantity` is a result name or an expression of results
// (target_expression.h): a bare name reads the target's own experiment, which is `scenario`
// (default: the study's) at `preset` (default: the study's) with the study's parameters, then
// `parameters` over them, then the free parameters over all; "name@exp" reads the named
// experiment `exp` of Calibration::experiments.
struct Target {
  std::string quantity;  // as written: "absorbed_energy", "passive_force / cutting_force"
  TargetExpression expression;         // parsed from quantity
  std::vector<std::string> ref_units;  // the declared unit of each expression.refs() entry
  std::string unit;      // the quantity's unit (value and sigma are in it); "" dimensionless
  double value = 0.0;    // the measured value; for replicates, their combination (below)
  std::optional<double> sigma;   // exactly one of sigma and weight is set; sigma > 0
  std::optional<double> weight;  // weight > 0
  // Replicate measurements, when `value` was a list: value and sigma above are their
  // combination (docs/study-format.md, "Replicates"): the inverse-variance weighted mean when
  // every replicate has a sigma, else the plain mean; sigma^2 = 1 / sum(1 / sigma_i^2) + S^2,
  // with S the replicates' sample standard deviation (their scatter beyond what the stated
  // sigmas explain is kept whole: a simulation is one more replicate, not their mean); S
  // alone when none has a sigma.
  std::vector<Replicate> replicates;
  std::string scenario;
  std::optional<std::string> preset;
  ParamMap parameters;
  std::string note;  // free text, e.g. where the measured value comes from

  // The factor of this target's squared residual in the objective: 1/sigma^2 or weight.
  [[nodiscard]] double residual_weight() const;
};

// The simulation's own noise, estimated before the optimizer starts: `replicates` runs at the
// first start's point, each moved by k * perturbation (k = 0 .. replicates - 1) in every scaled
// variable. A chaotic contact problem answers such a tiny move with its full run-to-run
// scatter (one ulp of depth of cut moves a paper cutting force by 0.6 %), so the replicates'
// spread is that scatter. It is reported per target, it stops the optimizer once a step
// improves the objective by less than the objective's own spread (NLopt's ftol_abs), and it
// widens each target's sigma in the parameters' uncertainty (sigma^2 + sigma_sim^2).
struct NoiseEstimate {
  int replicates = 0;          // 2 .. 64
  double perturbation = 1e-9;  // in the scaled variables (a share of each parameter's box), (0, 1e-3]
};

// Which of a multi-fidelity calibration's two models an experiment runs on: `expensive` is the
// study's own configuration (every single-fidelity calibration runs on it), `cheap` the same
// experiments with CheapFidelity laid over them.
enum class Fidelity { expensive, cheap };

// The cheap model of a multi-fidelity calibration (calibrate.cheap_fidelity): every experiment
// (each target's own and each named one) with `preset` instead of its own, when given, and
// `parameters` over its own parameters (the free parameters over all, as always). E.g. the
// quick preset beside the paper one, or the same preset at a coarser particle_radius.
struct CheapFidelity {
  std::optional<std::string> preset;
  ParamMap parameters;
  std::string note;  // free text
  // How the expensive runs correct the cheap model (runner/calibration_space_mapping.h):
  // space_mapping: aggressive space mapping, a parameter extraction on cheap runs after each
  // expensive run, then the direct phase if the extraction stalls; direct: the direct phase
  // from the coarse optimum on (Gauss-Newton on the expensive residuals with the cheap
  // Jacobian, corrected by Broyden), no extraction: for several parameters, where each
  // extraction is a search of its own, or for a cheap model too unlike the expensive one.
  enum class Correction { space_mapping, direct };
  Correction correction = Correction::space_mapping;
};

// The optimizer's settings; field names and meanings follow NLopt's (runner/ maps them).
struct Calibration {
  std::vector<FreeParameter> free;  // file order = the optimizer's variable order
  std::vector<Target> targets;      // file order
  std::vector<NamedExperiment> experiments;  // file order; what "result@name" reads
  std::string algorithm;            // an NLopt name, "LN_BOBYQA" (nlopt_algorithms.h)
  std::optional<std::string> local_algorithm;  // for G_MLSL*, *AUGLAG*: a local LN_* name
  int max_evaluations = 100;              // nlopt set_maxeval; default 100
  std::optional<double> max_time;         // seconds, nlopt set_maxtime
  std::optional<double> f_tolerance;      // relative, nlopt set_ftol_rel
  std::optional<double> x_tolerance;      // relative on the scaled variables, set_xtol_rel
  std::optional<double> stop_value;       // nlopt set_stopval (objective <= it stops)
  std::optional<int> population;          // nlopt set_population (CRS2, ISRES, ESCH, MLSL)
  std::uint64_t seed = 1;                 // nlopt::srand; default 1 so reruns repeat
  // Independent local optimizations (multi-start): start 0 from the declared starts, starts
  // 1..K-1 from scrambled Sobol' points of the scaled box (seeded by `seed`). Each start has
  // its own budget (max_evaluations, max_time, tolerances apply per start); the starts'
  // evaluations run together, one per live start per round. Local algorithms only.
  int starts = 1;
  std::optional<NoiseEstimate> noise;  // absent: no replicates, no noise-aware stop
  // Multi-fidelity (aggressive space mapping, runner/calibration_space_mapping.h): set, the
  // NLopt search (algorithm, max_evaluations, tolerances) runs on the cheap model, and at most
  // `max_expensive_evaluations` runs of the study's own configuration correct its bias.
  std::optional<CheapFidelity> cheap_fidelity;
  int max_expensive_evaluations = 10;  // 1 .. kMaxExpensiveEvaluations; only with cheap_fidelity
};

inline constexpr int kMaxExpensiveEvaluations = 1000;

inline constexpr int kMaxCalibrationStarts = 64;
inline constexpr int kMaxNoiseReplicates = 64;

// ---- the study --------------------------------------------------------------------------

struct Limits {
  std::size_t max_points = 100000;  // a sweep expanding to more points is refused
};
// Bounds no study file can raise (docs/reliability.md, Limits): limits.max_points above
// kMaxPointsCeiling is refused (a million points expand to some 1 GiB and as many rows), and
// load_study refuses a file larger than kMaxStudyFileBytes before reading it.
inline constexpr std::size_t kMaxPointsCeiling = 1000000;
inline constexpr std::size_t kMaxStudyFileBytes = 16u << 20;

struct Study {
  std::string file;         // the name messages use (as given to parse_study)
  std::string name;
  std::string description;  // optional free text
  std::string scenario;
  std::optional<std::string> preset;  // one of the scenario's presets; parameters override it
  ParamMap parameters;                // fixed values, declared unit

  // Sweep blocks, combined as their Cartesian product (the first block varies slowest).
  // Empty with no calibrate: the study is the single point `parameters`.
  std::vector<SweepBlock> sweep;
  // Seeds each swept point runs with (the `seed` parameter), innermost; empty: no repeat.
  std::vector<std::int64_t> repeat_seeds;
  std::optional<Calibration> calibrate;  // set: no sweep, no repeat
  Limits limits;
  // Snapshot frames of every point (issue 8): "every=N" (steps) or "frames=N"; empty: none.
  // An output option: not a parameter and not part of any config hash.
  std::string snapshots;

  std::size_t point_count = 0;  // what expand() produces; 0 for a calibration
};

}  // namespace demcal::studies
