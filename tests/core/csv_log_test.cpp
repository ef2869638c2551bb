#include "core/util/csv_log.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/util/errors.h"

namespace skipframe {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path fresh_file(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("skipframe_csv_" + name + ".csv");
  std::filesystem::remove(path);
  return path;
}

TEST(CsvLog, WritesHeaderAndRows) {
  const auto path = fresh_file("rows");
  {
    CsvLog log(path, {"env_step", "return"});
    log.write({1000, 12.5});
    log.write({2000, 0.1234567890123});
    EXPECT_EQ(log.rows(), 2u);
  }
  EXPECT_EQ(slurp(path), "env_step,return\n1000,12.5\n2000,0.123456789\n");
}

TEST(CsvLog, RefusesToOverwriteAndToWriteRaggedRows) {
  const auto path = fresh_file("refuse");
  CsvLog log(path, {"a"});
  EXPECT_THROW(CsvLog(path, {"a"}), UsageError);
  EXPECT_THROW(log.write({1, 2}), std::logic_error);
}

TEST(CsvLog, ResumeKeepsCheckpointedRowsAndDropsTheRest) {
  const auto path = fresh_file("resume");
  std::ofstream(path) << "a,b\n1,2\n3,4\n5,6\n7,";  // a partial line from a kill
  {
    CsvLog log(path, {"a", "b"}, true, 2);
    log.write({9, 10});
  }
  EXPECT_EQ(slurp(path), "a,b\n1,2\n3,4\n9,10\n");
  EXPECT_THROW(CsvLog(path, {"a", "b"}, true, 10), UsageError);  // fewer rows than the checkpoint
  EXPECT_THROW(CsvLog(path, {"a", "c"}, true, 1), UsageError);   // another header
}

TEST(CsvRowsUpTo, CountsTheLeadingRowsAtOrBelowTheLimit) {
  const auto path = fresh_file("rows_up_to");
  std::ofstream(path) << "env_step,x\n100,1\n200,2\n300,3\n400,";  // the last line cut by a kill
  EXPECT_EQ(csv_rows_up_to(path, 200), 2u);
  EXPECT_EQ(csv_rows_up_to(path, 250), 2u);
  EXPECT_EQ(csv_rows_up_to(path, 50), 0u);
  EXPECT_EQ(csv_rows_up_to(path, 1e9), 3u);  // not the unterminated line
  EXPECT_EQ(csv_rows_up_to(fresh_file("rows_up_to_missing"), 1e9), 0u);
}

}  // namespace
}  // namespace skipframe
