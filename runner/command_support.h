#pragma once
// What the commands share: where the database is, opening it with a message a user can act
// on, how numbers are written, and printing tables as aligned text, CSV or JSON (`--format`).
#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "db/store.h"

namespace demcal::runner {

// --db PATH, else $DEMCAL_DB, else ./demcal.db.
std::string resolve_db_path(const std::string& flag_value);

// Adds `--db` to a subcommand (stored into *db_path).
void add_db_option(CLI::App& sub, std::string* db_path);

// Adds `--format` with the given choices (the first is the default).
void add_format_option(CLI::App& sub, std::string* format, const std::vector<std::string>& choices);

// True if there is a database file at `path` (or it is ":memory:"); else prints the one
// message every command gives for a missing database and returns false.
bool database_exists_or_report(const std::string& path);

// Opens the store; on failure prints "demcal: <message>" to stderr and returns nullopt.
// `must_exist`: refuse (instead of creating) a database file that is not there.
std::optional<db::Store> open_store_or_report(const std::string& path, bool must_exist);

// A table cell: nothing, a number, an integer or text.
using Cell = std::variant<std::monostate, double, std::int64_t, std::string>;

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
  // Empty, or one per column ("" for none): the aligned table and csv write "name [unit]" in
  // the header; json gives each row a "units" object of the columns that have one.
  std::vector<std::string> units;
};

// How numbers are written, in one place for every command and the report. For people
// (aligned tables, `show`, the calibration summary, the report page): 6 significant digits,
// "34.2559", so that columns stay narrow and the digits that mean something are the ones
// shown (a DEM result is not known to 17 digits). For programs (csv, json, the report's sort
// keys): the shortest text that reads back as the same double, "34.255909613505544".
enum class Digits { shown, exact };
std::string number_text(double v, Digits digits);  // "inf", "-inf", "nan" for those

// Who submits: $USER, else the account's name (a cron job or a container often has no USER),
// else the login name; "unknown" only when none is known.
std::string current_user();
std::string cell_text(const Cell& cell, Digits digits);
// A JSON value as a person reads it: a number as number_text(shown) (an integer whole),
// anything else as its JSON text. For parameter values in `show` and the tables.
std::string shown_json(const nlohmann::json& value);
// {"max_strain":0.082345234,"yield_strain":0.003} -> "max_strain=0.0823452 yield_strain=0.003";
// text that is not a JSON object is returned as it is.
std::string shown_parameters(const std::string& parameters_json);
// format: "table" (aligned columns, numbers shown), "csv" (RFC 4180 quoting) or "json" (a
// list of objects); csv and json keep every number exact.
void print_table(std::ostream& out, const Table& table, const std::string& format);

// "12" -> 12; else prints "demcal: <what> '<text>' is not an id" and returns nullopt.
std::optional<std::int64_t> parse_id(const std::string& text, const std::string& what);

}  // namespace demcal::runner
