#include "experiments/bench/machine_cost_table.h"

#include <fmt/format.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <ctime>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/machine_description.h"
#include "core/util/version.h"
#include "experiments/bench/cost_measurement.h"

namespace skipframe {
namespace {

constexpr const char* kQuickCommand = "skipframe bench costs --quick --cache";

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

// What tells this binary from a rebuilt one: the executable's size and modification time.
std::string binary_identity() {
  struct stat info {};
  if (::stat("/proc/self/exe", &info) != 0) return "unknown";
  return fmt::format("{} {}.{}", static_cast<long long>(info.st_size), static_cast<long long>(info.st_mtim.tv_sec),
                     static_cast<long long>(info.st_mtim.tv_nsec));
}

std::string file_safe(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
  }
  return text;
}

void default_note(const std::string& line) { fmt::print(stderr, "{}\n", line); }

// A blocking exclusive flock on `file` for as long as it lives; none (nothing held) when the file
// cannot be opened.
class MeasuringLock {
 public:
  explicit MeasuringLock(const std::filesystem::path& file) : fd_(::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ >= 0 && ::flock(fd_, LOCK_EX) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~MeasuringLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  MeasuringLock(const MeasuringLock&) = delete;
  MeasuringLock& operator=(const MeasuringLock&) = delete;

 private:
  int fd_;
};

}  // namespace

std::optional<std::filesystem::path> cost_cache_directory() {
  const char* cache = std::getenv("XDG_CACHE_HOME");
  if (cache != nullptr && *cache == '/') return std::filesystem::path(cache) / "skipframe" / "costs";
  const char* home = std::getenv("HOME");
  if (home != nullptr && *home == '/') return std::filesystem::path(home) / ".cache" / "skipframe" / "costs";
  return std::nullopt;
}

std::filesystem::path cached_cost_table_path(const std::filesystem::path& directory) {
  const std::string commit = git_commit();
  const std::uint64_t key = fnv1a(describe_machine() + "\n" + commit + "\n" + binary_identity());
  return directory / fmt::format("costs-{}-{:016x}.toml", file_safe(commit), key);
}

std::string file_age_text(const std::filesystem::path& file) {
  struct stat info {};
  if (::stat(file.c_str(), &info) != 0) return "an unknown time";
  const double seconds = std::max(0.0, std::difftime(std::time(nullptr), info.st_mtime));
  if (seconds < 90) return fmt::format("{:.0f} s", seconds);
  if (seconds < 90 * 60) return fmt::format("{:.0f} min", seconds / 60);
  if (seconds < 48 * 3600) return fmt::format("{:.1f} h", seconds / 3600);
  return fmt::format("{:.0f} days", seconds / 86400);
}

std::filesystem::path prepare_cost_cache() {
  const auto directory = cost_cache_directory();
  if (!directory) usage_error("--cache: neither XDG_CACHE_HOME nor HOME is set (an absolute path), so there is no cache folder");
  std::error_code error;
  std::filesystem::create_directories(*directory, error);
  if (error) usage_error("--cache: cannot create {}: {}", directory->string(), error.message());
  return *directory;
}

std::filesystem::path cache_cost_table(const CostTable& table, const std::string& command) {
  const std::filesystem::path file = cached_cost_table_path(prepare_cost_cache());
  write_file_atomically(file, format_cost_table(table, command, git_commit()));
  return file;
}

ChosenCostTable choose_cost_table(const std::string& costs_option, const CostTableMeasurer& measure,
                                  const std::function<void(const std::string&)>& note_to_user,
                                  CostTableFallback fallback) {
  const auto note = note_to_user ? note_to_user : default_note;
  const std::filesystem::path shipped = shipped_cost_table_path();
  const auto given = [](const std::filesystem::path& file, const std::string& how) {
    ChosenCostTable chosen{load_cost_table(file), ""};
    chosen.source = fmt::format("{} ({}; measured on {}, {})", file.string(), how, chosen.table.machine, chosen.table.date);
    return chosen;
  };
  if (costs_option == "shipped") return given(shipped, "--costs shipped: the project's table");
  if (!costs_option.empty()) return given(costs_option, "--costs");
  if (const char* file = std::getenv("SKIPFRAME_COST_TABLE"); file != nullptr && *file != '\0') {
    return given(file, "SKIPFRAME_COST_TABLE");
  }
  if (fallback == CostTableFallback::Shipped) return given(shipped, "the project's table: the runs do not run here");

  const CostTable base = load_cost_table(shipped);
  const auto directory = cost_cache_directory();
  // Two processes that find no table measure one, not two: the second waits and reads the first's.
  std::optional<MeasuringLock> lock;
  const auto read_cached = [&]() -> std::optional<ChosenCostTable> {
    if (!directory) return std::nullopt;
    const std::filesystem::path cached = cached_cost_table_path(*directory);
    std::error_code error;
    if (!std::filesystem::is_regular_file(cached, error)) return std::nullopt;
    try {
      ChosenCostTable chosen{load_cost_table(cached), ""};
      for (const auto& task : base.tasks) {
        if (chosen.table.tasks.count(task.first) == 0) {
          note(fmt::format("the cached cost table {} has no [task.{}]: measuring a whole one", cached.string(),
                           task.first));
          return std::nullopt;
        }
      }
      chosen.source = fmt::format("measured on this machine by this binary {} ago: {}", file_age_text(cached),
                                  cached.string());
      return chosen;
    } catch (const UsageError& error) {
      note(fmt::format("the cached cost table cannot be read ({}): measuring it again", error.what()));
      return std::nullopt;
    }
  };
  if (auto cached = read_cached()) return *cached;
  if (directory) {
    std::error_code error;
    std::filesystem::create_directories(*directory, error);
    if (!error) {
      lock.emplace(*directory / ".measuring.lock");
      if (auto cached = read_cached()) return *cached;  // measured by another process meanwhile
    }
  }

  note(fmt::format("no cost table measured on this machine by this binary yet: measuring one for the estimates "
                   "(`{}`, 1-3 minutes, once{}); `--costs shipped` estimates from the project's table instead",
                   kQuickCommand, directory ? "; cached in " + directory->string() : ""));
  CostTable measured;
  try {
    measured = measure ? measure(base) : measure_cost_table(base, quick_cost_measurement_options());
  } catch (const std::exception& error) {
    note(fmt::format("the measurement failed ({}): estimating from the shipped table {}", error.what(), shipped.string()));
    return given(shipped, "the measurement failed");
  }
  if (directory) {
    try {
      // Read back, so this call and the later ones estimate from the same (rounded) numbers.
      const std::filesystem::path file = cache_cost_table(measured, kQuickCommand);
      return {load_cost_table(file), fmt::format("measured on this machine by this binary just now: {}", file.string())};
    } catch (const std::exception& error) {
      note(fmt::format("the measured table is used but not cached: {}", error.what()));
    }
  }
  measured.file = "(not cached)";
  return {measured, "measured on this machine by this binary just now (not cached)"};
}

}  // namespace skipframe
