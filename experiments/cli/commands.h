#pragma once
// Each subcommand of the `skipframe` program lives in its own experiments/cli/command_*.cpp and
// is added by skipframe_main (experiments/cli/program.h). A command reports bad input by throwing
// UsageError (exit status 2).
#include <CLI/CLI.hpp>

namespace skipframe {

void add_tasks_command(CLI::App& app);
void add_methods_command(CLI::App& app);
void add_settings_command(CLI::App& app);
void add_env_info_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_presets_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_probe_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_bench_env_command(CLI::App& bench);
void add_bench_buffer_command(CLI::App& bench);
void add_bench_update_command(CLI::App& bench);
void add_bench_costs_command(CLI::App& bench);
void add_bench_estimates_command(CLI::App& bench);

}  // namespace skipframe
