// `skipframe demo [--out DIR]`: the README's main job. Runs the `demo` preset's runs one after the
// other into DIR/<run>/, then writes DIR/report.md (the results table) and DIR/demo.png (the
// learning curves). Finished runs (summary.json present) are kept and skipped when run again.
#include <fmt/format.h>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "experiments/report/learning_curve_plot.h"
#include "core/util/output_directory.h"
#include "experiments/report/run_results.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/setting_arguments.h"
#include "experiments/sweep/preset.h"
#include "experiments/report/report_table.h"
#include "experiments/run/training_run.h"

namespace skipframe {
namespace {

struct DemoArgs {
  std::string out = "runs/demo";
  std::string preset = "demo";
  SettingArguments settings;
};

void run_demo(const DemoArgs& args) {
  Preset preset = load_preset(args.preset);
  apply_settings(preset.runs, args.settings.assignments());
  // Check every run's settings before training any of them.
  std::vector<PreparedRun> prepared;
  for (const PresetRun& run : preset.runs) prepared.push_back(prepare_run(run.config));
  prepare_output_directory(args.out, true);
  const std::filesystem::path out = args.out;
  for (std::size_t i = 0; i < preset.runs.size(); ++i) {
    const std::filesystem::path dir = out / preset.runs[i].name;
    if (std::filesystem::exists(dir / "summary.json")) {
      fmt::print("[{}/{}] {}: finished earlier, kept\n", i + 1, preset.runs.size(), preset.runs[i].name);
      continue;
    }
    if (std::filesystem::exists(dir) && !std::filesystem::is_empty(dir)) {
      usage_error("{} holds an unfinished run; move it away (or choose another --out) to run it again", dir.string());
    }
    std::filesystem::create_directories(dir);
    fmt::print("[{}/{}] {}\n", i + 1, preset.runs.size(), preset.runs[i].name);
    if (prepared[i].settings.obs == "pixels" && args.preset == "demo") {
      fmt::print("  (from pixels, {} env steps take about as long as a state run's tens of thousands: every frame is "
                 "rendered in software and the networks are convolutional; it shows the pixel pipeline working, too "
                 "short to learn)\n",
                 prepared[i].settings.env_steps);
    }
    std::fflush(stdout);
    execute_run(prepared[i], dir);  // says its result
  }
  const std::vector<CurveGroup> groups = group_runs(load_runs({out}));
  const std::string table = report_table(groups, {}, default_report_steps(groups), true);
  write_file_atomically(out / "report.md", "# " + preset.description + "\n\n" + table);
  LearningCurvePlotOptions plot;
  plot.out = out / "demo.png";
  plot.title = preset.description;
  plot_learning_curves(groups, {}, plot);
  fmt::print("\n{}\nwrote {} and {}\n", table, (out / "report.md").string(), plot.out.string());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("demo", "Run the demo preset, then write its report and plot");
  auto args = std::make_shared<DemoArgs>();
  command->add_option("--out", args->out, "Output directory")->capture_default_str();
  command->add_option("--preset", args->preset, "Preset to run (name or file)")->capture_default_str();
  add_setting_arguments(command, &args->settings);
  command->callback([args] { run_demo(*args); });
}

}  // namespace skipframe
