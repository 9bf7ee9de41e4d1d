// `demcal calibrate` on the quick Charpy preset (issue 6): it meets the measured 6.99 J to 1%,
// and a rerun with unchanged settings replays every evaluation from the cache.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

// stdout and stderr come together: the JSON summary is the last line (progress goes before it).
nlohmann::json last_json_object(const std::string& text) {
  std::string t = text;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return nlohmann::json::parse(t.substr(t.rfind('\n') + 1));
}

TEST(CalibrateCommand, QuickCharpyMeetsTheMeasuredEnergyAndARerunCostsNoSimulation) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_calibrate_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "cal.db").string();
  const std::string study = std::string(DEMCAL_SOURCE_DIR) + "/studies/examples/charpy-energy-quick.json";

  auto first = run_demcal("calibrate " + study + " --format json --db " + db);
  ASSERT_EQ(first.exit_status, 0) << first.output;
  const auto a = last_json_object(first.output);
  const double energy = a.at("results").at("absorbed_energy");
  EXPECT_NEAR(energy, 6.99, 0.07) << first.output;
  EXPECT_LE(a.at("evaluations").get<int>(), 30);
  EXPECT_GT(a.at("simulations").get<int>(), 0);

  auto rerun = run_demcal("calibrate --rerun " + std::to_string(a.at("calibration").get<int>()) +
                          " --format json --db " + db);
  ASSERT_EQ(rerun.exit_status, 0) << rerun.output;
  const auto b = last_json_object(rerun.output);
  EXPECT_EQ(b.at("simulations"), 0) << "a rerun with unchanged settings must come from the cache";
  EXPECT_EQ(b.at("evaluations"), a.at("evaluations"));
  EXPECT_EQ(b.at("best"), a.at("best")) << "bit-identical best parameters";
  EXPECT_NE(b.at("calibration"), a.at("calibration"));

  auto list = run_demcal("calibrations --format json --db " + db);
  EXPECT_EQ(nlohmann::json::parse(list.output).size(), 2u) << list.output;
  auto history = run_demcal("calibration 1 --format csv --db " + db);
  EXPECT_EQ(history.exit_status, 0);
  EXPECT_NE(history.output.find("simulated_absorbed_energy"), std::string::npos) << history.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace demcal
