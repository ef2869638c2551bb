#pragma once
// An append-only CSV log (eval.csv, train.csv). Each row is flushed and fsync'd when written, so a
// killed run loses at most the row being written; a resumed run reopens the file, drops any
// partial last line and rows past the checkpoint's row count, and appends.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace skipframe {

class DurableAppendFile;

class CsvLog {
 public:
  // Creates `path` with `columns` as the header (refusing an existing file), or, with resume,
  // keeps its first `keep_rows` data rows and appends after them. The header must match.
  CsvLog(const std::filesystem::path& path, std::vector<std::string> columns, bool resume = false,
         std::size_t keep_rows = 0);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // Values in column order; numbers are written with up to 10 significant digits.
  void write(const std::vector<double>& values);
  std::size_t rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::unique_ptr<DurableAppendFile> file_;
  std::size_t rows_ = 0;
};

// How many complete data rows, from the top of the CSV at `path`, have a first value of at most
// `limit` (0 for a missing file): the rows a log keeps when a run resumes from the checkpoint at
// env step `limit`.
std::size_t csv_rows_up_to(const std::filesystem::path& path, double limit);

}  // namespace skipframe
