// `skipframe presets [--json] [--markdown]`: the shipped presets with their description, number of
// runs and estimated CPU hours (experiments/sweep/cost_model.h: measured per-step costs from the
// cost table of this machine and binary, experiments/bench/machine_cost_table.h). Every run of every preset is resolved on the way, so a preset
// that lists a bad key or value is reported here too.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/util/errors.h"
#include "core/util/text_table.h"
#include "experiments/bench/machine_cost_table.h"
#include "experiments/cli/commands.h"
#include "experiments/sweep/run_plan.h"

namespace skipframe {
namespace {

struct PresetsArgs {
  bool json = false;
  bool markdown = false;
  std::string costs;
};

std::string hours_text(double hours) {
  if (hours < 0.1) return fmt::format("{:.2f}", hours);
  if (hours < 10) return fmt::format("{:.1f}", hours);
  return fmt::format("{:.0f}", hours);
}

void run_presets(const PresetsArgs& args) {
  const ChosenCostTable chosen = choose_cost_table(args.costs);
  const CostTable& costs = chosen.table;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  std::vector<std::vector<std::string>> rows;
  for (const std::string& name : preset_names()) {
    const Preset preset = load_preset(name);
    const std::vector<PlannedRun> runs = plan_runs(preset.runs, &costs);
    const double hours = total_cpu_hours(runs, costs);
    double longest = 0.0, memory = 0.0;
    for (const PlannedRun& run : runs) {
      longest = std::max(longest, run.cost->cpu_hours(costs.threads));
      memory = std::max(memory, run.cost->memory_bytes);
    }
    nlohmann::ordered_json entry;
    entry["name"] = name;
    entry["description"] = preset.description;
    entry["runs"] = runs.size();
    entry["cpu_hours"] = hours;
    entry["longest_run_cpu_hours"] = longest;
    entry["max_run_memory_gib"] = memory / (1 << 30);
    list.push_back(entry);
    rows.push_back({name, std::to_string(runs.size()), hours_text(hours), hours_text(longest),
                    fmt::format("{:.1f}", memory / (1 << 30)), preset.description});
  }
  if (args.json) {
    nlohmann::ordered_json report;
    report["cost_table"] = costs.file.string();
    report["cost_table_source"] = chosen.source;
    report["machine"] = costs.machine;
    report["measured"] = costs.date;
    report["threads"] = costs.threads;
    report["presets"] = list;
    fmt::print("{}\n", report.dump(2));
    return;
  }
  fmt::print("{}", format_table({"preset", "runs", "CPU h", "longest run h", "GiB/run", "description"}, rows,
                                {ColumnAlign::Left, ColumnAlign::Right, ColumnAlign::Right, ColumnAlign::Right,
                                 ColumnAlign::Right, ColumnAlign::Left},
                                args.markdown ? TableStyle::Markdown : TableStyle::Plain));
  fmt::print("\nCPU h: estimated core-hours of all runs ({} thread{} per run as measured; more threads per run "
             "shorten wall time, not CPU time), from the cost table {}. See `skipframe presets --help`.\n",
             costs.threads, costs.threads == 1 ? "" : "s", chosen.source);
}

}  // namespace

void add_presets_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "presets",
      "List the presets: description, runs and estimated CPU hours\n\n"
      "Estimate per run (experiments/sweep/cost_model.h), from costs measured on this machine by this binary\n"
      "(the first call measures them, 1-3 minutes, and caches them under ~/.cache/skipframe/costs):\n"
      "  seed phase   seed_agent_steps x env(K)\n"
      "  IDM          idm_pretrain_steps x idm_fit_ms x work          (methods with an IDM)\n"
      "  training     train_agent_steps x (env(K) + (step_ms[method] + (M-1) x extra_ms) x work)\n"
      "  evaluation   evaluations x episodes x (E x physics + ceil(E/K) x (render + act_ms x network work))\n"
      "  env(K) = K x physics + R x render; R = frames rendered per agent step: K for methods that learn\n"
      "  from skipped frames, 1 for the others, 0 from states; render scales with (render_size/100)^2.\n"
      "  work = (batch/128)^b x network work; network work = (image_size/84)^2 x (conv_filters/32)^2 from pixels,\n"
      "  (hidden_dim/1024)^h from states, against the sizes the table was measured at (its [measurement] batch,\n"
      "  image_size, conv_filters, hidden_dim; these by default); b and h are the table's fitted exponents below\n"
      "  those sizes (1 and 2 above them or without a fit). step_ms: one agent step after the seed phase at M = 1.\n"
      "A fuller table for this machine: `skipframe bench costs --cache`; the project's: --costs shipped.\n"
      "GiB/run: the replay store when full (measured zstd bytes per frame) plus 1.5 GiB of process.");
  auto args = std::make_shared<PresetsArgs>();
  command->add_flag("--json", args->json, "Print one JSON object");
  command->add_flag("--markdown", args->markdown, "Print a Markdown table");
  command->add_option("--costs", args->costs, "Cost table to use instead of this machine's (`shipped`: the "
                                              "project's experiments/costs.toml)");
  command->callback([args] { run_presets(*args); });
}

}  // namespace skipframe
