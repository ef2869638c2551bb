// skipframe: the command-line program. Every subcommand has --help; a bad flag or value prints one
// line naming it and exits with status 2.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "core/errors.h"
#include "core/malloc_tuning.h"
#include "core/version.h"
#include "experiments/commands.h"

int main(int argc, char** argv) {
  skipframe::tune_malloc();
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  CLI::App app{"skipframe: pixel-based off-policy RL that trains on the frames action repeat skips"};
  app.set_version_flag("--version", std::string(skipframe::version()) + " (" + skipframe::git_commit() + ")");
  app.require_subcommand(1);
  app.fallthrough(false);

  skipframe::add_tasks_command(app);
  skipframe::add_env_info_command(app);
  skipframe::add_render_command(app);
  skipframe::add_train_command(app);
  skipframe::add_demo_command(app);
  skipframe::add_plot_command(app);
  skipframe::add_report_command(app);
  skipframe::add_presets_command(app);
  skipframe::add_sweep_command(app);
  skipframe::add_probe_command(app);
  skipframe::add_eval_command(app);
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print numbers and write JSON");
  bench->require_subcommand(1);
  skipframe::add_bench_env_command(*bench);
  skipframe::add_bench_buffer_command(*bench);
  skipframe::add_bench_update_command(*bench);
  skipframe::add_bench_costs_command(*bench);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "skipframe: error: %s (see --help)\n", e.what());
    return 2;
  } catch (const skipframe::StoppedBySignal& e) {
    return 128 + e.signal();
  } catch (const skipframe::UsageError& e) {
    std::fprintf(stderr, "skipframe: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skipframe: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
