// `skipframe bench update --method M --obs pixels|states --batch 128 [--threads N] --json`: the
// cost of full agent steps, by phase, with the rate of the pixel critic update in GFLOP/s next to
// the rate of one large convolution forward on the same threads (the practical ceiling). What is
// measured and how: experiments/bench/update_benchmark.h. Any run setting can be changed with --set
// (e.g. --set agent.idm_update=joint --set train.extra_updates=2).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "agents/api/method_spec.h"
#include "core/util/atomic_file.h"
#include "experiments/cli/commands.h"
#include "experiments/bench/update_benchmark.h"

namespace skipframe {
namespace {

struct BenchUpdateArgs : UpdateBenchmarkRequest {
  bool json = false;
  std::string out;
};

void print_text(const nlohmann::ordered_json& r) {
  fmt::print("{} {} {} batch {} threads {}: {:.1f} ms per agent step (M = {})\n", r["task"].get<std::string>(),
             r["method"].get<std::string>(), r["obs"].get<std::string>(), r["batch"].get<int>(),
             r["threads"].get<int>(), r["ms_per_agent_step"].get<double>(), r["extra_updates"].get<int>());
  for (const auto& [phase, ms] : r["breakdown_ms"].items()) fmt::print("  {:<13} {:>9.2f} ms\n", phase, ms.get<double>());
  fmt::print("  critic update {:.1f} ms", r["critic_update_ms"].get<double>());
  if (r.contains("critic_gflops")) fmt::print(", {:.1f} GFLOP/s", r["critic_gflops"].get<double>());
  if (r.contains("conv_gflops") && !r["conv_gflops"].is_null())
    fmt::print(" against a conv forward's {:.1f} GFLOP/s ({:.0f}%) and its conv mix's {:.1f} GFLOP/s ({:.0f}%)",
               r["conv_gflops"].get<double>(), 100.0 * r["critic_fraction_of_conv"].get<double>(),
               r["conv_mix_gflops"].get<double>(), 100.0 * r["critic_fraction_of_conv_mix"].get<double>());
  fmt::print("\n  one action (batch 1) {:.2f} ms\n", r["act_ms"].get<double>());
  if (r.contains("critic_update_operators")) {
    fmt::print("  critic update by operator (self time per update):\n");
    for (const auto& row : r["critic_update_operators"]) {
      fmt::print("    {:<44} {:>6.1f} calls {:>8.2f} ms {:>5.1f}%{}\n", row["operator"].get<std::string>(),
                 row["calls_per_update"].get<double>(), row["self_ms_per_update"].get<double>(),
                 100.0 * row["share_of_update"].get<double>(),
                 row.contains("input_shapes") ? "  " + row["input_shapes"].get<std::string>() : std::string());
    }
  }
}

}  // namespace

void add_bench_update_command(CLI::App& bench) {
  CLI::App* command = bench.add_subcommand("update", "Cost of full agent steps on a filled buffer, by phase");
  auto args = std::make_shared<BenchUpdateArgs>();
  command->add_option("--task", args->task, "Task whose frames, action size and K are used")->capture_default_str();
  command->add_option("--method", args->method, fmt::format("{} (`skipframe methods`)", fmt::join(method_names(), ", ")))
      ->capture_default_str();
  command->add_option("--obs", args->obs, "pixels or states")->check(CLI::IsMember({"pixels", "states"}))
      ->capture_default_str();
  command->add_option("--batch", args->batch, "Batch size, from each buffer")->capture_default_str();
  command->add_option("--threads", args->threads, "LibTorch intra-op threads")->check(CLI::Range(1, 256))
      ->capture_default_str();
  command->add_option("--steps", args->steps, "Timed agent steps (0: 6 for pixels, 200 for states)")
      ->capture_default_str();
  command->add_option("--warmup", args->warmup, "Untimed agent steps first")->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command->add_option("--episodes", args->episodes, "Episodes in the store")->capture_default_str();
  command->add_option("--profile", args->profile,
                      "Also run this many critic updates under LibTorch's profiler and list their operators")
      ->capture_default_str();
  command->add_flag("--profile-shapes", args->profile_shapes, "With --profile: list operators by input sizes too");
  command->add_option("--set", args->overrides, "Override any run setting: key=value (repeatable)");
  command->add_flag("--json", args->json, "Print one JSON object");
  command->add_option("--out", args->out, "Also write the JSON to this file");
  command->callback([args] {
    const nlohmann::ordered_json report = measure_agent_steps(*args);
    if (!args->out.empty()) write_file_atomically(args->out, report.dump(2) + "\n");
    if (args->json) fmt::print("{}\n", report.dump());
    else print_text(report);
  });
}

}  // namespace skipframe
