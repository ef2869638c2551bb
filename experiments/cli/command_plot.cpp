// `skipframe plot DIR... --out FILE.png|.svg|.pdf [--reference CSV ...] [--title T] [--max-env-steps N]
// [--keep-script] [--preset P] [--by KEY ...]`: learning curves of the runs under DIR..., one panel per task, mean ±
// 1 std over seeds (the legend gives each curve's seeds), with peers' published curves overlaid.
// With --preset, the preset's figure: only the runs of that preset (task, method and variant), one
// line per method and variant (fig7-9's variants get their own lines), titled with its description,
// by default into DIR/<preset>.png.
// With --probe state_error|position_error|velocity_error|reward_error|pixel_error, the pseudo-action
// probe's trend instead, D2's candidates and the d1 view's (probe_report.h). With --iqm, each
// method's IQM of normalised return across the tasks against env steps, with its 95% stratified
// bootstrap interval shaded (iqm_curves.h).
#include <fmt/format.h>

#include <algorithm>

#include "core/util/env_step_text.h"
#include "core/util/errors.h"
#include "experiments/report/iqm_curves.h"
#include "experiments/report/learning_curve_plot.h"
#include "experiments/report/reference_curves.h"
#include "experiments/report/run_results.h"
#include "experiments/cli/commands.h"
#include "experiments/sweep/preset.h"
#include "experiments/report/probe_report.h"

#include <set>
#include <tuple>

namespace skipframe {
namespace {

struct PlotArgs {
  std::vector<std::string> paths;
  std::string out;
  std::vector<std::string> references;
  std::string title;
  std::string max_env_steps;
  bool keep_script = false;
  std::string preset;
  std::string probe;  // empty: returns; one of probe_error_kinds(): the probe's trend
  bool iqm = false;   // one panel: each method's IQM across the tasks
  std::vector<std::string> by;  // settings that separate runs into curves
};

// The runs of `preset`'s grid: a sweep folder may also hold runs of other presets or by hand.
std::vector<RunResult> runs_of_preset(const std::vector<RunResult>& runs, const Preset& preset) {
  std::set<std::tuple<std::string, std::string, std::string>> wanted;
  for (const PresetRun& run : preset.runs) {
    wanted.emplace(run.config.get_string("run.task"), run.config.get_string("run.method"),
                   run.config.get_string("run.variant", ""));
  }
  std::vector<RunResult> kept;
  for (const RunResult& run : runs) {
    if (wanted.count({run.task, run.method, run.variant}) != 0) kept.push_back(run);
  }
  if (kept.empty()) usage_error("none of the {} runs found belongs to preset {}", runs.size(), preset.name);
  return kept;
}

void run_plot(const PlotArgs& args) {
  LearningCurvePlotOptions options;
  if (!args.probe.empty()) check_logged_probe_kind(args.probe, "--probe");
  std::vector<RunResult> loaded = load_runs({args.paths.begin(), args.paths.end()});
  options.out = args.out;
  options.title = args.title;
  if (!args.preset.empty()) {
    const Preset preset = load_preset(args.preset);
    loaded = runs_of_preset(loaded, preset);
    if (options.title.empty()) options.title = preset.description + (args.iqm ? " (IQM across its tasks)" : "");
    // The IQM figure beside the preset's learning curves, not over them.
    if (options.out.empty()) {
      options.out = std::filesystem::path(args.paths.front()) / (preset.name + (args.iqm ? "-iqm.png" : ".png"));
    }
  }
  if (options.out.empty()) usage_error("--out is required (or --preset, which writes DIR/<preset>.png)");
  options.keep_script = args.keep_script;
  if (!args.max_env_steps.empty()) {
    options.max_env_steps = parse_env_step(args.max_env_steps, "--max-env-steps");
    if (options.max_env_steps == 0) usage_error("--max-env-steps 0: the x axis must end after step 0");
  }
  std::vector<CurveGroup> runs = group_runs(loaded, args.by);
  std::vector<std::filesystem::path> reference_files = reference_paths(args.references);
  // A preset's pixel figure is drawn against the peers' curves the repository ships (DrQ-v2's).
  const bool pixel_runs = std::any_of(loaded.begin(), loaded.end(), [](const RunResult& r) { return r.obs == "pixels"; });
  if (reference_files.empty() && !args.preset.empty() && pixel_runs) reference_files = default_reference_curves();
  std::vector<CurveGroup> references = load_reference_files(reference_files);
  if (!args.probe.empty()) {
    runs = probe_curves(runs, args.probe);
    if (runs.empty()) {
      usage_error("--probe {}: none of the {} runs logged a pseudo-action probe with a {} (run.probe_samples; "
                  "pixel errors come from pixel runs only)",
                  args.probe, loaded.size(), args.probe);
    }
    references.clear();
    // The log axis shows in its tick labels (0.001, 0.01, ...).
    std::string words = args.probe;
    std::replace(words.begin(), words.end(), '_', ' ');
    options.y_label = "probe " + words;
    // The candidates' errors span decades (the average's ~1e-3 to a random action's ~0.2); a reward
    // error is 0 where a sparse reward is missed by no candidate, which a log axis cannot show.
    options.log_y = args.probe != "reward_error";
  }
  int iqm_tasks = 0;
  if (args.iqm) {
    IqmCurves curves = iqm_curves(runs);
    runs = std::move(curves.groups);
    references.clear();  // a preset's peers' curves are per task and another budget's
    iqm_tasks = curves.tasks;
    options.summary = std::move(curves.summary);
    options.band_note = "95% stratified bootstrap CI of the IQM (none where a task has a single seed)";
    options.y_label = "IQM of return / task maximum";
    options.panel_width = 640;  // the one panel, with room for its title's task names
    options.panel_height = 420;
  }
  const LearningCurvePlotSummary drawn = plot_learning_curves(runs, references, options);
  const auto panels = [](int count) { return fmt::format("{} panel{}", count, count == 1 ? "" : "s"); };
  if (!args.probe.empty()) {
    // A panel per task and method, a line per candidate in it.
    fmt::print("wrote {} ({}, one per task and method, with {} candidate curves in all, from {} runs)\n",
               options.out.string(), panels(drawn.panels), drawn.curves, loaded.size());
    return;
  }
  if (args.iqm) {
    fmt::print("wrote {} (the IQM of {} runs over {} task{}, {} curve{})\n", options.out.string(), drawn.seeds,
               iqm_tasks, iqm_tasks == 1 ? "" : "s", drawn.curves, drawn.curves == 1 ? "" : "s");
    return;
  }
  const std::string peers = drawn.reference_curves == 0 ? std::string()
                            : fmt::format(", {} published curve{}", drawn.reference_curves,
                                          drawn.reference_curves == 1 ? "" : "s");
  fmt::print("wrote {} ({} runs in {} curves, {}{})\n", options.out.string(), drawn.seeds, drawn.curves,
             panels(drawn.panels), peers);
}

}  // namespace

void add_plot_command(CLI::App& app) {
  CLI::App* command =
      app.add_subcommand("plot", "Draw learning curves (eval return against env steps) as a PNG, SVG or PDF");
  auto args = std::make_shared<PlotArgs>();
  command->add_option("paths", args->paths, "Run directories or folders holding runs (searched recursively)")
      ->required();
  command->add_option("--out", args->out,
                      "Output file, .png, .svg or .pdf (required unless --preset)");
  CLI::Option* probe = command->add_option("--probe", args->probe,
                      "Draw the pseudo-action probe's errors logged in train.csv instead of returns: one panel per "
                      "task and method, one line per candidate (and per candidate of the d1 view: \"idm (D1)\"); "
                      "state_error, position_error, velocity_error, reward_error or pixel_error");
  command->add_flag("--iqm", args->iqm,
                    "Draw each method's interquartile mean of normalised return across the tasks against env steps "
                    "instead, in one panel, shaded with its 95% stratified bootstrap CI (rliable's sample-efficiency "
                    "curve; report --iqm gives its numbers)")
      ->excludes(probe);
  command->add_option("--preset", args->preset,
                      "Draw this preset's figure: its runs only, titled with its description (default --out "
                      "DIR/<preset>.png, DIR/<preset>-iqm.png with --iqm)");
  // One file per --reference (repeatable, or comma-separated) so that it never swallows the run paths.
  command->add_option("--reference", args->references,
                      "Peer score CSV (drq or DrQ-v2 layout) to overlay on the panels of its tasks; repeatable, or comma-separated")
      ->allow_extra_args(false)
      ->excludes("--iqm");
  command->add_option("--by", args->by, kSeparateByHelp)->allow_extra_args(false);
  command->add_option("--title", args->title, "Figure title");
  command->add_option("--max-env-steps", args->max_env_steps,
                      "End of the x axis in env steps (e.g. 500000 or 500k); default: the runs' last evaluation");
  command->add_flag("--keep-script", args->keep_script,
                    "Keep the gnuplot script and data beside the figure (FILE.gp, FILE.data/)");
  command->callback([args] { run_plot(*args); });
}

}  // namespace skipframe
