// `skipframe sweep --preset P --out DIR [--only key=value[,value...] ...] [--jobs N] [--threads N] [--dry-run]
//  [--slurm [--slurm-opt=OPT ...] [--slurm-no-submit]]`: every (task, method, seed, variant) run of
// a preset into DIR/<run>/, as child processes of this program (experiments/sweep/sweep_runner.h), or as
// a Slurm job array (experiments/sweep/slurm_script.h). Finished runs are skipped, runs another process
// trains now are left to it, and interrupted ones continued, so running the same command again
// completes a sweep, and a second sweep into the same DIR (on other cores, or a dry run to see
// where the sweep stands) never collides with the first. Layout: experiments/sweep/sweep_plan.h.
#include <sched.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "core/util/errors.h"
#include "core/util/machine_description.h"
#include "experiments/bench/machine_cost_table.h"
#include "experiments/sweep/cost_calibration.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/setting_arguments.h"
#include "core/util/command_line.h"
#include "experiments/sweep/run_plan.h"
#include "experiments/sweep/slurm_script.h"
#include "experiments/sweep/sweep_plan.h"
#include "experiments/sweep/sweep_runner.h"

namespace skipframe {
namespace {

struct SweepArgs {
  std::string preset;
  std::string out;
  std::vector<std::string> only;
  std::vector<std::string> grid;
  SettingArguments settings;
  int jobs = 1;
  int threads = 0;
  bool dry_run = false;
  bool slurm = false;
  std::vector<std::string> slurm_options;
  bool slurm_no_submit = false;
  std::string costs;
};

int available_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// "task=cheetah-run" means run.task: the grid's own keys need no table.
std::vector<std::string> expand_filters(const std::vector<std::string>& filters) {
  std::vector<std::string> expanded;
  for (const std::string& filter : filters) {
    const auto equals = filter.find('=');
    const bool bare = equals != std::string::npos && filter.substr(0, equals).find('.') == std::string::npos;
    expanded.push_back(bare ? "run." + filter : filter);
  }
  return expanded;
}

std::string hours_text(double seconds) {
  if (seconds < 90) return fmt::format("{:.0f} s", seconds);
  return seconds < 3600 ? fmt::format("{:.0f} min", seconds / 60) : fmt::format("{:.1f} h", seconds / 3600);
}

// A finished run's line in a dry run: what it took, beside the table's estimate above it.
std::string finished_text(const std::optional<RunSummary>& summary, const std::string& this_machine) {
  if (!summary || !(summary->wall_s > 0.0)) return "(skipped)";
  const std::string threads = summary->threads > 0 ? fmt::format(" at {} thread(s)", summary->threads) : "";
  const std::string where = summary->machine.empty()         ? ""
                            : summary->machine == this_machine ? " on this machine"
                                                               : " on " + summary->machine;
  return fmt::format("(skipped; it took {} of wall time{}{})", hours_text(summary->wall_s), threads, where);
}

// What a dry run prints for a run to start: its settings inline as key=value words, so that the
// line runs as printed (the real sweep writes DIR/configs/<run>.toml first and passes that).
std::vector<std::string> pasteable_command(const SweepRun& run) {
  if (run.state != RunState::New) return run.argv;  // `train --resume DIR`: nothing else needed
  std::vector<std::string> argv = {run.argv.front(), "train", "--out", run.dir.string()};
  const Config& config = run.plan.run.config;
  for (const std::string& key : config.keys()) argv.push_back(key + "=" + config.value_argument(key));
  return argv;
}

void run_sweep_command(const SweepArgs& args) {
  if (args.jobs < 1) usage_error("--jobs {} must be at least 1", args.jobs);
  if (!args.slurm && (!args.slurm_options.empty() || args.slurm_no_submit)) {
    usage_error("--slurm-opt and --slurm-no-submit only apply with --slurm");
  }
  Preset preset = load_preset(args.preset);
  // Settings and grids from the command line are part of what this sweep is: sweep.toml records them.
  const std::vector<std::string> assignments = args.settings.assignments();
  std::vector<std::string> crossed_grids;
  preset = apply_list_grids(preset, args.grid, crossed_grids);  // seeds, tasks, methods: the preset's own lists
  apply_settings(preset.runs, assignments);
  preset.runs = expand_grid(preset.runs, crossed_grids);
  if (!assignments.empty()) preset.source.set_string_list("sweep.settings", assignments);
  if (!args.grid.empty()) preset.source.set_string_list("sweep.grid", args.grid);
  std::vector<PresetRun> runs = filter_runs(preset.runs, expand_filters(args.only));
  if (runs.empty()) {
    usage_error("--only {} matches none of preset {}'s {} runs", fmt::join(args.only, " --only "), preset.name,
                preset.runs.size());
  }
  // Threads per run: --threads, else the preset's run.threads, else the cores split between the
  // runs that run side by side (a Slurm task: 1, unless asked).
  const int split = args.slurm ? 1 : std::max(1, available_cores() / args.jobs);
  const auto set_threads = [&](std::vector<PresetRun>& some) {
    for (PresetRun& run : some) {
      if (args.threads > 0) run.config.set_int("run.threads", args.threads);
      else if (!run.config.contains("run.threads")) run.config.set_int("run.threads", split);
    }
  };
  set_threads(runs);
  // A Slurm job runs on other machines than this one: its --time comes from the shipped table
  // (a bound, slurm_script.h) unless --costs or SKIPFRAME_COST_TABLE names one measured there.
  const ChosenCostTable chosen = choose_cost_table(
      args.costs, nullptr, nullptr, args.slurm ? CostTableFallback::Shipped : CostTableFallback::ThisMachine);
  const CostTable& costs = chosen.table;
  const std::vector<PlannedRun> planned = plan_runs(runs, &costs);
  const std::filesystem::path program = current_program();
  std::vector<SweepRun> sweep = plan_sweep(planned, args.out, program);
  const std::string this_machine = describe_machine();
  // A Slurm job runs on other machines: its --time stays the table's (a bound, slurm_script.h).
  // The ratio is measured on every run of the preset finished under --out, not only on those
  // --only selects, so a sweep of a new task or seed starts from what its siblings took here.
  CostCalibration calibration;
  if (!args.slurm) {
    if (runs.size() == preset.runs.size()) {
      calibration = calibrate_costs(sweep, this_machine, costs.threads);  // no --only: the whole preset, already planned
    } else {
      std::vector<PresetRun> every_run = preset.runs;
      set_threads(every_run);
      calibration = calibrate_costs(plan_sweep(plan_runs(every_run, &costs), args.out, program), this_machine, costs.threads);
    }
  }
  apply_calibration(sweep, calibration);

  int finished = 0, running = 0;
  double remaining_s = 0.0;
  for (const SweepRun& run : sweep) {
    if (run.state == RunState::Finished) ++finished;
    else if (run.state == RunState::Running) ++running;  // their time is the other process's
    else remaining_s += run.cost_to_go.total_s();
  }
  const std::string elsewhere = running > 0 ? fmt::format(", {} training in another process", running) : "";
  fmt::print("sweep of preset {}: {} of its {} runs into {} ({} finished earlier{}), {}; estimated {:.1f} CPU h to go\n",
             preset.name, sweep.size(), preset.runs.size(), args.out, finished, elsewhere,
             args.slurm ? "as a Slurm job array" : fmt::format("{} at a time", args.jobs), remaining_s / 3600);
  fmt::print("  (cost table: {})\n", chosen.source);
  if (!args.slurm) fmt::print("  ({})\n", calibration_text(calibration));
  // Resumed runs keep the threads they started with, whatever this sweep's split: the runs that
  // start together can then ask for more threads than there are cores, which slows every one of
  // them (LibTorch's threads wait on each other). Said before it happens.
  if (!args.slurm) {
    int together = 0, threads = 0, resumed = 0;
    for (const SweepRun& run : sweep) {
      if (run.state == RunState::Finished || run.state == RunState::Running || together == args.jobs) continue;
      ++together;
      threads += run.threads;
      if (run.state == RunState::Interrupted && run.threads != run.plan.prepared.settings.threads) ++resumed;
    }
    const int cores = available_cores();
    if (resumed > 0 && threads > cores) {
      fmt::print("  (note: the first {} run(s) to start together ask for {} threads in all, more than the {} cores "
                 "here, as {} resumed run(s) keep the threads they started with)\n",
                 together, threads, cores, resumed);
    }
  }
  std::fflush(stdout);  // before any child starts: a redirected stdout is block-buffered

  if (args.dry_run) {
    for (const SweepRun& run : sweep) {
      const bool started = run.state == RunState::Interrupted || run.state == RunState::Running;
      const std::string progress =
          run.state == RunState::Running
              ? fmt::format("at env step {}, checkpoint at {}", run.logged_env_step, run.checkpoint_env_step)
              : fmt::format("checkpoint at env step {}", run.checkpoint_env_step);
      const std::string estimate = started ? fmt::format("est. {} to go of {} ({})", hours_text(run.cost_to_go.total_s()),
                                                         hours_text(run.plan.cost->total_s()), progress)
                                           : fmt::format("est. {}", hours_text(run.plan.cost->total_s()));
      const std::string next = run.state == RunState::Finished ? finished_text(run.summary, this_machine)
                               : run.state == RunState::Running
                                   ? "(skipped: another process is training it; a sweep after it stops continues it)"
                                   : shell_line(pasteable_command(run));
      fmt::print("{}  {}  {} thread(s), {}\n  {}\n", run.plan.run.name, to_string(run.state), run.threads, estimate,
                 next);
    }
    return;
  }

  std::filesystem::create_directories(args.out);
  record_sweep(args.out, preset);
  write_run_configs(sweep);

  if (args.slurm) {
    std::vector<SweepRun> pending;
    for (const SweepRun& run : sweep) {
      if (run.state != RunState::Finished && run.state != RunState::Running) pending.push_back(run);
    }
    if (pending.empty()) {
      fmt::print(running > 0 ? "every run has finished or is training in another process; nothing to submit\n"
                             : "every run has finished; nothing to submit\n");
      return;
    }
    const SlurmJob job = slurm_job_for(pending, preset, args.slurm_options);
    const std::filesystem::path script = write_slurm_job(job, pending, args.out, program);
    fmt::print("wrote {} ({} array tasks, {} CPU(s), --mem={}, --time={} each)\n", script.string(), pending.size(),
               job.cpus_per_task, job.mem, job.time);
    if (args.slurm_no_submit) {
      fmt::print("not submitted; submit with: sbatch {}\n", shell_quote(script.string()));
      return;
    }
    const std::string id = submit_slurm_job(script);
    fmt::print("submitted job {}; logs in {}; results: skipframe report {}\n", id,
               (std::filesystem::absolute(args.out) / "slurm" / "logs").string(), args.out);
    return;
  }

  const SweepOutcome outcome = run_sweep(sweep, args.jobs);
  fmt::print("sweep {}: {} finished now, {} finished earlier, {}{} failed{}\n", preset.name, outcome.finished,
             outcome.skipped,
             outcome.elsewhere > 0 ? fmt::format("{} left to another process, ", outcome.elsewhere) : "",
             outcome.failed, outcome.interrupted ? ", interrupted" : "");
  std::fflush(stdout);
  // Not a UsageError: the command was right, some runs were not (their logs say why).
  if (outcome.interrupted) std::exit(128 + outcome.signal);
  if (outcome.failed > 0) {
    std::fprintf(stderr, "skipframe: error: %d run(s) failed; their logs are named above\n", outcome.failed);
    std::exit(1);
  }
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "sweep",
      "Run every run of a preset into DIR/<run>/ (or submit them to Slurm); again: skips finished runs and runs another "
      "process trains, resumes interrupted ones");
  auto args = std::make_shared<SweepArgs>();
  command->add_option("--preset", args->preset, "Preset name (see `skipframe presets`) or file")->required();
  command->add_option("--out", args->out, "Sweep directory")->required();
  command->add_option("--only", args->only,
                      "Keep the runs whose setting has this value: key=value, repeatable, all must hold; "
                      "key=a,b keeps either (task=cartpole-swingup, method=sac,sac_idm, seed=1, variant=K=2, "
                      "or any dotted key such as env.action_repeat=4)")
      ->allow_extra_args(false);
  command->add_option("--grid", args->grid,
                      "Cross the preset's runs with these values: key=v1,v2, repeatable (--grid agent.critic_lr=1e-3,1e-4 "
                      "--grid seed=1,2,3); each run's directory and run.variant name its values")
      ->allow_extra_args(false);
  add_setting_arguments(command, &args->settings);
  command->add_option("--jobs", args->jobs, "Runs at a time (each gets max(1, cores / jobs) threads)")
      ->capture_default_str();
  command->add_option("--threads", args->threads, "LibTorch threads per run (default: the preset's, else cores / jobs)")
      ->check(CLI::Range(1, 256));
  command->add_flag("--dry-run", args->dry_run, "Print the runs and their commands without running anything");
  command->add_flag("--slurm", args->slurm, "Write a Slurm job array (DIR/slurm/) and submit it with sbatch");
  command->add_option("--slurm-opt", args->slurm_options,
                      "An sbatch option for every task, repeatable: --slurm-opt=--partition=cpu --slurm-opt=--account=me")
      ->allow_extra_args(false);
  command->add_flag("--slurm-no-submit", args->slurm_no_submit, "With --slurm: write the job only");
  command->add_option("--costs", args->costs, "Cost table for the estimates (default: SKIPFRAME_COST_TABLE, else "
                                              "this machine's, measured once and cached; `shipped`: the project's, "
                                              "the default with --slurm)");
  command->callback([args] { run_sweep_command(*args); });
}

}  // namespace skipframe
