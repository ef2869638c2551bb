// A run another process is training: its directory's lock (core/trainer/checkpoint.h) says so,
// and a sweep leaves the run to it instead of starting a second trainer that would fail.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "core/util/errors.h"
#include "core/trainer/checkpoint.h"
#include "experiments/sweep/sweep_plan.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("skipframe_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// DIR/<name>/config.toml, as `train` leaves it, with a checkpoint at `env_step`.
fs::path started_run(const fs::path& out, const std::string& name, int env_step) {
  const fs::path run = out / name;
  fs::create_directories(run / "checkpoint");
  std::ofstream(run / "config.toml") << "# a run's settings\n";
  std::ofstream(run / "checkpoint" / "MANIFEST.json")
      << R"({"format": 1, "env_step": )" << env_step << R"(, "files": []})";
  return run;
}

PlannedRun planned(const std::string& name, int seed) {
  PlannedRun run;
  run.run.name = name;
  run.prepared.settings.task = "cartpole-swingup";
  run.prepared.settings.method = "sac";
  run.prepared.settings.seed = seed;
  return run;
}

TEST(RunningRuns, AHeldLockMakesARunRunningAndItsReleaseInterrupted) {
  const fs::path out = fresh_dir("sweep_running_state");
  const fs::path run = started_run(out, "cartpole-swingup__sac__s1", 30000);
  EXPECT_FALSE(run_directory_in_use(run));
  EXPECT_EQ(run_state(run), RunState::Interrupted);
  EXPECT_FALSE(run_directory_in_use(out / "not_started")) << "no config.toml: nothing trains there";
  {
    const RunDirectoryLock trainer(run);
    EXPECT_TRUE(run_directory_in_use(run));
    EXPECT_EQ(run_state(run), RunState::Running);
    EXPECT_STREQ(to_string(RunState::Running), "running");
    // A second trainer is refused, naming the directory.
    try {
      const RunDirectoryLock second(run);
      ADD_FAILURE() << "two locks on one run directory";
    } catch (const UsageError& error) {
      EXPECT_NE(std::string(error.what()).find(run.string() + " is in use"), std::string::npos) << error.what();
    }
    const std::vector<SweepRun> sweep =
        plan_sweep({planned("cartpole-swingup__sac__s1", 1), planned("cartpole-swingup__sac__s2", 2)}, out, "/bin/sf");
    ASSERT_EQ(sweep.size(), 2u);
    EXPECT_EQ(sweep[0].plan.run.name, "cartpole-swingup__sac__s1");
    EXPECT_EQ(sweep[0].state, RunState::Running);
    EXPECT_EQ(sweep[0].checkpoint_env_step, 30000);
    EXPECT_EQ(sweep[0].argv, (std::vector<std::string>{"/bin/sf", "train", "--resume", run.string()}))
        << "what continues it once that process stops";
    EXPECT_EQ(sweep[0].logged_env_step, 0) << "no train.csv yet";
    EXPECT_EQ(sweep[1].state, RunState::New);
    // Where the other process has got to: train.csv's last complete row, not a line still being written.
    std::ofstream(run / "train.csv") << "env_step,agent_step\n1000,125\n45000,5625\n46";
    EXPECT_EQ(logged_env_step(run), 45000);
    EXPECT_EQ(plan_sweep({planned("cartpole-swingup__sac__s1", 1)}, out, "/bin/sf")[0].logged_env_step, 45000);
  }
  EXPECT_EQ(logged_env_step(out / "not_started"), 0);
  std::ofstream(run / "train.csv") << "not,a\ntable";
  EXPECT_EQ(logged_env_step(run), 0) << "unreadable: no progress, not an error";
  EXPECT_FALSE(run_directory_in_use(run)) << "the lock goes with its holder";
  EXPECT_EQ(run_state(run), RunState::Interrupted);
}

TEST(RunningRuns, ALockIsTakenWhileACheckHoldsItsSharedLockForAnInstant) {
  const fs::path out = fresh_dir("sweep_running_check");
  const fs::path run = started_run(out, "cartpole-swingup__sac__s1", 0);
  // What run_directory_in_use holds for an instant, here held for 100 ms by another descriptor.
  const int fd = ::open((run / "config.toml").c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_SH | LOCK_NB), 0);
  std::thread release([fd] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::close(fd);
  });
  std::optional<RunDirectoryLock> trainer;
  EXPECT_NO_THROW(trainer.emplace(run)) << "the trainer waits out the check";
  release.join();
  EXPECT_TRUE(run_directory_in_use(run));
}

SweepRun run_of(const std::string& method, int seed, RunState state) {
  SweepRun run;
  run.plan = planned(method + "__s" + std::to_string(seed), seed);
  run.plan.prepared.settings.method = method;
  run.state = state;
  return run;
}

TEST(RunningRuns, ARunningSeedCountsAsTakenInTheSeedBySeedOrder) {
  // sac's seed 1 is training elsewhere; sac_avg has nothing: sac_avg's seed 1 comes before sac's seed 2.
  std::vector<SweepRun> sweep = {run_of("sac", 1, RunState::Running), run_of("sac", 2, RunState::New),
                                 run_of("sac_avg", 1, RunState::New), run_of("sac_avg", 2, RunState::New)};
  order_seed_by_seed(sweep);
  std::vector<std::string> names;
  for (const SweepRun& run : sweep) names.push_back(run.plan.run.name);
  EXPECT_EQ(names, (std::vector<std::string>{"sac__s1", "sac_avg__s1", "sac__s2", "sac_avg__s2"}));
}

}  // namespace
}  // namespace skipframe
