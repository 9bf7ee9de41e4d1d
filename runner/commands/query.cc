// demcal query "SQL" [--format table|csv|json]: read-only, whatever the SQL says.
#include <iostream>

#include "db/query.h"
#include "runner/command_support.h"
#include "runner/commands/commands.h"
#include "runner/exit_status.h"

namespace demcal::runner {
namespace {

struct QueryOptions {
  std::string db, format, sql;
};

int run_query(const QueryOptions& o) {
  // A read-only open of a missing file is SQLite's "unable to open database file"; say
  // what the other commands say instead.
  const std::string path = resolve_db_path(o.db);
  if (!database_exists_or_report(path)) return kExitUsage;
  auto r = db::run_read_only_query(path, o.sql);
  if (!r) {
    std::cerr << "demcal: " << r.error().message << "\n";
    return kExitUsage;
  }
  Table table;
  table.columns = r->columns;
  for (const auto& row : r->rows) {
    std::vector<Cell> cells;
    for (const auto& c : row) {
      if (const auto* i = std::get_if<std::int64_t>(&c)) cells.emplace_back(*i);
      else if (const auto* d = std::get_if<double>(&c)) cells.emplace_back(*d);
      else if (const auto* s = std::get_if<std::string>(&c)) cells.emplace_back(*s);
      else cells.emplace_back(std::monostate{});
    }
    table.rows.push_back(std::move(cells));
  }
  print_table(std::cout, table, o.format);
  return kExitOk;
}

}  // namespace

void add_query_command(CLI::App& sub, CommandResult& result) {
  auto o = std::make_shared<QueryOptions>();
  sub.add_option("SQL", o->sql, "one SELECT statement (docs/schema.md lists the tables)")->required();
  add_db_option(sub, &o->db);
  add_format_option(sub, &o->format, {"table", "csv", "json"});
  sub.footer("The database is opened read-only: no statement can change it.\nExample:\n"
             "  demcal query \"SELECT state, count(*) FROM points GROUP BY state\"");
  sub.callback([o, &result] { result.exit_status = run_query(*o); });
}

}  // namespace demcal::runner
