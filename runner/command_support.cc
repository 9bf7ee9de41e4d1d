#include "runner/command_support.h"

#include <cmath>

#include <pwd.h>
#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

namespace demcal::runner {

std::string current_user() {
  if (const char* user = std::getenv("USER"); user != nullptr && *user != '\0') return user;
  if (const passwd* account = ::getpwuid(::getuid()); account != nullptr && account->pw_name != nullptr) {
    return account->pw_name;
  }
  if (const char* login = ::getlogin(); login != nullptr) return login;
  return "unknown";
}

std::string resolve_db_path(const std::string& flag_value) {
  if (!flag_value.empty()) return flag_value;
  if (const char* env = std::getenv("DEMCAL_DB"); env != nullptr && *env != '\0') return env;
  return "demcal.db";
}

void add_db_option(CLI::App& sub, std::string* db_path) {
  sub.add_option("--db", *db_path, "the study database (default: $DEMCAL_DB, else ./demcal.db)");
}

void add_format_option(CLI::App& sub, std::string* format, const std::vector<std::string>& choices) {
  *format = choices.front();
  sub.add_option("--format", *format, "output format")->check(CLI::IsMember(choices))->capture_default_str();
}

bool database_exists_or_report(const std::string& path) {
  if (path == ":memory:" || std::filesystem::exists(path)) return true;
  std::cerr << "demcal: no database at '" << path << "' (submit a study first, or name one with --db or DEMCAL_DB)\n";
  return false;
}

std::optional<db::Store> open_store_or_report(const std::string& path, bool must_exist) {
  if (must_exist && !database_exists_or_report(path)) return std::nullopt;
  auto store = db::Store::open(path);
  if (!store) {
    std::cerr << "demcal: " << store.error().message << "\n";
    return std::nullopt;
  }
  return std::move(store).value();
}

std::string number_text(double v, Digits digits) {
  char buf[32];
  // to_chars, not printf's %g: the same text in every locale.
  const auto r = digits == Digits::shown ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6)
                                         : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string cell_text(const Cell& cell, Digits digits) {
  struct Visitor {
    Digits digits;
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(double v) const { return number_text(v, digits); }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(const std::string& v) const { return v; }
  };
  return std::visit(Visitor{digits}, cell);
}

std::string shown_json(const nlohmann::json& value) {
  if (value.is_number_integer()) return value.dump();
  if (value.is_number()) return number_text(value.get<double>(), Digits::shown);
  return value.dump();
}

std::string shown_parameters(const std::string& parameters_json) {
  const auto j = nlohmann::json::parse(parameters_json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return parameters_json;
  std::string text;
  for (const auto& [name, value] : j.items()) text += (text.empty() ? "" : " ") + name + "=" + shown_json(value);
  return text;
}

namespace {

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

nlohmann::json cell_json(const Cell& cell) {
  struct Visitor {
    nlohmann::json operator()(std::monostate) const { return nullptr; }
    // A whole number (a count such as broken_rods, a 0/1 flag) is written as one: 328, not 328.0.
    nlohmann::json operator()(double v) const {
      if (std::isfinite(v) && v == std::trunc(v) && std::abs(v) < 9007199254740992.0) {
        return static_cast<std::int64_t>(v);
      }
      return v;
    }
    nlohmann::json operator()(std::int64_t v) const { return v; }
    nlohmann::json operator()(const std::string& v) const { return v; }
  };
  return std::visit(Visitor{}, cell);
}

}  // namespace

void print_table(std::ostream& out, const Table& table, const std::string& format) {
  auto unit_of = [&](std::size_t c) { return c < table.units.size() ? table.units[c] : std::string(); };
  auto header = [&](std::size_t c) {
    const std::string unit = unit_of(c);
    return unit.empty() || unit == "1" ? table.columns[c] : table.columns[c] + " [" + unit + "]";
  };
  if (format == "json") {
    nlohmann::json units = nlohmann::json::object();
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (!unit_of(c).empty()) units[table.columns[c]] = unit_of(c);
    }
    nlohmann::json list = nlohmann::json::array();
    for (const auto& row : table.rows) {
      nlohmann::json object = nlohmann::json::object();
      for (std::size_t c = 0; c < table.columns.size() && c < row.size(); ++c) object[table.columns[c]] = cell_json(row[c]);
      if (!units.empty()) object["units"] = units;
      list.push_back(std::move(object));
    }
    out << list.dump(2) << "\n";
    return;
  }
  if (format == "csv") {
    for (std::size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << csv_quote(header(c));
    out << "\n";
    for (const auto& row : table.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csv_quote(cell_text(row[c], Digits::exact));
      out << "\n";
    }
    return;
  }
  std::vector<std::size_t> width(table.columns.size());
  std::vector<std::vector<std::string>> text;
  std::vector<std::string> headers;
  for (std::size_t c = 0; c < table.columns.size(); ++c) headers.push_back(header(c)), width[c] = headers[c].size();
  for (const auto& row : table.rows) {
    std::vector<std::string> line;
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
      line.push_back(cell_text(row[c], Digits::shown));
      width[c] = std::max(width[c], line.back().size());
    }
    text.push_back(std::move(line));
  }
  auto print_line = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c) line += "  ";
      line += cells[c];
      if (c + 1 < cells.size()) line += std::string(width[c] - cells[c].size(), ' ');
    }
    out << line << "\n";
  };
  print_line(headers);
  for (const auto& line : text) print_line(line);
}

std::optional<std::int64_t> parse_id(const std::string& text, const std::string& what) {
  std::int64_t id = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), id);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || id <= 0) {
    std::cerr << "demcal: " << what << " '" << text << "' is not an id (a positive whole number)\n";
    return std::nullopt;
  }
  return id;
}

}  // namespace demcal::runner
