// Issue 21, part 2: every example in a command's --help and in the docs' shell blocks runs in a
// test. The examples are read from the built binary's --help texts (every subcommand that
// `demcal --help` lists) and from the shell blocks of README.md's "Using it" and "Looking at
// results" and of docs/schema.md and docs/study-format.md, then each runs as written, through
// /bin/sh with `demcal` on the PATH, in a fresh copy of one fixture database, so a help or a
// page that names an id, a series or a result that does not exist fails here. A new example is
// picked up on its own: it runs, or it is one of the allow-listed ones below with its reason.
//
// The fixture holds what the examples' ids need, from the cheapest quick runs:
//   study 1: a cutting sweep of one quick point (point 1) with snapshots (depth_of_cut, rake_angle)
//   study 2: ten tensile points cut short by end_time (points 2..11)
//   study 3: the cutting study again: point 12, a quick cutting point (its results and series
//            copied from point 1), with snapshots for `export 12 --vtk`
//   calibration 1 (study 4): a tensile calibration of rod_modulus that stops at its first
//            evaluation (stop_value), and calibration 2: its rerun (in the same study)
// and the files the examples submit (study.json, my-study.json) beside `studies`, a link to the
// source tree's studies/ folder, so `studies/examples/...` resolves in the example's folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;
using testing::run_demcal;

// The examples that cannot run as written in a test, with the reason. Keys are the command as
// written (a --help line without its trailing "(...)" note; a docs line without its comment).
const std::map<std::string, std::string>& help_allow_list() {
  static const std::map<std::string, std::string> list = {
      {"demcal work --db /data/studies.db --jobs 16",
       "a batch service that waits for submissions until stopped, on a path outside the test "
       "(tests/cli/work_command_test.cc runs work)"},
      {"mpirun -np 9 demcal run --mpi --study 1",
       "needs mpirun and an MPI build with 9 ranks (tests/mpi/ runs run --mpi where MPI is built)"},
      {"mpirun -np 5 demcal calibrate --mpi studies/examples/charpy-plus-cutting.json",
       "needs mpirun and an MPI build, and calibrates quick Charpy and cutting points for minutes"},
      {"demcal calibrate studies/examples/charpy-energy-quick.json",
       "the quick Charpy calibration takes about 60 s (tests/cli/calibrate_command_test.cc and "
       "scripts/run-example.sh run it)"},
  };
  return list;
}

const std::map<std::string, std::string>& docs_allow_list() {
  static const std::map<std::string, std::string> list = {
      {"demcal calibrate studies/examples/charpy-energy-quick.json",
       "the quick Charpy calibration takes about 60 s (tests/cli/calibrate_command_test.cc and "
       "scripts/run-example.sh run it)"},
  };
  return list;
}

struct Example {
  std::string where;    // "demcal plot --help", "README.md:112"
  std::string command;  // as written, without its note or comment
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// The shell words of a line (quotes kept out, an unquoted '#' at a word's start ends the line),
// enough to find the files an example writes (-o FILE, > FILE, --vtk DIR) and its --db.
std::vector<std::string> shell_words(const std::string& line, std::string* without_comment = nullptr) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  std::size_t end = line.size();
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == quote) {
        quote = 0;
      } else {
        word += c;
      }
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else if (c == '#' && !in_word) {
      end = i;
      break;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(word);
  if (without_comment != nullptr) *without_comment = trim(line.substr(0, end));
  return words;
}

// The examples of one --help text: the line "Example: CMD" or the indented lines after a line
// "Example:"/"Examples:", up to the next blank or unindented line. A trailing note after two or
// more spaces, "   (8 worker ranks; ...)", is the help's comment, not part of the command.
std::vector<Example> help_examples(const std::string& help, const std::string& where) {
  std::vector<Example> out;
  std::istringstream lines(help);
  bool in_examples = false;
  for (std::string line; std::getline(lines, line);) {
    const std::string t = trim(line);
    if (starts_with(t, "Example:") || starts_with(t, "Examples:")) {
      in_examples = true;
      const std::string rest = trim(t.substr(t.find(':') + 1));
      if (!rest.empty()) out.push_back({where, rest});
      continue;
    }
    if (!in_examples) continue;
    if (t.empty() || !std::isspace(static_cast<unsigned char>(line[0]))) {
      in_examples = false;
      continue;
    }
    std::string command = t;
    if (const auto note = command.find("  ("); note != std::string::npos) command = trim(command.substr(0, note));
    out.push_back({where, command});
  }
  return out;
}

// The lines that call demcal in the shell blocks of `text` (of the sections named, or of all of
// it when none are): comments and blank lines skipped, each line's trailing comment cut off.
std::vector<Example> docs_examples(const std::string& text, const std::string& file,
                                   const std::set<std::string>& sections = {}) {
  std::vector<Example> out;
  std::istringstream lines(text);
  bool in_section = sections.empty();
  bool in_block = false;
  bool shell_block = false;
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (!in_block && starts_with(line, "## ")) {
      in_section = sections.empty() || sections.count(trim(line.substr(3))) > 0;
      continue;
    }
    if (starts_with(trim(line), "```")) {
      if (!in_block) {
        const std::string lang = trim(trim(line).substr(3));
        shell_block = lang == "sh" || lang == "bash" || lang == "shell" || lang == "console";
      }
      in_block = !in_block;
      continue;
    }
    if (!in_block || !shell_block || !in_section) continue;
    std::string command;
    shell_words(line, &command);
    if (command.empty()) continue;  // blank or a comment line
    // Lines that do not call demcal (cmake, cpack) are not its examples; one that calls it
    // through another program (mpirun) is, and must be allow-listed.
    if (!starts_with(command, "demcal ") && command.find(" demcal ") == std::string::npos) continue;
    out.push_back({file + ":" + std::to_string(number), command});
  }
  return out;
}

class HelpExamples : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("demcal_help_examples_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "bin");
    fs::create_symlink(DEMCAL_BINARY, root_ / "bin" / "demcal");
    const fs::path t = root_ / "fixture";
    fs::create_directories(t);
    fs::create_directory_symlink(fs::path(DEMCAL_SOURCE_DIR) / "studies", t / "studies");
    std::ofstream(t / "cutting.json")
        << R"({"name": "cutting-one-point", "scenario": "cutting", "preset": "quick", "snapshots": {"frames": 3},)"
        << R"( "sweep": {"grid": {"depth_of_cut": ["0.1 mm"], "rake_angle": ["0 deg"]}}})";
    std::ofstream(t / "tensile-short.json")
        << R"({"name": "tensile-short", "scenario": "tensile", "preset": "quick", "parameters": {"end_time": "2e-5 s"},)"
        << R"( "sweep": {"grid": {"rod_modulus": ["40 GPa", "41 GPa", "42 GPa", "43 GPa", "44 GPa",)"
        << R"( "45 GPa", "46 GPa", "47 GPa", "48 GPa", "49 GPa"]}}})";
    // One evaluation: stop_value is above any objective, so NLopt stops after the first (and
    // a rerun with --set max_evaluations=80 keeps it).
    std::ofstream(t / "calibration.json")
        << R"({"name": "tensile-modulus-one-evaluation", "scenario": "tensile", "preset": "quick",)"
        << R"( "calibrate": {"free": {"rod_modulus": {"min": "30 GPa", "max": "90 GPa", "start": "35 GPa"}},)"
        << R"( "targets": [{"quantity": "youngs_modulus", "value": "40 GPa", "sigma": "1 GPa"}],)"
        << R"( "algorithm": "LN_BOBYQA", "max_evaluations": 2, "stop_value": 1e12}})";
    for (const char* name : {"study.json", "my-study.json"}) {
      std::ofstream(t / name) << R"({"name": "tensile-one-point", "scenario": "tensile", "preset": "quick",)"
                              << R"( "parameters": {"end_time": "2e-5 s"}})";
    }
    const std::string db = " --db " + (t / "demcal.db").string();
    const auto in = [&](const std::string& file) { return (t / file).string(); };
    for (const std::string& args :
         {"submit " + in("cutting.json"), "submit " + in("tensile-short.json"), "submit " + in("cutting.json"),
          std::string("run --study 1"), std::string("run"),  // point 1 first, so that point 12 is its cache hit
          "calibrate " + in("calibration.json"), std::string("calibrate --rerun 1")}) {
      const auto r = run_demcal(args + db);
      if (r.exit_status != 0) {
        fixture_error_ = "demcal " + args + ": exit " + std::to_string(r.exit_status) + "\n" + r.output;
        return;
      }
    }
    const auto kinds = run_demcal(
        "query \"SELECT p.id, p.study_id, p.scenario, p.state FROM points p WHERE p.id IN (1, 12)"
        " UNION ALL SELECT c.id, c.study_id, 'calibration', c.state FROM calibrations c\" --format csv" +
        db);
    const std::string expected = "1,1,cutting,done\n12,3,cutting,done\n1,4,calibration,done\n2,4,calibration,done\n";
    if (kinds.output.find(expected) == std::string::npos) fixture_error_ = "fixture ids are off:\n" + kinds.output;
  }
  static void TearDownTestSuite() {
    if (!failed_) fs::remove_all(root_);  // a failure leaves its folders for a look
  }
  void SetUp() override { ASSERT_TRUE(fixture_error_.empty()) << fixture_error_; }
  void TearDown() override { failed_ = failed_ || HasFailure(); }

  // Runs one example as written in a fresh copy of the fixture and checks it: exit 0, and
  // the file it writes (-o, >, --vtk) there and not empty, or else some output.
  void run_example(const Example& e) {
    const fs::path dir = root_ / ("example-" + std::to_string(++count_));
    fs::copy(root_ / "fixture", dir, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    const fs::path script = dir.string() + ".sh";
    std::ofstream(script) << e.command << "\n";
    const auto words = shell_words(e.command);
    bool names_db = false;
    std::vector<std::string> writes;
    for (std::size_t i = 0; i + 1 < words.size(); ++i) {
      if (words[i] == "--db") names_db = true;
      if (words[i] == "-o" || words[i] == ">" || words[i] == "--vtk") writes.push_back(words[i + 1]);
    }
    const std::string db = names_db ? "unset DEMCAL_DB; " : "DEMCAL_DB='" + (dir / "demcal.db").string() + "' ";
    const std::string shell = "cd '" + dir.string() + "' && " + db + "PATH='" + (root_ / "bin").string() +
                              "':\"$PATH\" timeout 120 /bin/sh '" + script.string() + "' 2>&1";
    testing::CommandOutput r;
    FILE* pipe = popen(shell.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buffer[4096];
    for (std::size_t n = 0; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.output.append(buffer, n);
    const int status = pclose(pipe);
    r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::string what = e.where + ": " + e.command + "\n(ran in " + dir.string() + ")\n";
    EXPECT_EQ(r.exit_status, 0) << what << r.output;
    for (const auto& w : writes) {
      const fs::path p = dir / w;
      const bool written =
          fs::is_directory(p) ? fs::exists(p / "snapshots.pvd") : fs::exists(p) && fs::file_size(p) > 0;
      EXPECT_TRUE(written) << what << w << " was not written\n" << r.output;
    }
    if (writes.empty()) {
      EXPECT_FALSE(trim(r.output).empty()) << what << "printed nothing";
    }
    if (!::testing::Test::HasFailure()) {
      fs::remove_all(dir);
      fs::remove(script);
    }
  }

  // Runs every example that is not allow-listed; every allow-list entry must still name one.
  void run_all(const std::vector<Example>& examples, const std::map<std::string, std::string>& allow_list) {
    std::set<std::string> allowed_seen;
    for (const auto& e : examples) {
      if (allow_list.count(e.command) > 0) {
        allowed_seen.insert(e.command);
        continue;
      }
      if (!starts_with(e.command, "demcal ")) {
        ADD_FAILURE() << e.where << ": " << e.command << "\n does not start with 'demcal ' and is not allow-listed:"
                      << " make it runnable, or add it to the allow-list with the reason it cannot run here";
        continue;
      }
      run_example(e);
    }
    for (const auto& [command, reason] : allow_list) {
      EXPECT_EQ(allowed_seen.count(command), 1u) << "allow-listed but no longer an example: " << command;
    }
  }

  static fs::path root_;
  static std::string fixture_error_;
  static int count_;
  static bool failed_;
};

fs::path HelpExamples::root_;
std::string HelpExamples::fixture_error_;
int HelpExamples::count_ = 0;
bool HelpExamples::failed_ = false;

TEST_F(HelpExamples, EveryExampleInEveryCommandsHelpRunsAsWrittenOrIsAllowListed) {
  const auto top = run_demcal("--help");
  ASSERT_EQ(top.exit_status, 0) << top.output;
  std::vector<std::string> commands;
  std::istringstream lines(top.output);
  bool in_list = false;
  for (std::string line; std::getline(lines, line);) {
    if (starts_with(line, "Subcommands:")) {
      in_list = true;
    } else if (in_list && starts_with(line, "  ") && line.size() > 2 &&
               std::isalpha(static_cast<unsigned char>(line[2]))) {
      commands.push_back(trim(line).substr(0, trim(line).find(' ')));
    }
  }
  ASSERT_GE(commands.size(), 17u) << top.output;
  std::vector<Example> examples = help_examples(top.output, "demcal --help");
  for (const auto& c : commands) {
    const auto help = run_demcal(c + " --help");
    ASSERT_EQ(help.exit_status, 0) << c << "\n" << help.output;
    const auto mine = help_examples(help.output, "demcal " + c + " --help");
    EXPECT_FALSE(mine.empty()) << "demcal " << c << " --help shows no example:\n" << help.output;
    examples.insert(examples.end(), mine.begin(), mine.end());
  }
  run_all(examples, help_allow_list());
  EXPECT_GE(examples.size(), 25u);
}

TEST_F(HelpExamples, EveryDemcalLineInTheDocsShellBlocksRunsAsWrittenOrIsAllowListed) {
  const fs::path source = DEMCAL_SOURCE_DIR;
  std::vector<Example> examples =
      docs_examples(slurp(source / "README.md"), "README.md", {"Using it", "Looking at results"});
  const auto readme_count = examples.size();
  EXPECT_GE(readme_count, 15u) << "README.md's two sections lost their blocks?";
  for (const char* page : {"docs/schema.md", "docs/study-format.md"}) {
    const auto mine = docs_examples(slurp(source / page), page);
    examples.insert(examples.end(), mine.begin(), mine.end());
  }
  EXPECT_GE(examples.size(), readme_count + 10) << "docs/schema.md's queries";
  run_all(examples, docs_allow_list());
}

}  // namespace
}  // namespace demcal
