// How the commands write numbers (Digits): 6 significant digits where people read them,
// every digit where programs read them, and print_table choosing by --format.
#include "runner/command_support.h"

#include <gtest/gtest.h>
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>

#include <charconv>
#include <nlohmann/json.hpp>
#include <sstream>

namespace demcal::runner {
namespace {

TEST(NumberText, ShownHasSixSignificantDigits) {
  EXPECT_EQ(number_text(34.255909613505544, Digits::shown), "34.2559");
  EXPECT_EQ(number_text(5.31e10, Digits::shown), "5.31e+10");
  EXPECT_EQ(number_text(1.2345678e-7, Digits::shown), "1.23457e-07");
  EXPECT_EQ(number_text(0.0004, Digits::shown), "0.0004");
  EXPECT_EQ(number_text(2.0, Digits::shown), "2");
  EXPECT_EQ(number_text(-0.070000000000000007, Digits::shown), "-0.07");
}

TEST(NumberText, ExactReadsBackAsTheSameDouble) {
  for (const double v : {34.255909613505544, 0.1 + 0.2, 5.31e10, 1.2345678901234567e-7, -6.99}) {
    const std::string text = number_text(v, Digits::exact);
    double back = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(back, v) << text;
  }
  EXPECT_EQ(number_text(34.255909613505544, Digits::exact), "34.255909613505544");
}

Table one_row() {
  return Table{{"point", "mean_cutting_force", "seed", "state"},
               {{std::int64_t{7}, 34.255909613505544, std::int64_t{123456789}, std::string("done")}},
               {}};
}

std::string printed(const Table& table, const std::string& format) {
  std::ostringstream out;
  print_table(out, table, format);
  return out.str();
}

TEST(PrintTable, TextTableShowsSixSignificantDigitsAndWholeIntegers) {
  EXPECT_EQ(printed(one_row(), "table"),
            "point  mean_cutting_force  seed       state\n"
            "7      34.2559             123456789  done\n");
}

TEST(PrintTable, CsvKeepsEveryDigit) {
  EXPECT_EQ(printed(one_row(), "csv"), "point,mean_cutting_force,seed,state\n7,34.255909613505544,123456789,done\n");
}

TEST(PrintTable, JsonKeepsEveryDigit) {
  const auto rows = nlohmann::json::parse(printed(one_row(), "json"));
  EXPECT_EQ(rows.at(0).at("mean_cutting_force").get<double>(), 34.255909613505544);
  EXPECT_TRUE(rows.at(0).at("seed").is_number_integer());
}

TEST(ShownParameters, WritesNameValuePairsToSixDigits) {
  EXPECT_EQ(shown_parameters(R"({"max_strain":0.082345234567,"seed":123456789,"packing":"fcc"})"),
            "max_strain=0.0823452 packing=\"fcc\" seed=123456789");
  EXPECT_EQ(shown_parameters(""), "");  // a calibration without a best yet
}

TEST(CurrentUser, WithoutUserTheAccountsNameNotUnknown) {
  // Cron jobs and containers often run without $USER: the submitter is still named.
  const char* saved = std::getenv("USER");
  const std::string keep = saved != nullptr ? saved : "";
  ::unsetenv("USER");
  const passwd* account = ::getpwuid(::getuid());
  ASSERT_NE(account, nullptr);
  EXPECT_EQ(current_user(), account->pw_name);
  ::setenv("USER", "someone", 1);
  EXPECT_EQ(current_user(), "someone");
  if (saved != nullptr) ::setenv("USER", keep.c_str(), 1);
  else ::unsetenv("USER");
}

}  // namespace
}  // namespace demcal::runner
