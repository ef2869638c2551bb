#pragma once
// What the report tests share: an empty folder of their own, a finished run in it, a UsageError's
// message, the warnings logged, and the rows of a Markdown table, cell by cell.
#include <fmt/format.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/util/errors.h"
#include "tests/run_directory_writer.h"

namespace skipframe::testing {

// temp/<name>, emptied.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A finished state run of `method` on cartpole-swingup, seed `seed`, in `sweep`.
inline std::filesystem::path write_run(const std::filesystem::path& sweep, const std::string& method,
                                       std::int64_t seed) {
  FakeRun run;
  run.method = method;
  run.obs = "states";
  run.seed = seed;
  run.evaluations = {{0, 10.0}, {1000, 20.0}};
  run.finished_env_steps = 1000;
  const std::filesystem::path dir = sweep / fmt::format("cartpole-swingup__{}__s{}", method, seed);
  write_fake_run(dir, run);
  return dir;
}

// What spdlog warns while it lives.
class CapturedWarnings {
 public:
  CapturedWarnings() : previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(
        std::make_shared<spdlog::logger>("captured", std::make_shared<spdlog::sinks::ostream_sink_mt>(stream_)));
  }
  ~CapturedWarnings() { spdlog::set_default_logger(previous_); }
  std::string text() const { return stream_.str(); }

 private:
  std::ostringstream stream_;
  std::shared_ptr<spdlog::logger> previous_;
};

// The message of the UsageError `action` throws; "(no UsageError)" when it throws none.
inline std::string usage_error_message(const std::function<void()>& action) {
  try {
    action();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no UsageError)";
}

// The rows of the Markdown tables in `text` whose first cell is `first`, each cell trimmed.
inline std::vector<std::vector<std::string>> markdown_rows(const std::string& text, const std::string& first) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| " + first + " ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream split(line.substr(1));
    for (std::string cell; std::getline(split, cell, '|');) {
      const auto begin = cell.find_first_not_of(' ');
      cells.push_back(begin == std::string::npos ? "" : cell.substr(begin, cell.find_last_not_of(' ') - begin + 1));
    }
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace skipframe::testing
