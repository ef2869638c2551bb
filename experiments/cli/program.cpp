// The `skipframe` program. Every subcommand has --help; a bad flag or value prints one line naming
// it and exits with status 2.
#include "experiments/cli/program.h"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <fmt/ranges.h>

#include <algorithm>
#include <cstdio>
#include <new>
#include <iostream>

#include "core/util/errors.h"
#include "core/util/nearest_name.h"
#include "core/util/version.h"
#include "experiments/cli/commands.h"

namespace skipframe {

int skipframe_main(int argc, const char* const* argv) {
  // Warnings go to stderr, never into a report redirected from stdout.
  static const auto logger = [] {
    auto made = spdlog::get("skipframe");
    return made ? made : spdlog::stderr_color_mt("skipframe");
  }();
  spdlog::set_default_logger(logger);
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
    // An unknown subcommand is named, with the nearest one (CLI11 would only say one is required).
    if (argc > 1 && argv[1][0] != '-') {
      std::vector<std::string> names;
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
      if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
        usage_error("'{}' is not a skipframe command{} (commands: {}; see --help)", argv[1], did_you_mean(argv[1], names),
                    fmt::join(names, ", "));
      }
    }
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
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "skipframe: error: not enough memory for these settings: a size (a batch, a network width, a "
                         "sample count) is too large for this machine\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skipframe: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace skipframe
