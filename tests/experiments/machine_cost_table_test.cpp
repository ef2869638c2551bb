// Which cost table the estimates use (experiments/bench/machine_cost_table.h): --costs, then
// SKIPFRAME_COST_TABLE, then this machine's and binary's cached table, else one measured now and
// cached; a measurement is made once, a broken cache is measured again, a failed measurement falls
// back to the shipped table. The measurement itself is replaced by a stand-in here.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "core/util/errors.h"
#include "experiments/bench/machine_cost_table.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

// Sets an environment variable for one test and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value == nullptr) ::unsetenv(name);
    else ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

const fs::path kShipped = fs::path(SKIPFRAME_SOURCE_DIR) / "experiments" / "costs.toml";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("skipframe_costs_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A stand-in measurement: the shipped table with states sac at 12.5 ms, counting its calls.
struct CountingMeasurer {
  int calls = 0;
  CostTableMeasurer function() {
    return [this](const CostTable& shipped) {
      ++calls;
      CostTable table = shipped;
      table.states.step_ms["sac"] = 12.5;
      table.machine = "the stand-in machine";
      return table;
    };
  }
};

TEST(MachineCostTable, MeasuresOnceThenEstimatesFromTheCachedTable) {
  const fs::path cache = fresh_dir("cache");
  ScopedEnv no_table("SKIPFRAME_COST_TABLE", nullptr);
  ScopedEnv xdg("XDG_CACHE_HOME", cache.c_str());
  CountingMeasurer measurer;
  std::vector<std::string> notes;
  const auto note = [&](const std::string& line) { notes.push_back(line); };

  const ChosenCostTable first = choose_cost_table("", measurer.function(), note);
  EXPECT_EQ(measurer.calls, 1);
  EXPECT_DOUBLE_EQ(first.table.states.step_ms.at("sac"), 12.5);
  const fs::path cached = cached_cost_table_path(cache / "skipframe" / "costs");
  EXPECT_TRUE(fs::exists(cached)) << cached;
  EXPECT_EQ(first.table.file, cached);
  EXPECT_NE(first.source.find("just now"), std::string::npos) << first.source;
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("measuring one"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("`--costs shipped`"), std::string::npos) << "names the way not to wait: " << notes[0];

  notes.clear();
  const ChosenCostTable second = choose_cost_table("", measurer.function(), note);
  EXPECT_EQ(measurer.calls, 1) << "the cached table is used, not measured again";
  EXPECT_TRUE(notes.empty());
  EXPECT_DOUBLE_EQ(second.table.states.step_ms.at("sac"), 12.5);
  EXPECT_EQ(second.table.machine, "the stand-in machine");
  EXPECT_NE(second.source.find("measured on this machine by this binary"), std::string::npos) << second.source;
  EXPECT_NE(second.source.find(" ago"), std::string::npos) << second.source;
  // Both calls estimate from the same numbers: the first hands back what it wrote.
  EXPECT_EQ(first.table.states.step_ms, second.table.states.step_ms);
  EXPECT_EQ(first.table.tasks.size(), second.table.tasks.size());
}

TEST(MachineCostTable, AnUnreadableCacheIsMeasuredAgain) {
  const fs::path cache = fresh_dir("broken");
  ScopedEnv no_table("SKIPFRAME_COST_TABLE", nullptr);
  ScopedEnv xdg("XDG_CACHE_HOME", cache.c_str());
  const fs::path cached = cached_cost_table_path(cache / "skipframe" / "costs");
  fs::create_directories(cached.parent_path());
  std::ofstream(cached) << "[measurement]\nthreads = 'one'\n";
  CountingMeasurer measurer;
  std::vector<std::string> notes;
  const ChosenCostTable chosen = choose_cost_table("", measurer.function(), [&](const std::string& l) { notes.push_back(l); });
  EXPECT_EQ(measurer.calls, 1);
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes[0].find("cannot be read"), std::string::npos) << notes[0];
  EXPECT_DOUBLE_EQ(chosen.table.states.step_ms.at("sac"), 12.5);
  EXPECT_DOUBLE_EQ(load_cost_table(cached).states.step_ms.at("sac"), 12.5) << "the broken file is replaced";
}

TEST(MachineCostTable, AFailedMeasurementFallsBackToTheShippedTable) {
  const fs::path cache = fresh_dir("failed");
  ScopedEnv no_table("SKIPFRAME_COST_TABLE", nullptr);
  ScopedEnv xdg("XDG_CACHE_HOME", cache.c_str());
  std::vector<std::string> notes;
  const ChosenCostTable chosen = choose_cost_table(
      "", [](const CostTable&) -> CostTable { throw std::runtime_error("no OpenGL context"); },
      [&](const std::string& l) { notes.push_back(l); });
  EXPECT_EQ(chosen.table.file, kShipped);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[1].find("no OpenGL context"), std::string::npos) << notes[1];
  EXPECT_FALSE(fs::exists(cached_cost_table_path(cache / "skipframe" / "costs"))) << "nothing cached";
}

TEST(MachineCostTable, WithoutACacheFolderTheMeasurementIsUsedUncached) {
  ScopedEnv no_table("SKIPFRAME_COST_TABLE", nullptr);
  ScopedEnv xdg("XDG_CACHE_HOME", nullptr);
  ScopedEnv home("HOME", nullptr);
  EXPECT_FALSE(cost_cache_directory().has_value());
  CountingMeasurer measurer;
  const ChosenCostTable chosen = choose_cost_table("", measurer.function(), [](const std::string&) {});
  EXPECT_EQ(measurer.calls, 1);
  EXPECT_DOUBLE_EQ(chosen.table.states.step_ms.at("sac"), 12.5);
  EXPECT_NE(chosen.source.find("not cached"), std::string::npos) << chosen.source;
}

TEST(MachineCostTable, AGivenTableWinsAndNothingIsMeasured) {
  const fs::path cache = fresh_dir("given");
  ScopedEnv xdg("XDG_CACHE_HOME", cache.c_str());
  CountingMeasurer measurer;
  {
    ScopedEnv no_table("SKIPFRAME_COST_TABLE", nullptr);
    const ChosenCostTable shipped = choose_cost_table("shipped", measurer.function());
    EXPECT_EQ(shipped.table.file, kShipped);
    EXPECT_NE(shipped.source.find("--costs shipped"), std::string::npos) << shipped.source;
    const ChosenCostTable given = choose_cost_table(kShipped.string(), measurer.function());
    EXPECT_NE(given.source.find("(--costs;"), std::string::npos) << given.source;
    // Runs that run elsewhere (sweep --slurm): the shipped table in place of this machine's.
    const ChosenCostTable elsewhere = choose_cost_table("", measurer.function(), nullptr, CostTableFallback::Shipped);
    EXPECT_EQ(elsewhere.table.file, kShipped);
    EXPECT_NE(elsewhere.source.find("do not run here"), std::string::npos) << elsewhere.source;
  }
  {
    ScopedEnv table("SKIPFRAME_COST_TABLE", kShipped.c_str());
    const ChosenCostTable from_env = choose_cost_table("", measurer.function());
    EXPECT_EQ(from_env.table.file, kShipped);
    EXPECT_NE(from_env.source.find("SKIPFRAME_COST_TABLE"), std::string::npos) << from_env.source;
    const ChosenCostTable env_elsewhere = choose_cost_table("", measurer.function(), nullptr, CostTableFallback::Shipped);
    EXPECT_NE(env_elsewhere.source.find("SKIPFRAME_COST_TABLE"), std::string::npos) << "the variable comes first";
  }
  EXPECT_EQ(measurer.calls, 0);
  EXPECT_THROW(choose_cost_table((cache / "none.toml").string(), measurer.function()), UsageError);
}

TEST(MachineCostTable, AgeIsSaidInTheUnitThatReads) {
  const fs::path file = fresh_dir("age") / "table.toml";
  std::ofstream(file) << "x";
  EXPECT_EQ(file_age_text(file).back(), 's');  // "0 s"
  const auto set_age = [&](std::chrono::seconds age) {
    fs::last_write_time(file, fs::file_time_type::clock::now() - age);
  };
  set_age(std::chrono::minutes(30));
  EXPECT_EQ(file_age_text(file), "30 min");
  set_age(std::chrono::hours(5));
  EXPECT_EQ(file_age_text(file), "5.0 h");
  set_age(std::chrono::hours(24 * 9));
  EXPECT_EQ(file_age_text(file), "9 days");
}

}  // namespace
}  // namespace skipframe
