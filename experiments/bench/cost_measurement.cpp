#include "experiments/bench/cost_measurement.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "core/util/config.h"
#include "core/util/errors.h"
#include "core/util/machine_description.h"
#include "core/util/machine_load.h"
#include "envs/osmesa_renderer.h"
#include "experiments/bench/env_benchmark.h"
#include "experiments/bench/update_benchmark.h"

namespace skipframe {

std::string cost_number_text(double value) {
  return value >= 1000 ? fmt::format("{:.0f}", value) : fmt::format("{:.4g}", value);
}

namespace {

constexpr int kRenderSize = 100;  // the size the table's render rates are per (cost_model.h)

// The names of a map's keys, in order.
template <typename Map>
std::vector<std::string> key_names(const Map& map) {
  std::vector<std::string> names;
  for (const auto& entry : map) names.push_back(entry.first);
  return names;
}

std::string today() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &utc);
  return text;
}

void report_progress(const CostMeasurementOptions& options, const std::string& line) {
  if (options.progress) options.progress(line);
}

TaskCost measure_task(const std::string& task, const TaskCost& base, const CostMeasurementOptions& options) {
  const auto fine = measure_env_throughput(task, options.frames, kRenderSize, RenderQuality::Default);
  const auto fast = measure_env_throughput(task, options.frames, kRenderSize, RenderQuality::Fast);
  TaskCost cost;
  // Physics does not depend on the render setting: the larger of the two rates is the one less
  // disturbed by whatever else the machine ran.
  cost.control_steps_per_s =
      std::max(fine["control_steps_per_s"].get<double>(), fast["control_steps_per_s"].get<double>());
  cost.render_frames_per_s_default = fine["render_frames_per_s"].get<double>();
  cost.render_frames_per_s_fast = fast["render_frames_per_s"].get<double>();
  cost.frame_bytes = base.frame_bytes;
  report_progress(options, fmt::format("task {}: {:.0f} control steps/s, {:.1f} (default) and {:.1f} (fast) frames/s",
                                       task, cost.control_steps_per_s, cost.render_frames_per_s_default,
                                       cost.render_frames_per_s_fast));
  return cost;
}

double measure_step_ms(const std::string& obs, const std::string& method, const CostMeasurementOptions& options,
                       int batch, const std::vector<std::string>& extra_overrides, nlohmann::ordered_json* report_out) {
  UpdateBenchmarkRequest request;
  request.task = options.update_task;
  request.method = method;
  request.obs = obs;
  request.batch = batch;
  request.threads = options.threads;
  request.steps = options.steps > 0 ? options.steps : obs == "pixels" ? options.pixel_steps : options.state_steps;
  request.warmup = options.warmup;
  request.rates = false;
  request.overrides = options.overrides;
  request.overrides.insert(request.overrides.end(), extra_overrides.begin(), extra_overrides.end());
  nlohmann::ordered_json report = measure_agent_steps(request);
  const double step_ms = report["ms_per_agent_step"].get<double>();
  if (report_out != nullptr) *report_out = std::move(report);
  return step_ms;
}

ObsCost measure_obs(const std::string& obs, const ObsCost& base, const CostMeasurementOptions& options,
                    MeasuredSizes& sizes) {
  ObsCost cost;
  for (const std::string& method : key_names(base.step_ms)) {
    nlohmann::ordered_json report;
    const double step_ms = measure_step_ms(obs, method, options, options.batch, {}, &report);
    cost.step_ms[method] = step_ms;
    if (method == "sac") {
      cost.extra_ms = report["critic_update_ms"].get<double>();
      cost.act_ms = report["act_ms"].get<double>();
    }
    if (method == "sac_idm") cost.idm_fit_ms = report["breakdown_ms"]["idm_fit"].get<double>();
    sizes.batch = report["batch"].get<double>();
    if (obs == "pixels") {
      sizes.image_size = report["image_size"].get<double>();
      sizes.conv_filters = report["conv_filters"].get<double>();
    } else {
      sizes.hidden_dim = report["hidden_dim"].get<double>();
    }
    report_progress(options, fmt::format("{} {}: {:.1f} ms per agent step", obs, method, step_ms));
  }
  // Small sizes run below the arithmetic's rate: sac once more at a quarter of the size the runs
  // most often shrink (the batch from pixels, the hidden width from states) gives the exponent.
  const double full_ms = cost.step_ms.at("sac");
  if (obs == "pixels" && options.batch >= 8) {
    const int quarter = options.batch / 4;
    const double quarter_ms = measure_step_ms(obs, "sac", options, quarter, {}, nullptr);
    cost.batch_exponent = fitted_size_exponent(full_ms, options.batch, quarter_ms, quarter, 1.0);
    report_progress(options, fmt::format("pixels sac at batch {}: {:.1f} ms per agent step (batch exponent {:.2f})",
                                         quarter, quarter_ms, cost.batch_exponent));
  }
  if (obs == "states" && sizes.hidden_dim >= 8) {
    const int quarter = static_cast<int>(sizes.hidden_dim) / 4;
    const double quarter_ms =
        measure_step_ms(obs, "sac", options, options.batch, {fmt::format("agent.hidden_dim={}", quarter)}, nullptr);
    cost.hidden_dim_exponent = fitted_size_exponent(full_ms, sizes.hidden_dim, quarter_ms, quarter, 2.0);
    report_progress(options, fmt::format("states sac at hidden_dim {}: {:.1f} ms per agent step (hidden_dim exponent {:.2f})",
                                         quarter, quarter_ms, cost.hidden_dim_exponent));
  }
  return cost;
}

// A string as TOML text, quoted and escaped by the project's TOML library (core/util/config.h).
std::string toml_string(const std::string& text) {
  Config value;
  value.set_string("text", text);
  return value.value_text("text");
}

std::string obs_section(const std::string& obs, const ObsCost& cost) {
  std::string methods;
  for (const auto& [method, ms] : cost.step_ms) methods += (methods.empty() ? "" : ", ") + method + " = " + cost_number_text(ms);
  return fmt::format("[update.{}]\nstep_ms = {{ {} }}\nextra_ms = {}\nidm_fit_ms = {}\nact_ms = {}\nbatch_exponent = {:.3f}\n"
                     "hidden_dim_exponent = {:.3f}\n",
                     obs, methods, cost_number_text(cost.extra_ms), cost_number_text(cost.idm_fit_ms),
                     cost_number_text(cost.act_ms), cost.batch_exponent, cost.hidden_dim_exponent);
}

}  // namespace

double fitted_size_exponent(double full_ms, double full_size, double small_ms, double small_size, double arithmetic) {
  const double exponent = std::log(full_ms / small_ms) / std::log(full_size / small_size);
  // Noise can make the smaller measurement no faster: no fit then, rather than a wild one.
  if (!std::isfinite(exponent) || !(small_ms < full_ms) || !(small_size < full_size)) return arithmetic;
  return std::clamp(exponent, 0.3, 2.5);
}

CostMeasurementOptions quick_cost_measurement_options() {
  CostMeasurementOptions options;
  options.frames = 40;
  options.pixel_steps = 3;
  options.state_steps = 60;
  options.warmup = 1;
  return options;
}

CostTable measure_cost_table(const CostTable& base, const CostMeasurementOptions& options) {
  if (options.frames < 1) usage_error("--frames {} is out of range: it must be >= 1", options.frames);
  if (options.batch < 1) usage_error("--batch {} is out of range: it must be >= 1", options.batch);
  if (options.pixel_steps < 1 || options.state_steps < 1) usage_error("the timed agent steps must be >= 1");
  if (options.steps < 0) usage_error("--steps {} is out of range: it must be >= 1 (0 = the default)", options.steps);
  // extra_ms and act_ms come from sac's measurement and idm_fit_ms from sac_idm's (cost_model.h).
  for (const auto& [obs, cost] : {std::pair<const char*, const ObsCost&>{"pixels", base.pixels}, {"states", base.states}}) {
    if (cost.step_ms.count("sac") == 0 || cost.step_ms.count("sac_idm") == 0) {
      usage_error("the base table's update.{}.step_ms must list sac and sac_idm (it lists: {})", obs,
                  fmt::join(key_names(cost.step_ms), ", "));
    }
  }
  const std::vector<std::string> known = key_names(base.tasks);
  const std::vector<std::string> tasks = options.tasks.empty() ? known : options.tasks;
  for (const std::string& task : tasks) {
    if (base.tasks.count(task) == 0) {
      usage_error("--tasks: '{}' is not in the base table {}, whose replay bytes per frame the new table takes "
                  "(its tasks: {})",
                  task, base.file.string(), fmt::join(known, ", "));
    }
  }

  CostTable table;
  const double load_before = load_average_1min();
  for (const std::string& task : tasks) table.tasks[task] = measure_task(task, base.tasks.at(task), options);
  table.pixels = measure_obs("pixels", base.pixels, options, table.sizes);
  table.states = measure_obs("states", base.states, options, table.sizes);
  table.threads = options.threads;
  table.date = today();
  table.machine = fmt::format("{}; 1-minute load {:.1f} before, {:.1f} after", describe_machine(), load_before,
                              load_average_1min());
  return table;
}

std::string format_cost_table(const CostTable& table, const std::string& command, const std::string& commit) {
  std::string text =
      "# Costs measured by `skipframe bench costs` on the machine named below: the CPU-hour estimates of\n"
      "# `skipframe presets --costs FILE` and the --time of `skipframe sweep --slurm --costs FILE`.\n"
      "# Model: experiments/sweep/cost_model.h. Every number is at [measurement] threads. frame_bytes come\n"
      "# from the base table (compressed replay bytes per frame: the machine does not change them).\n";
  text += fmt::format(
      "[measurement]\nmachine = {}\ndate = {}\nthreads = {}\ncommit = {}\ncommands = [ {} ]\n"
      "batch = {}\nimage_size = {}\nconv_filters = {}\nhidden_dim = {}\n",
      toml_string(table.machine), toml_string(table.date), table.threads, toml_string(commit), toml_string(command),
      cost_number_text(table.sizes.batch), cost_number_text(table.sizes.image_size), cost_number_text(table.sizes.conv_filters),
      cost_number_text(table.sizes.hidden_dim));
  text += "\n# ---- per task: physics, rendering at 100x100, replay bytes per frame ----\n";
  for (const auto& [task, cost] : table.tasks) {
    text += fmt::format("[task.{}]\ncontrol_steps_per_s = {}\nrender_frames_per_s = {{ default = {}, fast = {} }}\n"
                        "frame_bytes = {}\n\n",
                        task, cost_number_text(cost.control_steps_per_s), cost_number_text(cost.render_frames_per_s_default),
                        cost_number_text(cost.render_frames_per_s_fast), cost_number_text(cost.frame_bytes));
  }
  text += "# ---- per agent step after the seed phase at M = 1 (act, sample, update), at the sizes above ----\n";
  text += obs_section("pixels", table.pixels) + "\n" + obs_section("states", table.states);
  return text;
}

}  // namespace skipframe
