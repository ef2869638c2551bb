#pragma once
// What the report tests share: an empty folder of their own, a UsageError's message, and the rows
// of a Markdown table, cell by cell.
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/util/errors.h"

namespace skipframe::testing {

// temp/<name>, emptied.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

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
