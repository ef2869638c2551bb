// Checkpoints and `train --resume`: the real program, killed with SIGKILL at random points and
// resumed each time, ends with the logs of the uninterrupted run (wall-clock columns aside); bad
// or half-written checkpoints are refused or ignored without touching the run.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/util/state_archive.h"
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include "core/util/errors.h"
#include "core/trainer/checkpoint.h"
#include "experiments/run/training_run.h"
#include "tests/checkpoint_relisting.h"
#include "tests/training/run_fixtures.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::fresh_run_dir;
using testing::read_csv;
using testing::slurp;
using testing::relist_checkpoint_file;

// ---- the program as a child process ----

struct Child {
  pid_t pid = -1;
  int err_fd = -1;  // the child's stderr
};

Child spawn_skipframe(const std::vector<std::string>& arguments) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDIN_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(SKIPFRAME_BINARY));
    for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    ::execv(SKIPFRAME_BINARY, argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

// Reads the child's stderr until `lines` lines have come (or it closes), then waits `delay_ms` and
// kills it with SIGKILL. Returns its exit status, or -1 when the kill got it. `log` collects what it
// printed.
int kill_after(Child child, int lines, int delay_ms, std::string& log) {
  int seen = 0;
  char c;
  while (seen < lines && ::read(child.err_fd, &c, 1) == 1) {
    log += c;
    if (c == '\n') ++seen;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  ::kill(child.pid, SIGKILL);
  int status = 0;
  ::waitpid(child.pid, &status, 0);
  // Drain what it wrote before dying (for the failure message).
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(child.err_fd, buffer, sizeof buffer)) > 0) log.append(buffer, n);
  ::close(child.err_fd);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_to_end(Child child, std::string& log) {
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(child.err_fd, buffer, sizeof buffer)) > 0) log.append(buffer, n);
  ::close(child.err_fd);
  int status = 0;
  ::waitpid(child.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// ---- logs ----

using Table = std::vector<std::vector<std::string>>;

// The table without the named (wall-clock) columns.
Table without(Table table, const std::vector<std::string>& columns) {
  if (table.empty()) return table;
  std::vector<std::size_t> drop;
  for (std::size_t i = 0; i < table[0].size(); ++i) {
    if (std::find(columns.begin(), columns.end(), table[0][i]) != columns.end()) drop.push_back(i);
  }
  for (auto& row : table) {
    for (auto it = drop.rbegin(); it != drop.rend(); ++it) {
      if (*it < row.size()) row.erase(row.begin() + static_cast<long>(*it));
    }
  }
  return table;
}

std::vector<std::string> column(const Table& table, const std::string& name) {
  std::vector<std::string> values;
  const auto at = std::find(table[0].begin(), table[0].end(), name) - table[0].begin();
  for (std::size_t row = 1; row < table.size(); ++row) values.push_back(table[row][at]);
  return values;
}

// ---- runs ----

Config state_run() {
  Config config = testing::state_cartpole_run("sac_idm", 2, 2400, 600);
  config.set_int("run.log_every", 200);
  config.set_int("run.checkpoint_every", 300);  // not a multiple of K = 8: inside episodes
  config.set_int("env.action_repeat", 8);
  config.set_int("train.seed_agent_steps", 20);
  config.set_int("train.batch_size", 16);
  config.set_int("buffer.d1_capacity", 1000);
  config.set_int("buffer.d2_capacity", 7000);
  config.set_int("agent.hidden_dim", 64);
  config.set_int("agent.feature_dim", 16);
  config.set_int("agent.idm_hidden_dim", 32);
  return config;
}

Config pixel_run() {
  Config config = testing::tiny_pixel_run("sac_idm", 4);
  config.set_int("run.threads", 1);
  config.set_string("env.render_quality", "fast");
  config.set_int("run.checkpoint_every", 100);
  return config;
}

fs::path write_config(const fs::path& dir, const Config& config) {
  const fs::path file = dir / "input.toml";
  std::ofstream(file) << config.to_toml();
  return file;
}

// The reference run, then the same run killed `kills` times at random points and resumed each
// time; both must end with the same logs.
void check_killed_and_resumed(const std::string& name, const Config& config, int kills, std::uint32_t seed) {
  const fs::path scratch = fresh_run_dir(name + "_" + std::to_string(::getpid()));
  const fs::path config_file = write_config(scratch, config);
  const fs::path reference = scratch / "reference", resumed = scratch / "resumed";
  // The uninterrupted run, by the program too: this test binary registers relabelers and agents
  // of its own, which would give its runs more probe columns than the program's.
  std::string reference_log;
  ASSERT_EQ(run_to_end(spawn_skipframe({"train", "--config", config_file.string(), "--out", reference.string()}),
                       reference_log),
            0)
      << reference_log;

  // SKIPFRAME_KILL_SEED=N draws other kill points (soak testing); the draws are printed.
  if (const char* text = std::getenv("SKIPFRAME_KILL_SEED")) seed = static_cast<std::uint32_t>(std::stoul(text));
  std::mt19937 random(seed);
  std::string history;
  for (int kill = 0; kill <= kills; ++kill) {
    std::vector<std::string> arguments = {"train", "--resume", resumed.string()};
    if (kill == 0) arguments = {"train", "--config", config_file.string(), "--out", resumed.string()};
    Child child = spawn_skipframe(arguments);
    std::string child_log;
    if (kill == kills) {
      ASSERT_EQ(run_to_end(child, child_log), 0) << history << child_log;
      break;
    }
    // After 1-4 lines (evaluations, checkpoints, the resume line) and a further 0-150 ms: the kill
    // lands anywhere, inside an update, a checkpoint write or a log row.
    const int lines = std::uniform_int_distribution<int>(1, 4)(random);
    const int delay = std::uniform_int_distribution<int>(0, 150)(random);
    const int status = kill_after(child, lines, delay, child_log);
    history += "--- kill " + std::to_string(kill) + " after " + std::to_string(lines) + " lines + " +
               std::to_string(delay) + " ms (exit " + std::to_string(status) + ")\n" + child_log;
    if (status == 0) break;  // it finished before the kill: nothing left to resume
  }
  SCOPED_TRACE(history);
  for (std::size_t at = history.find("--- kill"); at != std::string::npos; at = history.find("--- kill", at + 1)) {
    std::cout << history.substr(at, history.find('\n', at) - at) << "\n";
  }

  const Table reference_eval = read_csv(reference / "eval.csv"), resumed_eval = read_csv(resumed / "eval.csv");
  EXPECT_EQ(without(resumed_eval, {"wall_s"}), without(reference_eval, {"wall_s"}));
  const Table reference_train = read_csv(reference / "train.csv"), resumed_train = read_csv(resumed / "train.csv");
  EXPECT_EQ(column(resumed_train, "env_step"), column(reference_train, "env_step"));
  EXPECT_EQ(without(resumed_train, {"wall_s", "env_steps_per_s"}), without(reference_train, {"wall_s", "env_steps_per_s"}));
  // timing.csv's rows stay one per train.csv row through every kill (its seconds differ, of course).
  EXPECT_EQ(column(read_csv(resumed / "timing.csv"), "env_step"), column(resumed_train, "env_step"));
  EXPECT_TRUE(fs::exists(resumed / "summary.json"));
  EXPECT_TRUE(fs::is_directory(resumed / "checkpoint"));
  for (const auto& entry : fs::directory_iterator(resumed)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  fs::remove_all(scratch);
}

TEST(CheckpointResume, StopSignalCheckpointsAndTheResumeEndsLikeTheUninterruptedRun) {
  // No scheduled checkpoint but the final one: whatever the resume finds was written on SIGTERM.
  Config config = state_run();
  config.set_int("run.checkpoint_every", 0);
  const fs::path scratch = fresh_run_dir("stop_signal_" + std::to_string(::getpid()));
  const fs::path config_file = write_config(scratch, config);
  const fs::path reference = scratch / "reference", stopped = scratch / "stopped";
  std::string reference_log;
  ASSERT_EQ(run_to_end(spawn_skipframe({"train", "--config", config_file.string(), "--out", reference.string()}),
                       reference_log),
            0)
      << reference_log;

  Child child = spawn_skipframe({"train", "--config", config_file.string(), "--out", stopped.string()});
  // The evaluation at env step 0, then the first progress rows: training is under way.
  std::string log;
  int lines = 0;
  char c;
  while (lines < 2 && ::read(child.err_fd, &c, 1) == 1) {
    log += c;
    if (c == '\n') ++lines;
  }
  // And its first train.csv row: stopped before it, the resume would time every row, and a loaded
  // machine can get the signal there first.
  const auto has_train_row = [&] {
    std::ifstream in(stopped / "train.csv");
    int rows = 0;
    for (std::string line; std::getline(in, line);) ++rows;
    return rows >= 2;  // the header and a row
  };
  for (int wait = 0; wait < 6000 && !has_train_row(); ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(child.pid, SIGTERM);
  const int status = run_to_end(child, log);
  if (status == 0) GTEST_SKIP() << "the run finished before the signal reached it:\n" << log;
  ASSERT_EQ(status, 128 + SIGTERM) << log;
  EXPECT_NE(log.find("stopped by signal 15 at env step"), std::string::npos) << log;
  EXPECT_NE(log.find("train --resume " + stopped.string()), std::string::npos) << log;
  ASSERT_TRUE(find_checkpoint(stopped).has_value()) << log;
  EXPECT_FALSE(fs::exists(stopped / "summary.json"));

  const auto train_rows = [](const fs::path& run) { return column(read_csv(run / "train.csv"), "env_step").size(); };
  if (train_rows(stopped) == train_rows(reference)) {
    GTEST_SKIP() << "the signal came after the last train.csv row: the resume would time none\n" << log;
  }

  // As if the run had been started by a build that wrote no timing.csv: the resume starts one.
  fs::remove(stopped / "timing.csv");
  std::string resume_log;
  ASSERT_EQ(run_to_end(spawn_skipframe({"train", "--resume", stopped.string()}), resume_log), 0) << resume_log;
  EXPECT_EQ(resume_log.find("from scratch"), std::string::npos) << resume_log;
  EXPECT_EQ(without(read_csv(stopped / "eval.csv"), {"wall_s"}), without(read_csv(reference / "eval.csv"), {"wall_s"}));
  EXPECT_EQ(without(read_csv(stopped / "train.csv"), {"wall_s", "env_steps_per_s"}),
            without(read_csv(reference / "train.csv"), {"wall_s", "env_steps_per_s"}));
  // Its rows are the train.csv rows written after the resume: the last ones.
  const std::vector<std::string> train_steps = column(read_csv(stopped / "train.csv"), "env_step");
  const std::vector<std::string> timed_steps = column(read_csv(stopped / "timing.csv"), "env_step");
  ASSERT_FALSE(timed_steps.empty());
  ASSERT_LT(timed_steps.size(), train_steps.size());
  EXPECT_TRUE(std::equal(timed_steps.begin(), timed_steps.end(), train_steps.end() - static_cast<long>(timed_steps.size())));
  EXPECT_TRUE(fs::exists(stopped / "summary.json"));
  fs::remove_all(scratch);
}

TEST(CheckpointResume, StateRunKilledAtRandomPointsEndsLikeTheUninterruptedRun) {
  check_killed_and_resumed("kill_states", state_run(), 3, 11);
}

// reacher-easy moves its target in the model at every reset, which the resume's replay must
// redo; and the window average, whose D2 the checkpoint carries.
TEST(CheckpointResume, ReacherStateRunKilledAtRandomPointsEndsLikeTheUninterruptedRun) {
  Config config = state_run();
  config.set_string("run.task", "reacher-easy");
  config.set_string("run.method", "sac_avg");
  config.set_int("env.action_repeat", 4);
  check_killed_and_resumed("kill_reacher_states", config, 3, 13);
}

TEST(CheckpointResume, PixelRunKilledAtRandomPointsEndsLikeTheUninterruptedRun) {
  check_killed_and_resumed("kill_pixels", pixel_run(), 2, 12);
}

// The oracle's stored labels travel in replay.bin and its running scale in trainer.bin: after
// SIGKILLs the resumed run labels, and so trains, exactly as the uninterrupted one.
TEST(CheckpointResume, OracleStateRunKilledAtRandomPointsEndsLikeTheUninterruptedRun) {
  Config config = state_run();
  config.set_string("run.method", "sac_oracle");
  config.set_int("run.env_steps", 1200);  // its labels cost a window search each
  check_killed_and_resumed("kill_oracle", config, 2, 16);
}

// DrQ's extra augmentation draws per update and cutout's boxes: both generators travel with the
// checkpoint, so the resumed run draws what the uninterrupted one did.
TEST(CheckpointResume, DrqWithCutoutPixelRunKilledAtRandomPointsEndsLikeTheUninterruptedRun) {
  Config config = pixel_run();
  config.set_string("run.method", "drq_idm");
  config.set_string("method.augmentation", "cutout");
  config.set_int("augment.max_size", 12);
  check_killed_and_resumed("kill_drq_cutout", config, 2, 15);
}

// Checkpoints by wall time only (none by env steps): they land wherever the clock says, and a kill
// after any of them resumes to the uninterrupted run's logs.
Config timed_checkpoint_run() {
  Config config = state_run();
  config.set_int("run.checkpoint_every", 0);
  config.set_double("run.checkpoint_every_s", 0.05);
  return config;
}

TEST(CheckpointResume, CheckpointsByWallTimeFallBetweenScheduledOnes) {
  const fs::path scratch = fresh_run_dir("timed_" + std::to_string(::getpid()));
  const fs::path config_file = write_config(scratch, timed_checkpoint_run());
  std::string log;
  ASSERT_EQ(run_to_end(spawn_skipframe({"train", "--config", config_file.string(), "--out", (scratch / "run").string()}), log), 0)
      << log;
  // The run takes seconds: many checkpoints 0.05 s apart, then the final one at env step 2400.
  int checkpoints = 0;
  for (auto at = log.find("checkpoint at env step"); at != std::string::npos; at = log.find("checkpoint at env step", at + 1)) {
    ++checkpoints;
  }
  EXPECT_GE(checkpoints, 3) << log;
  EXPECT_NE(log.find("checkpoint at env step 2400:"), std::string::npos) << log;
  // Without the time limit only the final one is written.
  Config untimed = timed_checkpoint_run();
  untimed.set_double("run.checkpoint_every_s", 0);
  fs::create_directories(scratch / "untimed");
  const fs::path untimed_file = write_config(scratch / "untimed", untimed);
  std::string untimed_log;
  ASSERT_EQ(run_to_end(spawn_skipframe({"train", "--config", untimed_file.string(), "--out", (scratch / "untimed" / "run").string()}),
                       untimed_log),
            0)
      << untimed_log;
  EXPECT_EQ(untimed_log.find("checkpoint at env step"), untimed_log.rfind("checkpoint at env step")) << untimed_log;
  fs::remove_all(scratch);
}

TEST(CheckpointResume, RunCheckpointedByWallTimeKilledAtRandomPointsEndsLikeTheUninterruptedRun) {
  check_killed_and_resumed("kill_timed", timed_checkpoint_run(), 3, 13);
}

// ---- refusals: one error line, exit 2, the directory unchanged but for run.log ----

// Every file but run.log, which records each attempt (the refused one included).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(entry.path(), dir).string();
    if (entry.is_regular_file() && name != "run.log") files[name] = slurp(entry.path());
  }
  return files;
}

// run.log's last line: the refusal, as the program printed it.
void expect_logged_refusal(const fs::path& dir, const std::string& message_part) {
  const std::string log = slurp(dir / "run.log");
  const std::size_t last = log.rfind('\n', log.size() >= 2 ? log.size() - 2 : 0);
  const std::string line = log.substr(last == std::string::npos ? 0 : last + 1);
  EXPECT_EQ(line.rfind("skipframe: error: ", 0), 0u) << line;
  EXPECT_NE(line.find(message_part), std::string::npos) << line;
}

class FinishedStateRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fresh_run_dir("finished_" + std::to_string(::getpid())));
    Config config = state_run();
    config.set_int("run.env_steps", 400);
    fs::create_directories(*dir_ / "run");
    execute_run(prepare_run(config), *dir_ / "run");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  // A copy of the finished run without summary.json: resumable from its final checkpoint.
  fs::path unfinished_copy(const std::string& name) {
    const fs::path copy = *dir_ / name;
    fs::remove_all(copy);
    fs::copy(*dir_ / "run", copy, fs::copy_options::recursive);
    fs::remove(copy / "summary.json");
    return copy;
  }
  static fs::path* dir_;
};
fs::path* FinishedStateRun::dir_ = nullptr;

// In this process, through resume_run (what `train --resume` calls after its own checks).
void expect_refused_in_process(const fs::path& dir, const std::string& message_part) {
  const auto before = snapshot(dir);
  const std::string log_before = fs::exists(dir / "run.log") ? slurp(dir / "run.log") : "";
  try {
    resume_run(prepare_run(Config::load_file(dir / "config.toml")), dir);
    ADD_FAILURE() << "resume of " << dir << " was not refused";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
  }
  EXPECT_EQ(snapshot(dir), before) << "the refused resume changed " << dir;
  if (fs::exists(dir / "run.log") && slurp(dir / "run.log") != log_before) expect_logged_refusal(dir, message_part);
}

// Through the program: one error line, exit status 2.
void expect_refused(const fs::path& dir, const std::string& message_part) {
  const auto before = snapshot(dir);
  const std::string log_before = fs::exists(dir / "run.log") ? slurp(dir / "run.log") : "";
  std::string log;
  EXPECT_EQ(run_to_end(spawn_skipframe({"train", "--resume", dir.string()}), log), 2) << log;
  EXPECT_NE(log.find("skipframe: error: "), std::string::npos) << log;
  EXPECT_NE(log.find(message_part), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_EQ(snapshot(dir), before) << "the refused resume changed " << dir;
  if (fs::exists(dir / "run.log") && slurp(dir / "run.log") != log_before) expect_logged_refusal(dir, message_part);
}

TEST_F(FinishedStateRun, ResumeOfAFinishedRunSaysSoAndChangesNothing) {
  const auto before = snapshot(*dir_ / "run");
  std::string log;
  EXPECT_EQ(run_to_end(spawn_skipframe({"train", "--resume", (*dir_ / "run").string()}), log), 0) << log;
  EXPECT_EQ(snapshot(*dir_ / "run"), before);
}

TEST_F(FinishedStateRun, ResumeFromTheFinalCheckpointOnlyWritesTheSummary) {
  const fs::path copy = unfinished_copy("final_checkpoint");
  const std::string eval = slurp(copy / "eval.csv"), train = slurp(copy / "train.csv");
  const TrainingSummary summary = resume_run(prepare_run(Config::load_file(copy / "config.toml")), copy);
  EXPECT_EQ(summary.env_steps, 400);
  EXPECT_EQ(slurp(copy / "checkpoint" / "MANIFEST.json"), slurp(*dir_ / "run" / "checkpoint" / "MANIFEST.json"))
      << "the final checkpoint was written again";
  EXPECT_TRUE(fs::exists(copy / "summary.json"));
  EXPECT_EQ(slurp(copy / "eval.csv"), eval);
  EXPECT_EQ(slurp(copy / "train.csv"), train);
}

TEST_F(FinishedStateRun, WithoutACheckpointTheRunStartsAgainFromScratch) {
  // Killed before its first checkpoint, mid-row: the logs are dropped and the run redone.
  const fs::path copy = unfinished_copy("no_checkpoint");
  fs::remove_all(copy / "checkpoint");
  std::ofstream(copy / "eval.csv", std::ios::app) << "400,12";
  resume_run(prepare_run(Config::load_file(copy / "config.toml")), copy);
  EXPECT_EQ(without(read_csv(copy / "eval.csv"), {"wall_s"}), without(read_csv(*dir_ / "run" / "eval.csv"), {"wall_s"}));
  EXPECT_EQ(without(read_csv(copy / "train.csv"), {"wall_s", "env_steps_per_s"}),
            without(read_csv(*dir_ / "run" / "train.csv"), {"wall_s", "env_steps_per_s"}));
  EXPECT_TRUE(fs::exists(copy / "summary.json"));
}

TEST_F(FinishedStateRun, CorruptCheckpointIsRefused) {
  const fs::path copy = unfinished_copy("corrupt");
  {
    std::fstream file(copy / "checkpoint" / "replay.bin", std::ios::in | std::ios::out | std::ios::binary);
    file.seekg(100);
    const char byte = static_cast<char>(file.get());
    file.seekp(100);
    file.put(static_cast<char>(byte ^ 0x5a));
  }
  expect_refused(copy, "does not match the hash");
}

TEST_F(FinishedStateRun, CheckpointWithoutItsManifestIsRefused) {
  const fs::path copy = unfinished_copy("no_manifest");
  fs::remove(copy / "checkpoint" / "MANIFEST.json");
  expect_refused_in_process(copy, "has no MANIFEST.json");
}

TEST_F(FinishedStateRun, TruncatedCheckpointFileIsRefused) {
  const fs::path copy = unfinished_copy("truncated");
  fs::resize_file(copy / "checkpoint" / "agent.pt", fs::file_size(copy / "checkpoint" / "agent.pt") / 2);
  expect_refused_in_process(copy, "agent.pt has");
}

// Replaces the first `from` in `file` with `to` (a fatal failure when `file` has no `from`).
void replace_first(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = slurp(file);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file << ":\n" << text;
  text.replace(at, from.size(), to);
  std::ofstream(file) << text;
}

TEST_F(FinishedStateRun, EditedConfigIsRefused) {
  const fs::path copy = unfinished_copy("edited");
  ASSERT_NO_FATAL_FAILURE(replace_first(copy / "config.toml", "seed = 2", "seed = 3"));
  expect_refused_in_process(copy, "run.seed");
}

// Makes a run copy look begun by a binary older than the setting on `key_line` (e.g.
// "checkpoint_every_s = "): neither its config.toml nor its checkpoint's names the key, and the
// manifest is the one that binary would have written for that checkpoint config.
void written_before_setting(const fs::path& copy, const std::string& key_line) {
  for (const fs::path& file : {copy / "config.toml", copy / "checkpoint" / "config.toml"}) {
    std::string text = slurp(file);
    const auto at = text.find("\n" + key_line);
    ASSERT_NE(at, std::string::npos) << text;
    text.erase(at + 1, text.find('\n', at + 1) - at);
    std::ofstream(file) << text;
  }
  relist_checkpoint_file(copy, "config.toml");
}

// Such a run resumes, the missing key counting as its default.
TEST_F(FinishedStateRun, CheckpointOlderThanATrainerSettingResumes) {
  const fs::path copy = unfinished_copy("older_binary");
  ASSERT_NO_FATAL_FAILURE(written_before_setting(copy, "checkpoint_every_s = "));
  const TrainingSummary summary = resume_run(prepare_run(Config::load_file(copy / "config.toml")), copy);
  EXPECT_EQ(summary.env_steps, 400);
  EXPECT_TRUE(fs::exists(copy / "summary.json"));
}

// The same for an agent setting: the checkpoint's settings are resolved as the run's are.
TEST_F(FinishedStateRun, CheckpointOlderThanAnAgentSettingResumes) {
  const fs::path copy = unfinished_copy("older_binary_agent");
  ASSERT_NO_FATAL_FAILURE(written_before_setting(copy, "channels_last = "));
  ASSERT_EQ(slurp(copy / "checkpoint" / "config.toml").find("channels_last"), std::string::npos);
  const TrainingSummary summary = resume_run(prepare_run(Config::load_file(copy / "config.toml")), copy);
  EXPECT_EQ(summary.env_steps, 400);
  EXPECT_TRUE(fs::exists(copy / "summary.json"));
}

// A checkpoint whose settings this build cannot resolve is refused, naming the checkpoint's file.
TEST_F(FinishedStateRun, CheckpointWhoseSettingsDoNotResolveIsRefused) {
  const fs::path copy = unfinished_copy("unresolvable");
  ASSERT_NO_FATAL_FAILURE(replace_first(copy / "checkpoint" / "config.toml", "\nhidden_dim = ",
                                        "\nno_such_setting = 1\nhidden_dim = "));
  relist_checkpoint_file(copy, "config.toml");
  expect_refused_in_process(copy, "agent.no_such_setting");
}

// Such a run is still refused when a setting its checkpoint does name differs.
TEST_F(FinishedStateRun, CheckpointOlderThanATrainerSettingIsRefusedWhenAnotherSettingDiffers) {
  const fs::path copy = unfinished_copy("older_binary_edited");
  ASSERT_NO_FATAL_FAILURE(written_before_setting(copy, "checkpoint_every_s = "));
  ASSERT_NO_FATAL_FAILURE(replace_first(copy / "config.toml", "seed = 2", "seed = 3"));
  expect_refused_in_process(copy, "run.seed");
}

// A checkpoint whose saved observation is not the one its open episode replays to (here a NaN,
// as a stray write would leave) is refused instead of acting on it.
TEST_F(FinishedStateRun, CheckpointWhoseObservationDisagreesWithItsEpisodeIsRefused) {
  const fs::path copy = unfinished_copy("bad_observation");
  const fs::path state = copy / "checkpoint" / "trainer.bin";
  // The newest frame's last value of the saved observation stack, rewritten whole (the archive's
  // hash would refuse a flipped byte before the observation is compared).
  const StateArchiveReader saved(state);
  std::vector<float> observation = saved.get_floats("episode.observation.states");
  observation.back() = std::nanf("");
  StateArchiveWriter rewritten(saved);
  rewritten.put_floats("episode.observation.states", observation);
  rewritten.write(state);
  relist_checkpoint_file(copy, "trainer.bin");
  expect_refused_in_process(copy, "trainer.bin is corrupt: its observation value");
}

// A run begun by a build with other columns (another relabeler registered: another probe
// candidate) resumes keeping its own header; each column is filled by name.
TEST_F(FinishedStateRun, ResumeKeepsTheColumnsTheRunWasBegunWith) {
  const fs::path copy = unfinished_copy("other_columns");
  Table train = read_csv(copy / "train.csv");
  std::string text;
  for (std::size_t row = 0; row < train.size(); ++row) {
    train[row].insert(train[row].begin() + 5, row == 0 ? "probe_gone_state_error" : "0.5");
    for (std::size_t i = 0; i < train[row].size(); ++i) text += (i ? "," : "") + train[row][i];
    text += "\n";
  }
  std::ofstream(copy / "train.csv") << text;
  std::string log;
  ASSERT_EQ(run_to_end(spawn_skipframe({"train", "--resume", copy.string()}), log), 0) << log;
  EXPECT_NE(log.find("keeps the columns it was begun with"), std::string::npos) << log;
  const Table resumed = read_csv(copy / "train.csv");
  EXPECT_EQ(resumed[0], train[0]);
  for (std::size_t row = 1; row < resumed.size(); ++row) EXPECT_EQ(resumed[row].size(), train[0].size());
}

TEST_F(FinishedStateRun, HalfWrittenCheckpointDirectoryIsIgnored) {
  // A process killed while writing leaves checkpoint.tmp-*: it is never loaded, and removed.
  const fs::path copy = unfinished_copy("half_written");
  fs::create_directory(copy / "checkpoint.tmp-99999-0");
  std::ofstream(copy / "checkpoint.tmp-99999-0" / "agent.pt") << "half";
  EXPECT_TRUE(find_checkpoint(copy).has_value());
  resume_run(prepare_run(Config::load_file(copy / "config.toml")), copy);
  EXPECT_FALSE(fs::exists(copy / "checkpoint.tmp-99999-0"));
  EXPECT_TRUE(fs::exists(copy / "summary.json"));
}

TEST_F(FinishedStateRun, OnlyAHalfWrittenCheckpointMeansNoCheckpoint) {
  const fs::path copy = unfinished_copy("only_temporary");
  fs::rename(copy / "checkpoint", copy / "checkpoint.tmp-99999-1");
  fs::remove(copy / "checkpoint.tmp-99999-1" / "MANIFEST.json");
  EXPECT_FALSE(find_checkpoint(copy).has_value());
  EXPECT_FALSE(has_checkpoint(copy));
}

// The last agent step overshoots a budget that is not a multiple of K (504 of 500 at K = 8): a run
// killed between its final checkpoint and summary.json still resumes, and only writes the summary.
TEST(CheckpointResume, AFinalCheckpointPastTheBudgetResumes) {
  Config config = state_run();
  config.set_int("run.env_steps", 500);
  config.set_int("run.checkpoint_every", 0);
  const fs::path dir = fresh_run_dir("overshoot_" + std::to_string(::getpid()));
  const TrainingSummary first = execute_run(prepare_run(config), dir);
  ASSERT_EQ(first.env_steps, 504);
  fs::remove(dir / "summary.json");
  const TrainingSummary resumed = resume_run(prepare_run(Config::load_file(dir / "config.toml")), dir);
  EXPECT_EQ(resumed.env_steps, 504);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}

TEST(CheckpointResume, ResumeOfADirectoryThatIsNotARunIsRefused) {
  const fs::path dir = fresh_run_dir("not_a_run_" + std::to_string(::getpid()));
  std::ofstream(dir / "notes.txt") << "hello";
  expect_refused(dir, "not a run directory");
  std::string log;
  EXPECT_EQ(run_to_end(spawn_skipframe({"train", "--resume", (dir / "missing").string()}), log), 2) << log;
  EXPECT_NE(log.find("no such directory"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "missing"));
  fs::remove_all(dir);
}

TEST(CheckpointResume, ResumeTakesNoOtherOption) {
  std::string log;
  EXPECT_EQ(run_to_end(spawn_skipframe({"train", "--resume", "/tmp", "--seed", "3"}), log), 2) << log;
  EXPECT_NE(log.find("excludes"), std::string::npos) << log;
}

}  // namespace
}  // namespace skipframe
