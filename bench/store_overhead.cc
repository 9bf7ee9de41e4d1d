// Store overhead per point outside the solver: claim + write a small series file (fsync,
// rename) + complete with 10 scalars and provenance, for 1,000 points of one study on the
// local disk. Prints ms per point and the split; asserts nothing (issue 5: target < 5 ms).
//
//   build/<dir>/bench/store_overhead [folder] [points]     (default: $TMPDIR, 1000)
//
// Runs three times: with both flushes of write_series_file (file and folder: safe against
// power loss, the default), with the file flush only, and with none (enough against kill -9),
// because on a virtual disk a flush alone can cost more than the whole target.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "db/series_file.h"
#include "db/store.h"

namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

demcal::db::Series small_series(std::int64_t seed) {
  demcal::db::Series s;
  s.name = "force";
  demcal::db::SeriesColumn time{"time", "s", {}}, fx{"force_x", "N", {}}, fy{"force_y", "N", {}};
  for (int i = 0; i < 200; ++i) {
    time.values.push_back(1e-6 * i);
    fx.values.push_back(std::sin(0.01 * i + static_cast<double>(seed)));
    fy.values.push_back(std::cos(0.01 * i));
  }
  s.columns = {time, fx, fy};
  return s;
}

}  // namespace

namespace db = demcal::db;

int run(const std::filesystem::path& base, int n, const db::SeriesWriteOptions& sync, const char* label) {
  const std::filesystem::path dir = base / ("demcal-store-overhead-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "demcal.db").string();

  db::Result<db::Store> opened = db::Store::open(path);
  if (!opened) {
    std::fprintf(stderr, "%s\n", opened.error().message.c_str());
    return 1;
  }
  db::Store& store = *opened;
  db::StudyRow study;
  study.name = "overhead";
  study.scenario = "noop";
  study.file_name = "overhead.json";
  study.submitted_text = study.canonical_json = "{}";
  std::vector<db::NewPoint> points;
  for (int i = 0; i < n; ++i) {
    points.push_back({i, "{\"x\":" + std::to_string(i) + ",\"y\":2.5}", "hash-" + std::to_string(i), "", ""});
  }
  const auto t_submit = Clock::now();
  db::Result<db::SubmitReceipt> receipt = store.submit_study(study, points);
  if (!receipt) {
    std::fprintf(stderr, "%s\n", receipt.error().message.c_str());
    return 1;
  }
  const double submit_ms = ms(Clock::now() - t_submit);

  const db::WorkerId me = db::WorkerId::current();
  db::Provenance provenance;
  provenance.demcal_version = "bench";
  provenance.git_commit = "bench";
  provenance.solver_settings_json = "{}";
  provenance.host = me.host;
  Clock::duration claim_t{}, series_t{}, complete_t{};
  const auto start = Clock::now();
  for (int i = 0; i < n; ++i) {
    auto t0 = Clock::now();
    db::Result<std::optional<db::PointRow>> claimed = store.claim_next(me, 300);
    if (!claimed || !claimed->has_value()) {
      std::fprintf(stderr, "claim failed at %d\n", i);
      return 1;
    }
    const db::PointRow& p = **claimed;
    auto t1 = Clock::now();
    const std::string series_path = store.series_path_for(p.study_id, p.id).value();
    if (db::Status w = db::write_series_file(series_path, {small_series(p.id)}, sync); !w) {
      std::fprintf(stderr, "%s\n", w.error().message.c_str());
      return 1;
    }
    auto t2 = Clock::now();
    std::vector<db::ResultValue> results;
    for (int r = 0; r < 10; ++r) results.push_back({"result_" + std::to_string(r), 0.5 * r + i, "J"});
    if (db::Status c = store.complete(p.id, me, results, provenance, series_path); !c) {
      std::fprintf(stderr, "%s\n", c.error().message.c_str());
      return 1;
    }
    auto t3 = Clock::now();
    claim_t += t1 - t0;
    series_t += t2 - t1;
    complete_t += t3 - t2;
  }
  const double total_ms = ms(Clock::now() - start);
  std::printf("store overhead, %d points (claim + series file + complete with 10 scalars), %s:\n", n, label);
  std::printf("  %.3f ms per point  (claim %.3f, series file %.3f, complete %.3f)\n", total_ms / n,
              ms(claim_t) / n, ms(series_t) / n, ms(complete_t) / n);
  std::printf("  submit of %d points: %.1f ms; database at %s\n", n, submit_ms, path.c_str());
  const db::Result<std::string> check = store.integrity_check();
  std::printf("  integrity_check: %s\n", check ? check->c_str() : check.error().message.c_str());
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return 0;
}

int main(int argc, char** argv) {
  const std::filesystem::path base = argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::temp_directory_path();
  const int n = argc > 2 ? std::atoi(argv[2]) : 1000;
  int rc = run(base, n, {true, true, {}}, "file and folder flushed (default)");
  rc |= run(base, n, {true, false, {}}, "file flushed only");
  rc |= run(base, n, {false, false, {}}, "no flush");
  return rc;
}
