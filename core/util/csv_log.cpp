#include "core/util/csv_log.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/util/atomic_file.h"
#include "core/util/checked_write.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

std::string header_line(const std::vector<std::string>& columns) { return fmt::format("{}\n", fmt::join(columns, ",")); }

}  // namespace

CsvLog::CsvLog(const std::filesystem::path& path, std::vector<std::string> columns, bool resume, std::size_t keep_rows)
    : path_(path), columns_(std::move(columns)) {
  const std::string header = header_line(columns_);
  if (!resume) {
    file_ = std::make_unique<DurableAppendFile>(path_, DurableAppendFile::Mode::CreateNew);
    file_->append(header);
    return;
  }
  // Resume: keep the header and the first keep_rows complete lines, drop the rest.
  std::ifstream in(path_);
  if (!in) usage_error("cannot resume: {} is missing", path_.string());
  std::string line, kept;
  if (!std::getline(in, line) || line + "\n" != header) {
    usage_error("cannot resume: {} has a different header than this run writes", path_.string());
  }
  kept = header;
  while (rows_ < keep_rows && std::getline(in, line)) {
    if (in.eof()) break;  // a last line without newline was cut short by a kill
    // A row the checkpoint counts must be one this log wrote: every field a number.
    std::size_t fields = 0;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      char* end = nullptr;
      std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size()) {
        usage_error("cannot resume: {} line {} is corrupt ('{}' is not a number)", path_.string(), rows_ + 2, cell);
      }
      ++fields;
    }
    if (fields != columns_.size()) {
      usage_error("cannot resume: {} line {} is corrupt ({} fields, the header has {})", path_.string(), rows_ + 2,
                  fields, columns_.size());
    }
    kept += line + "\n";
    ++rows_;
  }
  if (rows_ < keep_rows) {
    usage_error("cannot resume: {} has {} complete rows, the checkpoint expects {}", path_.string(), rows_, keep_rows);
  }
  in.close();
  // Replaced atomically: a kill during resume leaves either the old or the trimmed log.
  write_file_atomically(path_, kept);
  file_ = std::make_unique<DurableAppendFile>(path_, DurableAppendFile::Mode::Append);
}

std::size_t csv_rows_up_to(const std::filesystem::path& path, double limit) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return 0;  // no header
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // a last line without newline was cut short by a kill
    char* end = nullptr;
    const double first = std::strtod(line.c_str(), &end);
    if (end == line.c_str() || first > limit) break;
    ++rows;
  }
  return rows;
}

CsvLog::~CsvLog() = default;

void CsvLog::write(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::logic_error(fmt::format("{}: row has {} values for {} columns", path_.string(), values.size(), columns_.size()));
  }
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) line += ',';
    line += fmt::format("{:.10g}", values[i]);
  }
  line += '\n';
  file_->append(line);  // whole and durable, or a UsageError naming the file, and nothing written
  ++rows_;
}

}  // namespace skipframe
