// The `skipframe` program. Every subcommand has --help; a bad flag or value prints one line naming
// it and exits with status 2.
#include "experiments/cli/program.h"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "core/util/errors.h"
#include "core/util/version.h"
#include "experiments/cli/commands.h"

namespace skipframe {

int skipframe_main(int argc, const char* const* argv) {
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  CLI::App app{"skipframe: pixel-based off-policy RL that trains on the frames action repeat skips"};
  app.set_version_flag("--version", std::string(version()) + " (" + git_commit() + ")");
  app.require_subcommand(1);
  app.fallthrough(false);

  add_tasks_command(app);
  add_methods_command(app);
  add_env_info_command(app);
  add_render_command(app);
  add_train_command(app);
  add_demo_command(app);
  add_plot_command(app);
  add_report_command(app);
  add_presets_command(app);
  add_sweep_command(app);
  add_probe_command(app);
  add_eval_command(app);
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print numbers and write JSON");
  bench->require_subcommand(1);
  add_bench_env_command(*bench);
  add_bench_buffer_command(*bench);
  add_bench_update_command(*bench);
  add_bench_costs_command(*bench);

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
  } catch (const StoppedBySignal& e) {
    return 128 + e.signal();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "skipframe: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skipframe: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace skipframe
