#pragma once
// A plain comma-separated table with a header row: what the trainer's eval.csv and the peers'
// score files are. No quoting: none of these files quote a field, and a quote is refused rather
// than misread.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace skipframe {

class CsvTable {
 public:
  // Reads `path`; throws UsageError when it cannot be read, is empty, or a row has a different
  // number of fields than the header (naming the file and line).
  static CsvTable read(const std::filesystem::path& path);
  // Parses text; `source` names it in messages.
  static CsvTable parse(const std::string& text, const std::string& source);

  const std::vector<std::string>& header() const { return header_; }
  std::size_t row_count() const { return rows_.size(); }
  const std::string& source() const { return source_; }
  // The 1-based line of row `row` in the file, for messages.
  int line_of(std::size_t row) const { return lines_[row]; }
  // True when the file ended without a newline after its last row: a writer may still be appending.
  bool last_row_unterminated() const { return last_row_unterminated_; }
  // False only for a last row cut short (fewer fields than the header) with no newline after it.
  bool row_has_every_field(std::size_t row) const { return rows_[row].size() == header_.size(); }
  // Drops the last row (a half-written line of a file still being written).
  void drop_last_row();

  // Index of the column named `name`, if present.
  std::optional<std::size_t> find_column(const std::string& name) const;
  // Index of the column named `name`; throws UsageError naming the file and its header otherwise.
  std::size_t column(const std::string& name) const;

  const std::string& text(std::size_t row, std::size_t column) const { return field_at(row, column); }
  // The field as a finite number / an integer; throws UsageError naming file, line, column and value.
  double number(std::size_t row, std::size_t column) const;
  std::int64_t integer(std::size_t row, std::size_t column) const;

 private:
  const std::string& field_at(std::size_t row, std::size_t column) const;

  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
  bool last_row_unterminated_ = false;
};

}  // namespace skipframe
