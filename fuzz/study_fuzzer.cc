// libFuzzer target: study file text -> parse_study (syntax, keys, names, units, ranges, sweep
// shapes, point limit, calibrate block) against the real scenario catalog. Every input must
// give either a Study or one StudyError with a non-empty message; an accepted study must also
// survive the things the service does next with it (canonical form, point count, expansion of
// small sweeps, the calibration experiments of its start values). A crash, a sanitizer report,
// a hang (-timeout) or an allocation above -rss_limit_mb / -malloc_limit_mb is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string_view>

#include "runner/scenario_catalog.h"
#include "solver/scenarios/scenario_registry.h"
#include "studies/expansion.h"
#include "studies/study_canonical.h"
#include "studies/study_parser.h"

namespace {

const demcal::studies::Catalog& catalog() {
  static const demcal::studies::Catalog c =
      demcal::runner::catalog_from_registry(demcal::solver::ScenarioRegistry::builtin());
  return c;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "study_fuzzer: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace demcal::studies;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Result<Study> r = parse_study(text, "fuzz.json", catalog());
  if (!r) {
    const std::string m = r.error().message();
    if (r.error().rule.empty()) fail("a refusal without a rule");
    if (m.rfind("fuzz.json", 0) != 0) fail("a refusal that does not name the file");
    if (m.find('\n') != std::string::npos) fail("a refusal of more than one line");
    return 0;
  }
  const Study& study = r.value();
  if (canonical_json(study).empty()) fail("an empty canonical form");
  const std::size_t n = count_points(study);
  if (n > study.limits.max_points) fail("an accepted study above its point limit");
  if (n <= 2000) {
    const std::vector<Point> points = expand(study);
    if (points.size() != n) fail("expand() disagrees with count_points()");
  }
  if (study.calibrate) {
    std::vector<double> start;
    for (const FreeParameter& f : study.calibrate->free) start.push_back(f.start);
    (void)calibration_experiments(study, start);
  }
  return 0;
}
