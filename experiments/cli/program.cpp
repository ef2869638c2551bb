// The `skipframe` program. Every subcommand has --help; a bad flag or value prints one line naming
// it and exits with status 2.
#include "experiments/cli/program.h"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <fmt/ranges.h>

#include <algorithm>
#include <mutex>
#include <cstdio>
#include <new>
#include <iostream>

#include "core/util/command_line.h"
#include "core/util/console.h"
#include "core/util/errors.h"
#include "core/util/nearest_name.h"
#include "core/util/version.h"
#include "experiments/cli/commands.h"

namespace skipframe {
namespace {

// Warnings (MuJoCo's, a task's) go where every other line a run says goes: stderr and run.log.
class ConsoleSink final : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    spdlog::memory_buf_t formatted;
    formatter_->format(message, formatted);
    std::string line(formatted.data(), formatted.size());
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    try {
      console_line(ConsoleStream::err, line);
    } catch (const UsageError&) {
      // run.log failed: the run's next line of its own says so and stops it.
    }
  }
  void flush_() override {}
};

}  // namespace

int skipframe_main(int argc, const char* const* argv) {
  record_command_line(argc, argv);
  // Warnings go to stderr, never into a report redirected from stdout.
  static const auto logger = [] {
    auto made = spdlog::get("skipframe");
    return made ? made : std::make_shared<spdlog::logger>("skipframe", std::make_shared<ConsoleSink>());
  }();
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %l %v");
  CLI::App app{"skipframe: pixel-based off-policy RL that trains on the frames action repeat skips"};
  app.set_version_flag("--version", std::string(version()) + " (" + git_commit() + ")");
  app.require_subcommand(1);
  app.fallthrough(false);

  add_tasks_command(app);
  add_methods_command(app);
  add_settings_command(app);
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
  add_bench_estimates_command(*bench);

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
    return error_exit_status(e);  // the command said how it stopped
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", error_line(e).c_str());
    return error_exit_status(e);
  }
  return 0;
}

}  // namespace skipframe
