#pragma once
// The cost table that `presets` and `sweep` estimate from: one measured on this machine by this
// binary, so that the estimates hold where the runs will run.
//
// In order:
//   1. --costs FILE (the word `shipped`: experiments/costs.toml, the table the project ships);
//   2. SKIPFRAME_COST_TABLE, a file;
//   3. the table cached for this machine and binary (one that lacks a task of the shipped table
//      counts as none), under $XDG_CACHE_HOME/skipframe/costs/
//      (~/.cache/skipframe/costs/ without it): its name holds the commit and a hash of the
//      machine's description and of the executable's size and modification time, so another
//      machine, or a rebuilt binary, measures its own;
//   4. none cached: a short `bench costs --quick` now (1-3 minutes, said on stderr), written
//      there for the next call; a second process that finds none meanwhile waits for it (a lock in
//      the cache folder) and reads it. Where it cannot be written, the table is used all the same; where
//      the measurement fails, the shipped table is, with one line saying why.
// The shipped table also supplies what a machine does not change: the methods to measure and the
// replay store's bytes per frame.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "experiments/sweep/cost_model.h"

namespace skipframe {

struct ChosenCostTable {
  CostTable table;
  // Where it came from, for the estimates' header: "measured on this machine by this binary 2 h
  // ago (FILE)", "FILE (--costs)", ...
  std::string source;
};

// The cache folder ($XDG_CACHE_HOME/skipframe/costs, else $HOME/.cache/skipframe/costs); nullopt
// when neither variable is set.
std::optional<std::filesystem::path> cost_cache_directory();

// The cached table's path for this machine and binary, in `directory`.
std::filesystem::path cached_cost_table_path(const std::filesystem::path& directory);

// "40 s", "12 min", "3.5 h", "2 days": how long ago `file` was written.
std::string file_age_text(const std::filesystem::path& file);

// `measure` measures a table from the shipped one (measure_cost_table with the quick options, by
// default); tests pass their own. `note` gets the lines for the user (stderr, by default).
// `fallback` Shipped puts the shipped table in place of steps 3 and 4, for runs that run on other
// machines (`sweep --slurm`).
using CostTableMeasurer = std::function<CostTable(const CostTable& shipped)>;
enum class CostTableFallback { ThisMachine, Shipped };
ChosenCostTable choose_cost_table(const std::string& costs_option, const CostTableMeasurer& measure = nullptr,
                                  const std::function<void(const std::string&)>& note = nullptr,
                                  CostTableFallback fallback = CostTableFallback::ThisMachine);

// The cache folder, created: UsageError naming --cache when there is none or it cannot be made
// (`bench costs --cache` asks before it measures).
std::filesystem::path prepare_cost_cache();

// Writes `table` where choose_cost_table looks for this machine's and binary's (`bench costs
// --cache`). UsageError when there is no cache folder; the write is checked.
std::filesystem::path cache_cost_table(const CostTable& table, const std::string& command);

}  // namespace skipframe
