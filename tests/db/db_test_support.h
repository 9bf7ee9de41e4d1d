#pragma once
// Shared by the db tests: a fresh temporary folder per test, file bytes for the
// "unchanged on refusal" checks, a fake clock, and a small valid study.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "db/store.h"

namespace demcal::db::testing {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("demcal-db-") + std::to_string(::getpid()) + "-" +
                       (info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "x");
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// A clock the test moves by hand: leases expire without sleeping.
struct FakeClock {
  std::shared_ptr<double> now = std::make_shared<double>(1.7e9);
  Clock clock() const {
    auto shared = now;
    return [shared] { return *shared; };
  }
  void advance(double seconds) const { *now += seconds; }
};

inline StudyRow sample_study(const std::string& name = "charpy-max-strain") {
  StudyRow s;
  s.name = name;
  s.scenario = "charpy";
  s.file_name = "studies/" + name + ".json";
  s.submitted_text = "{\"name\": \"" + name + "\"}";
  s.canonical_json = "{\"name\":\"" + name + "\"}";
  s.kind = StudyKind::sweep;
  s.submitted_by = "tester";
  s.host = "testhost";
  return s;
}

inline std::vector<NewPoint> sample_points(int n, const std::string& hash_prefix = "h") {
  std::vector<NewPoint> points;
  for (int i = 0; i < n; ++i) {
    NewPoint p;
    p.idx = i;
    p.parameters_json = "{\"max_strain\":" + std::to_string(0.07 + 0.01 * i) + ",\"rod_modulus\":5.31e10}";
    p.config_hash = hash_prefix + std::to_string(i);
    points.push_back(p);
  }
  return points;
}

inline Store open_store(const std::string& path, const FakeClock* clock = nullptr, StoreOptions options = {}) {
  if (clock != nullptr) options.clock = clock->clock();
  Result<Store> store = Store::open(path, options);
  EXPECT_TRUE(store.ok()) << (store.ok() ? "" : store.error().message);
  return std::move(store).value();
}

inline Provenance sample_provenance() {
  Provenance p;
  p.demcal_version = "0.1.0";
  p.git_commit = "abc123";
  p.solver_settings_json = "{\"dt\":1e-7}";
  p.host = "testhost";
  p.wall_time_s = 1.5;
  p.particle_count = 1000;
  p.rod_count = 6000;
  p.dt = 1e-7;
  p.steps = 20000;
  p.energy_error = 1e-4;
  p.stop_reason = "end time reached";
  return p;
}

}  // namespace demcal::db::testing
