#pragma once
// What the commands share: where the database is, opening it with a message a user can act
// on, and printing tables as aligned text, CSV or JSON (`--format`).
#include <CLI/CLI.hpp>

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

// Opens the store; on failure prints "demcal: <message>" to stderr and returns nullopt.
// `must_exist`: refuse (instead of creating) a database file that is not there.
std::optional<db::Store> open_store_or_report(const std::string& path, bool must_exist);

// A table cell: nothing, a number, an integer or text.
using Cell = std::variant<std::monostate, double, std::int64_t, std::string>;

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
};

std::string cell_text(const Cell& cell);  // numbers in their shortest round-trip form
// format: "table" (aligned columns), "csv" (RFC 4180 quoting) or "json" (a list of objects).
void print_table(std::ostream& out, const Table& table, const std::string& format);

// "12" -> 12; else prints "demcal: <what> '<text>' is not an id" and returns nullopt.
std::optional<std::int64_t> parse_id(const std::string& text, const std::string& what);

}  // namespace demcal::runner
