// `skipframe plot DIR... --out FILE.png [--reference CSV ...] [--title T] [--max-env-steps N]
// [--keep-script]`: learning curves of the runs under DIR..., one panel per task, mean ± 1 std over
// seeds, with peers' published curves overlaid.
#include <fmt/format.h>

#include "core/env_step_text.h"
#include "core/errors.h"
#include "core/learning_curve_plot.h"
#include "core/reference_curves.h"
#include "core/run_results.h"
#include "experiments/commands.h"

namespace skipframe {
namespace {

struct PlotArgs {
  std::vector<std::string> paths;
  std::string out;
  std::vector<std::string> references;
  std::string title;
  std::string max_env_steps;
  bool keep_script = false;
};

void run_plot(const PlotArgs& args) {
  LearningCurvePlotOptions options;
  options.out = args.out;
  options.title = args.title;
  options.keep_script = args.keep_script;
  if (!args.max_env_steps.empty()) {
    options.max_env_steps = parse_env_step(args.max_env_steps, "--max-env-steps");
    if (options.max_env_steps == 0) usage_error("--max-env-steps 0: the x axis must end after step 0");
  }
  const std::vector<CurveGroup> runs = group_runs(load_runs({args.paths.begin(), args.paths.end()}));
  const std::vector<CurveGroup> references = load_reference_files(reference_paths(args.references));
  plot_learning_curves(runs, references, options);
  std::size_t seeds = 0;
  for (const CurveGroup& group : runs) seeds += group.seeds.size();
  fmt::print("wrote {} ({} runs in {} curves)\n", args.out, seeds, runs.size());
}

}  // namespace

void add_plot_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("plot", "Draw learning curves (eval return against env steps) as a PNG");
  auto args = std::make_shared<PlotArgs>();
  command->add_option("paths", args->paths, "Run directories or folders holding runs (searched recursively)")
      ->required();
  command->add_option("--out", args->out, "Output PNG file")->required();
  // One file per --reference (repeatable, or comma-separated) so that it never swallows the run paths.
  command->add_option("--reference", args->references,
                      "Peer score CSV (drq or DrQ-v2 layout) to overlay on the panels of its tasks; repeatable, or comma-separated")
      ->allow_extra_args(false);
  command->add_option("--title", args->title, "Figure title");
  command->add_option("--max-env-steps", args->max_env_steps,
                      "End of the x axis in env steps (e.g. 500000 or 500k); default: the runs' last evaluation");
  command->add_flag("--keep-script", args->keep_script,
                    "Keep the gnuplot script and data beside the PNG (FILE.gp, FILE.data/)");
  command->callback([args] { run_plot(*args); });
}

}  // namespace skipframe
