#include "core/util/csv_table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/util/errors.h"

namespace skipframe {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();  // getline drops a trailing empty field
  if (line.empty()) fields.emplace_back();
  return fields;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) usage_error("cannot read {}", path.string());
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string());
}

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  CsvTable table;
  table.source_ = source;
  std::size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const bool terminated = end != std::string::npos;
    if (!terminated) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;  // blank lines (a trailing one above all) carry nothing
    if (line.find('"') != std::string::npos) {
      usage_error("{}:{}: quoted CSV fields are not supported: {}", source, line_number, line);
    }
    std::vector<std::string> fields = split_fields(line);
    if (table.header_.empty()) {
      table.header_ = std::move(fields);
      continue;
    }
    if (fields.size() != table.header_.size()) {
      // A half-written last line is reported as such by the caller, not as a bad field count.
      if (!terminated) {
        table.rows_.push_back(std::move(fields));
        table.lines_.push_back(line_number);
        table.last_row_unterminated_ = true;
        break;
      }
      usage_error("{}:{}: {} fields, but the header has {} ({})", source, line_number, fields.size(),
                  table.header_.size(), fmt::join(table.header_, ","));
    }
    table.rows_.push_back(std::move(fields));
    table.lines_.push_back(line_number);
    table.last_row_unterminated_ = !terminated;
  }
  if (table.header_.empty()) usage_error("{} is empty: expected a header line", source);
  return table;
}

void CsvTable::drop_last_row() {
  if (rows_.empty()) return;
  rows_.pop_back();
  lines_.pop_back();
  last_row_unterminated_ = false;
}

std::optional<std::size_t> CsvTable::find_column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvTable::column(const std::string& name) const {
  const auto index = find_column(name);
  if (!index) usage_error("{}: no column '{}' in the header ({})", source_, name, fmt::join(header_, ","));
  return *index;
}

const std::string& CsvTable::field_at(std::size_t row, std::size_t column) const {
  // Only a half-written last row can be short.
  if (column >= rows_[row].size()) {
    usage_error("{}:{}: the line is cut short ({} of {} fields)", source_, lines_[row], rows_[row].size(), header_.size());
  }
  return rows_[row][column];
}

double CsvTable::number(std::size_t row, std::size_t column) const {
  const std::string& field = field_at(row, column);
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE || !std::isfinite(value)) {
    usage_error("{}:{}: {} = '{}' is not a finite number", source_, lines_[row], header_[column], field);
  }
  return value;
}

std::int64_t CsvTable::integer(std::size_t row, std::size_t column) const {
  const std::string& field = field_at(row, column);
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(field.c_str(), &end, 10);
  if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE) {
    // Some writers print whole numbers as floats ("20000.0"); accept those, refuse fractions.
    errno = 0;
    const double as_double = std::strtod(field.c_str(), &end);
    if (!field.empty() && end == field.c_str() + field.size() && errno == 0 && std::isfinite(as_double) &&
        as_double == std::floor(as_double) && std::fabs(as_double) < 9.0e15) {
      return static_cast<std::int64_t>(as_double);
    }
    usage_error("{}:{}: {} = '{}' is not an integer", source_, lines_[row], header_[column], field);
  }
  return value;
}

}  // namespace skipframe
