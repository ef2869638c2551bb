// `skipframe bench costs [--out FILE] [--tasks T,...] [--base FILE]`: measures a cost table for
// this machine (experiments/bench/cost_measurement.h) for `presets --costs FILE` and `sweep --costs
// FILE`, and prints each measured number beside the base table's, so the ratio between the
// machines is visible. Several minutes at the default sizes: every task renders 2 x --frames
// frames, and every method runs a few pixel and a few hundred state agent steps.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/version.h"
#include "experiments/cli/commands.h"
#include "experiments/bench/cost_measurement.h"
#include "experiments/bench/machine_cost_table.h"

namespace skipframe {
namespace {

struct BenchCostsArgs {
  std::string out;
  bool quick = false;
  bool cache = false;
  std::string base;
  CostMeasurementOptions options;
};

// The command line that reproduces this measurement, for the table's header.
std::string command_line(const BenchCostsArgs& args) {
  const CostMeasurementOptions& o = args.options;
  std::string line = fmt::format("skipframe bench costs{} --frames {} --update-task {} --batch {} --threads {} --warmup {}",
                                 args.quick ? " --quick" : "", o.frames, o.update_task, o.batch, o.threads, o.warmup);
  if (o.steps > 0) line += fmt::format(" --steps {}", o.steps);
  if (!o.tasks.empty()) line += fmt::format(" --tasks {}", fmt::join(o.tasks, ","));
  for (const std::string& assignment : o.overrides) line += " --set " + assignment;
  return line;
}

void print_ratio(const std::string& what, double measured, double base, bool rate) {
  // Rates (frames/s) and costs (ms) both as "how much slower this machine is".
  const double slower = rate ? base / measured : measured / base;
  fmt::print("  {:<38} {:>8} (base {:>8}): {:.2f}x the base's time\n", what, cost_number_text(measured),
             cost_number_text(base), slower);
}

void run_bench_costs(const BenchCostsArgs& args) {
  if (args.cache) {
    // The cached table is what presets and sweep estimate every preset from: it must be whole.
    if (!args.options.tasks.empty()) usage_error("--cache measures every task: leave out --tasks (or write --out FILE)");
    if (!args.base.empty()) usage_error("--cache measures from the shipped table: leave out --base (or write --out FILE)");
    prepare_cost_cache();  // before minutes of measuring
  }
  const CostTable base = load_cost_table(args.base.empty() ? default_cost_table_path() : std::filesystem::path(args.base));
  CostMeasurementOptions options = args.options;
  options.progress = [](const std::string& line) { fmt::print(stderr, "bench costs: {}\n", line); };
  const CostTable table = measure_cost_table(base, options);
  if (args.cache) {
    const std::filesystem::path file = cache_cost_table(table, command_line(args));
    fmt::print("Wrote {}: `presets` and `sweep` estimate from it on this machine, with this binary.\n", file.string());
  }
  const std::string text = format_cost_table(table, command_line(args), git_commit());
  if (args.out.empty()) {
    if (args.cache) return;
    fmt::print("{}", text);
    return;
  }
  write_file_atomically(args.out, text);
  fmt::print("Wrote {} ({}). Against {} ({}):\n", args.out, table.machine, base.file.string(), base.machine);
  for (const auto& [task, cost] : table.tasks) {
    const TaskCost& b = base.tasks.at(task);
    print_ratio(task + " physics steps/s", cost.control_steps_per_s, b.control_steps_per_s, true);
    print_ratio(task + " frames/s (default)", cost.render_frames_per_s_default, b.render_frames_per_s_default, true);
    print_ratio(task + " frames/s (fast)", cost.render_frames_per_s_fast, b.render_frames_per_s_fast, true);
  }
  const bool same_sizes = table.sizes.batch == base.sizes.batch && table.sizes.image_size == base.sizes.image_size &&
                          table.sizes.conv_filters == base.sizes.conv_filters &&
                          table.sizes.hidden_dim == base.sizes.hidden_dim;
  if (!same_sizes) {
    fmt::print("  (updates measured at other sizes than the base table's: not compared)\n");
    return;
  }
  auto compare = [](const std::string& obs, const ObsCost& cost, const ObsCost& b) {
    for (const auto& [method, ms] : cost.step_ms) print_ratio(obs + " " + method + " ms/agent step", ms, b.step_ms.at(method), false);
  };
  compare("pixels", table.pixels, base.pixels);
  compare("states", table.states, base.states);
}

}  // namespace

void add_bench_costs_command(CLI::App& bench) {
  CLI::App* command = bench.add_subcommand(
      "costs", "Measure the cost table (experiments/costs.toml's keys) on this machine, for --costs FILE");
  auto args = std::make_shared<BenchCostsArgs>();
  CostMeasurementOptions& o = args->options;
  command->add_option("--out", args->out, "Write the table here (atomically) and compare it with the base; "
                                          "without (and without --cache): print the table");
  command->add_flag("--cache", args->cache, "Write the table where `presets` and `sweep` look for this machine's "
                                            "and this binary's (~/.cache/skipframe/costs)");
  command->add_flag("--quick", args->quick, "1-3 minutes: 40 frames per task and setting, 3 pixel and 60 state "
                                            "agent steps per method after 1 untimed one (what `presets` measures when "
                                            "there is no table)");
  command->add_option("--base", args->base, "Table whose tasks, methods and bytes per frame are taken "
                                            "(default experiments/costs.toml)");
  command->add_option("--tasks", o.tasks, "Tasks to measure, comma-separated (default: all of the base table's)")
      ->delimiter(',');
  command->add_option("--frames", o.frames, "Frames rendered per task and render setting")->capture_default_str();
  command->add_option("--update-task", o.update_task, "Task whose frames and action size the updates use")
      ->capture_default_str();
  command->add_option("--batch", o.batch, "Batch size of the measured updates (the table records it)")
      ->capture_default_str();
  command->add_option("--threads", o.threads, "LibTorch intra-op threads (the table records it)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  command->add_option("--steps", o.steps, "Timed agent steps per method (0: 6 from pixels, 200 from states; "
                                          "with --quick 3 and 60)")
      ->capture_default_str();
  command->add_option("--warmup", o.warmup, "Untimed agent steps first")->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command->add_option("--set", o.overrides, "Run setting for the updates, key=value (repeatable; agent sizes "
                                            "are recorded in the table)");
  command->callback([args, command] {
    if (args->quick) {  // the quick sizes, where not given
      const CostMeasurementOptions quick = quick_cost_measurement_options();
      CostMeasurementOptions& o = args->options;
      if (command->count("--frames") == 0) o.frames = quick.frames;
      if (command->count("--warmup") == 0) o.warmup = quick.warmup;
      o.pixel_steps = quick.pixel_steps;
      o.state_steps = quick.state_steps;
    }
    run_bench_costs(*args);
  });
}

}  // namespace skipframe
