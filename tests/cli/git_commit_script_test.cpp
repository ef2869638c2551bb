// cmake/write_git_commit.cmake, the build step that names the commit every binary and every run's
// summary.json report: run on checkouts in known states.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/util/run_program.h"
#include "core/util/text_file.h"
#include "tests/cli/program_runner.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

// Runs a program to completion; its output (stdout and stderr) comes back in `output`.
int run(const std::vector<std::string>& argv, const fs::path& scratch, std::string* output = nullptr) {
  const fs::path log = scratch / "program.log";
  const ProgramOutcome outcome = run_program(argv, log);
  if (!outcome.started) return -1;
  if (output != nullptr) *output = read_text_file(log);
  return outcome.exit_status;
}

// The commit the script writes into OUTPUT for the checkout in `source`.
std::string written_commit(const fs::path& source, const fs::path& output, const fs::path& scratch) {
  std::string log;
  const int status = run({SKIPFRAME_CMAKE_COMMAND, "-DSOURCE_DIR=" + source.string(), "-DOUTPUT=" + output.string(),
                          "-P", std::string(SKIPFRAME_SOURCE_DIR) + "/cmake/write_git_commit.cmake"},
                         scratch, &log);
  EXPECT_EQ(status, 0) << log;
  const std::string text = read_text_file(output);
  const std::string opening = "return \"";
  const auto begin = text.find(opening);
  if (begin == std::string::npos) return "(no return statement in: " + text + ")";
  const auto value = begin + opening.size();
  return text.substr(value, text.find('"', value) - value);
}

TEST(GitCommitScript, OutsideAGitCheckoutTheCommitIsUnknown) {
  const fs::path dir = testing::fresh_temp_dir("commit_plain");
  fs::create_directories(dir / "source");
  EXPECT_EQ(written_commit(dir / "source", dir / "git_commit.cpp", dir), "unknown");
}

TEST(GitCommitScript, NamesTheCommitAndMarksEditedCheckoutsDirty) {
  const fs::path dir = testing::fresh_temp_dir("commit_git");
  const fs::path repo = dir / "repo";
  fs::create_directories(repo);
  if (run({"git", "--version"}, dir) != 0) GTEST_SKIP() << "git is not installed";
  ASSERT_EQ(run({"git", "-C", repo.string(), "init", "-q"}, dir), 0);
  { std::ofstream(repo / "tracked.txt") << "one\n"; }
  ASSERT_EQ(run({"git", "-C", repo.string(), "add", "tracked.txt"}, dir), 0);
  ASSERT_EQ(run({"git", "-C", repo.string(), "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "first"}, dir), 0);
  std::string head;
  ASSERT_EQ(run({"git", "-C", repo.string(), "rev-parse", "--short", "HEAD"}, dir, &head), 0);
  head.erase(head.find_last_not_of("\n") + 1);
  ASSERT_FALSE(head.empty());

  const fs::path output = dir / "git_commit.cpp";
  EXPECT_EQ(written_commit(repo, output, dir), head);

  // Unchanged state: the file is left alone, so nothing that includes it rebuilds.
  const auto written_at = fs::last_write_time(output);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(written_commit(repo, output, dir), head);
  EXPECT_EQ(fs::last_write_time(output), written_at);

  { std::ofstream(repo / "untracked.txt") << "not part of the build\n"; }
  EXPECT_EQ(written_commit(repo, output, dir), head) << "untracked files do not make a build dirty";
  { std::ofstream(repo / "tracked.txt") << "two\n"; }
  EXPECT_EQ(written_commit(repo, output, dir), head + "-dirty");
}

}  // namespace
}  // namespace skipframe
