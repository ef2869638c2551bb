#include "experiments/sweep/sweep_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#include "core/util/stop_signals.h"
#include "core/trainer/checkpoint.h"
#include "core/util/stopwatch.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

// Appends `from` to `to` and removes `from`.
void append_and_remove(const fs::path& from, const fs::path& to) {
  {
    std::ifstream in(from, std::ios::binary);
    std::ofstream out(to, std::ios::binary | std::ios::app);
    out << in.rdbuf();
  }
  fs::remove(from);
}

// A fresh run whose earlier attempt left only a log (it failed before training started): the log
// goes back to DIR/logs/ so that `train --out` finds the directory empty.
void clear_for_fresh_start(const SweepRun& run) {
  if (!fs::exists(run.dir) || run_directory_in_use(run.dir)) return;  // another process's now
  if (fs::exists(run.dir / "log.txt")) {
    fs::create_directories(run.fresh_log.parent_path());
    const fs::path earlier = run.fresh_log.string() + ".earlier";
    fs::rename(run.dir / "log.txt", earlier);
    append_and_remove(earlier, run.fresh_log);
  }
  std::error_code ignored;
  fs::remove(run.dir / ".lock", ignored);  // a run that failed before writing left only its lock
  if (fs::is_empty(run.dir)) fs::remove(run.dir);
}

// The log file a child writes: the run's own when it has a directory, DIR/logs/ otherwise.
fs::path log_file_for(const SweepRun& run, RunState state) {
  if (state == RunState::Interrupted) {
    // Output of a fresh attempt killed with the sweep before it could be moved.
    if (fs::exists(run.fresh_log)) append_and_remove(run.fresh_log, run.dir / "log.txt");
    return run.dir / "log.txt";
  }
  clear_for_fresh_start(run);
  fs::create_directories(run.fresh_log.parent_path());
  return run.fresh_log;
}

// How a run starts, as its line in the sweep's output says: an interrupted run that stopped before
// its first checkpoint is trained again from scratch (`train --resume` says so in the run's log).
std::string start_text(const fs::path& run_dir, RunState state) {
  if (state != RunState::Interrupted) return "from the start";
  if (!has_checkpoint(run_dir)) return "again from scratch: no checkpoint yet";
  const std::int64_t env_step = checkpoint_env_step(run_dir);
  return env_step > 0 ? fmt::format("resumes from its checkpoint at env step {}", env_step)
                      : "resumes from its checkpoint";
}

pid_t start_child(const std::vector<std::string>& command, const fs::path& log) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    fmt::print(stderr, "sweep: cannot open {}: {}\n", log.string(), std::strerror(errno));
    return -1;
  }
  const std::string header = fmt::format("# skipframe sweep: {}\n", shell_line(command));
  if (::write(fd, header.data(), header.size()) < 0) { /* the log is best effort */ }
  std::vector<char*> argv;
  for (const std::string& word : command) argv.push_back(const_cast<char*>(word.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Own process group: a terminal's Ctrl-C reaches only the sweep, which stops the children itself.
    ::setpgid(0, 0);
    // And a sweep that dies however it dies (SIGKILL included) takes its runs with it: each gets
    // SIGTERM, writes its checkpoint and stops, instead of training on as an orphan.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(143);  // the sweep died before the line above
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    ::dup2(null_fd, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(argv[0], argv.data());
    const std::string message = fmt::format("sweep: cannot run {}: {}\n", argv[0], std::strerror(errno));
    if (::write(2, message.data(), message.size()) < 0) { /* nothing left to report to */ }
    ::_exit(127);
  }
  ::close(fd);
  if (pid > 0) ::setpgid(pid, pid);  // also here, so that the group exists before any kill below
  return pid;
}

std::string final_return_text(const fs::path& run_dir) {
  const std::optional<RunSummary> summary = readable_run_summary(run_dir);
  if (!summary || !summary->final_eval_return) return "no summary";
  return fmt::format("final eval return {:.1f}", *summary->final_eval_return);
}

std::string duration_text(double seconds) {
  const auto total = static_cast<long long>(seconds + 0.5);
  if (total < 60) return fmt::format("{} s", total);
  if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}h{:02}m", total / 3600, total % 3600 / 60);
}

struct Child {
  std::size_t index;
  fs::path log;
  Stopwatch watch;
};

}  // namespace

SweepOutcome run_sweep(const std::vector<SweepRun>& runs, int jobs, double grace_s) {
  const StopSignals signals(StopSignals::Repeat::Ignore);
  SweepOutcome outcome;
  const std::size_t total = runs.size();
  std::size_t done = 0, next = 0;
  std::map<pid_t, Child> children;

  auto progress = [&](const SweepRun& run, const std::string& what) {
    ++done;
    fmt::print("[{}/{}] {}: {}\n", done, total, run.plan.run.name, what);
    std::fflush(stdout);
  };

  auto finish_child = [&](pid_t pid, int status) {
    const auto found = children.find(pid);
    if (found == children.end()) return;
    const Child child = found->second;
    children.erase(found);
    const SweepRun& run = runs[child.index];
    // A fresh run's log joins its directory, once train has made it.
    fs::path log = child.log;
    if (log == run.fresh_log && fs::is_directory(run.dir)) {
      append_and_remove(log, run.dir / "log.txt");
      log = run.dir / "log.txt";
    }
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && run_state(run.dir, run.plan.prepared.settings.env_steps) == RunState::Finished;
    if (ok) {
      ++outcome.finished;
      progress(run, fmt::format("finished in {}, {}", duration_text(child.watch.seconds()), final_return_text(run.dir)));
    } else if (stop_signal() != 0) {
      progress(run, fmt::format("stopped (continues with the next sweep); log {}", log.string()));
    } else if (run_directory_in_use(run.dir)) {
      // Another process took the run first (two sweeps into one --out): it is its, not a failure.
      ++outcome.elsewhere;
      progress(run, "another process is training it, left to it");
    } else if (run_state(run.dir, run.plan.prepared.settings.env_steps) == RunState::Finished) {
      ++outcome.skipped;
      progress(run, "finished by another process");
    } else {
      ++outcome.failed;
      const std::string how = WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                              : WIFSIGNALED(status) ? fmt::format("killed by signal {}", WTERMSIG(status))
                                                    : std::string("no summary.json");
      progress(run, fmt::format("FAILED ({}); log {}", WIFEXITED(status) && WEXITSTATUS(status) == 0 ? "no summary.json" : how,
                                log.string()));
    }
  };

  bool terminated = false;
  Stopwatch since_terminate;
  while (true) {
    while (stop_signal() == 0 && next < total && static_cast<int>(children.size()) < jobs) {
      const std::size_t index = next++;
      const SweepRun& run = runs[index];
      // Looked at again now: the planned state may be hours old, and other processes train too.
      const RunState state = run_state(run.dir, run.plan.prepared.settings.env_steps);
      if (state == RunState::Finished) {
        ++outcome.skipped;
        progress(run, "finished earlier, skipped");
        continue;
      }
      if (state == RunState::Running) {
        ++outcome.elsewhere;
        progress(run, "another process is training it, skipped");
        continue;
      }
      const std::vector<std::string> command =
          state == run.state ? run.argv : train_command(run, state, fs::path(run.argv.front()));
      const fs::path log = log_file_for(run, state);
      const pid_t pid = start_child(command, log);
      if (pid < 0) {
        ++outcome.failed;
        progress(run, "FAILED (could not start)");
        continue;
      }
      // Said when it starts, not only when it ends: a run can take hours, and a sweep's output is
      // often a file (nohup, a batch job) that would otherwise stay empty until then.
      fmt::print("started {} ({}, {} thread(s)); log {}\n", run.plan.run.name, start_text(run.dir, state),
                 state == RunState::New ? run.plan.prepared.settings.threads
                                        : recorded_run_threads(run.dir, run.plan.prepared.settings.threads),
                 log.string());
      std::fflush(stdout);
      children.emplace(pid, Child{index, log, Stopwatch()});
    }
    if (children.empty() && (next >= total || stop_signal() != 0)) break;

    if (stop_signal() != 0 && !terminated) {
      fmt::print(stderr, "sweep: stopping {} run(s) (signal {})\n", children.size(), static_cast<int>(stop_signal()));
      for (const auto& [pid, child] : children) ::kill(-pid, SIGTERM);
      terminated = true;
      since_terminate.restart();
    }
    if (terminated && since_terminate.seconds() > grace_s) {
      for (const auto& [pid, child] : children) ::kill(-pid, SIGKILL);
    }

    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      finish_child(pid, status);
      continue;
    }
    if (pid < 0 && errno == ECHILD) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // DIR/logs/ holds only the output of fresh runs that are still to be moved; drop it when empty.
  if (!runs.empty()) {
    std::error_code ignored;
    fs::remove(runs.front().fresh_log.parent_path(), ignored);  // fails, harmlessly, unless empty
  }
  outcome.interrupted = stop_signal() != 0;
  outcome.signal = stop_signal();
  return outcome;
}

}  // namespace skipframe
