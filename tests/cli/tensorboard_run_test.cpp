// A run's TensorBoard log, read back with the tests' own reader (tests/support/tensorboard_reader.h):
// every eval.csv and train.csv value at its env step, the settings as text, and after a run that
// stopped and resumed, exactly the records of the uninterrupted run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/program_runner.h"
#include "tests/support/tensorboard_reader.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::ProgramResult;
using testing::ReadEvent;
using testing::run_skipframe;
using testing::run_skipframe_with;
using testing::tiny_state_train;
using testing::slurp;
// The run's one event file.
fs::path event_file(const fs::path& run) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(run / "tb")) files.push_back(entry.path());
  EXPECT_EQ(files.size(), 1u) << run;
  return files.empty() ? fs::path() : files[0];
}

struct CsvRows {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

CsvRows read_csv(const fs::path& file) {
  CsvRows csv;
  std::istringstream lines(slurp(file));
  std::string line;
  std::getline(lines, line);
  std::stringstream names(line);
  for (std::string name; std::getline(names, name, ',');) csv.header.push_back(name);
  while (std::getline(lines, line)) {
    std::stringstream cells(line);
    std::vector<double> row;
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    csv.rows.push_back(row);
  }
  return csv;
}

// (step, tag) -> value of every scalar in the file.
std::map<std::pair<std::int64_t, std::string>, float> scalars_of(const std::vector<ReadEvent>& events) {
  std::map<std::pair<std::int64_t, std::string>, float> scalars;
  for (const ReadEvent& event : events) {
    for (const auto& value : event.values) {
      if (value.simple_value) {
        EXPECT_TRUE(scalars.emplace(std::make_pair(event.step, value.tag), *value.simple_value).second)
            << "two values for " << value.tag << " at " << event.step;
      }
    }
  }
  return scalars;
}

bool ends_with(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// What the events say apart from the clock: their wall times and the logs' wall-clock columns.
std::string without_wall_times(const std::vector<ReadEvent>& events) {
  std::ostringstream text;
  for (const ReadEvent& event : events) {
    text << event.step << " " << event.file_version.value_or("") << ":";
    for (const auto& value : event.values) {
      if (ends_with(value.tag, "/wall_s") || ends_with(value.tag, "/env_steps_per_s")) continue;
      text << " " << value.tag << "=";
      if (value.simple_value) text << *value.simple_value;
      for (const std::string& s : value.string_val) text << s;
    }
    text << "\n";
  }
  return text.str();
}

class TensorBoardRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing::fresh_temp_dir("tensorboard_run_" + std::to_string(::getpid())));
    const ProgramResult reference = run_skipframe(tiny_state_train(*root_ / "reference", 800));
    ASSERT_EQ(reference.exit_status, 0) << reference.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static fs::path* root_;
};
fs::path* TensorBoardRun::root_ = nullptr;

TEST_F(TensorBoardRun, HoldsEveryLoggedValueAtItsEnvStepAndTheSettings) {
  const fs::path run = *root_ / "reference";
  const std::vector<ReadEvent> events = testing::read_events(event_file(run));
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events[0].file_version.value_or(""), "brain.Event:2");
  // The settings, as text at step 0: the run's config.toml.
  ASSERT_EQ(events[1].values.size(), 1u);
  EXPECT_EQ(events[1].values[0].tag, "config");
  EXPECT_EQ(events[1].values[0].plugin_name, "text");
  ASSERT_EQ(events[1].values[0].string_val.size(), 1u);
  const std::string config = slurp(run / "config.toml");
  const std::string settings = config.substr(config.find("\n\n") + 2);  // below its "# skipframe ..." lines
  ASSERT_NE(settings.find("[run]"), std::string::npos) << config;
  EXPECT_NE(events[1].values[0].string_val[0].find(settings), std::string::npos);

  const auto scalars = scalars_of(events);
  std::size_t expected = 0;
  for (const auto& [log, group] : {std::make_pair("eval.csv", "eval"), std::make_pair("train.csv", "train")}) {
    const CsvRows csv = read_csv(run / log);
    ASSERT_FALSE(csv.rows.empty()) << log;
    for (const std::vector<double>& row : csv.rows) {
      for (std::size_t i = 1; i < row.size(); ++i) {
        const std::string tag = std::string(group) + "/" + csv.header[i];
        const auto found = scalars.find({static_cast<std::int64_t>(row[0]), tag});
        if (std::isnan(row[i])) {
          EXPECT_TRUE(found == scalars.end()) << tag << " is not measured at " << row[0] << ": no point";
          continue;
        }
        ++expected;
        ASSERT_TRUE(found != scalars.end()) << tag << " at env step " << row[0];
        // The CSV has 10 significant digits, the event a float.
        EXPECT_NEAR(found->second, row[i], 1e-6 * std::abs(row[i]) + 1e-30) << tag << " at env step " << row[0];
      }
    }
  }
  EXPECT_EQ(scalars.size(), expected) << "nothing but the logs' values";
  EXPECT_TRUE(scalars.count({800, "eval/episode_return_mean"}));
  EXPECT_TRUE(scalars.count({400, "train/critic_loss"}));
}

TEST_F(TensorBoardRun, AStoppedAndResumedRunHasTheUninterruptedRunsRecords) {
  const std::string reference = without_wall_times(testing::read_events(event_file(*root_ / "reference")));
  // The disk fills at eval.csv's third row (env step 800), after the checkpoint at 400 and the
  // train rows at 600 and 800: the resume must drop those rows' events and write them again once.
  const fs::path run = *root_ / "stopped";
  const std::string full = std::string("LD_PRELOAD=") + SKIPFRAME_WRITE_FAILURE_SHIM +
                           " SKIPFRAME_FAIL_WRITE_PATH=/eval.csv SKIPFRAME_FAIL_WRITE_AFTER=3";
  const ProgramResult stopped = run_skipframe_with(full, tiny_state_train(run, 800));
  ASSERT_EQ(stopped.exit_status, 2) << stopped.err;
  EXPECT_NE(without_wall_times(testing::read_events(event_file(run))).find("train/critic_loss"), std::string::npos);
  const ProgramResult resumed = run_skipframe("train --resume " + run.string());
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_EQ(without_wall_times(testing::read_events(event_file(run))), reference);

  // A lost checkpoint starts the run again from scratch: its TensorBoard log too.
  fs::remove_all(run / "checkpoint");
  fs::remove(run / "summary.json");
  ASSERT_EQ(run_skipframe("train --resume " + run.string()).exit_status, 0);
  EXPECT_EQ(without_wall_times(testing::read_events(event_file(run))), reference);
}

TEST_F(TensorBoardRun, ALostEventFileGoesOnInANewOneAndSaysSo) {
  const fs::path run = *root_ / "lost";
  fs::copy(*root_ / "reference", run, fs::copy_options::recursive);
  fs::remove(run / "summary.json");  // resumable from its final checkpoint
  fs::remove_all(run / "tb");
  const ProgramResult resumed = run_skipframe("train --resume " + run.string());
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("TensorBoard log goes on in a new file"), std::string::npos) << resumed.err;
  const std::vector<ReadEvent> events = testing::read_events(event_file(run));
  EXPECT_EQ(events[0].file_version.value_or(""), "brain.Event:2");
}

// A damaged event file does not stop the run: it is moved out of tb/ and the log goes on anew.
TEST_F(TensorBoardRun, ADamagedEventFileIsMovedAsideAndTheRunGoesOn) {
  const fs::path run = *root_ / "damaged";
  fs::copy(*root_ / "reference", run, fs::copy_options::recursive);
  fs::remove(run / "summary.json");  // resumable from its final checkpoint
  const fs::path damaged = event_file(run);
  {
    std::fstream file(damaged, std::ios::binary | std::ios::in | std::ios::out);
    file.seekp(200);
    const int byte = file.peek();
    file.seekp(200);
    file.put(static_cast<char>(byte ^ 0xff));
  }
  const ProgramResult resumed = run_skipframe("train --resume " + run.string());
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("is corrupt"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("goes on in a new file"), std::string::npos) << resumed.err;
  std::string moved = damaged.filename().string();
  moved.replace(moved.find("tfevents"), 8, "damaged");  // TensorBoard reads no file without "tfevents"
  EXPECT_TRUE(fs::exists(run / "tb.corrupt" / moved)) << moved;
  const std::vector<ReadEvent> events = testing::read_events(event_file(run));  // the new one, whole
  EXPECT_EQ(events[0].file_version.value_or(""), "brain.Event:2");
}

TEST(TensorBoardSetting, FalseWritesNoEventFile) {
  const fs::path root = testing::fresh_temp_dir("tensorboard_off_" + std::to_string(::getpid()));
  const ProgramResult run = run_skipframe(tiny_state_train(root / "off", 800) + " --set run.tensorboard=false");
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_FALSE(fs::exists(root / "off" / "tb"));
  EXPECT_TRUE(fs::exists(root / "off" / "eval.csv"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace skipframe
