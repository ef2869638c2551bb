#include "experiments/report/transfer_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/util/env_step_text.h"
#include "core/util/errors.h"
#include "core/util/text_file.h"
#include "core/util/text_table.h"

namespace skipframe {
namespace {

double measure(const nlohmann::json& entry, const std::filesystem::path& file, const std::string& label, const char* key,
               bool may_be_null) {
  if (!entry.contains(key)) usage_error("{}: transfer.{} has no {}", file.string(), label, key);
  const nlohmann::json& value = entry.at(key);
  if (value.is_null() && may_be_null) return std::numeric_limits<double>::quiet_NaN();
  if (!value.is_number()) usage_error("{}: transfer.{}.{} = {} is not a number", file.string(), label, key, value.dump());
  return value.get<double>();
}

double mean_of(const std::vector<double>& values) {
  double total = 0.0;
  for (const double value : values) total += value;
  return total / static_cast<double>(values.size());
}

// Each seed's ratio, min-max to two decimals ("1.10-1.19×", one value where they agree).
std::string ratio_range(const std::vector<double>& ratios) {
  if (ratios.empty()) return "-";
  const auto [low, high] = std::minmax_element(ratios.begin(), ratios.end());
  const std::string a = fmt::format("{:.2f}", *low), b = fmt::format("{:.2f}", *high);
  return (a == b ? a : a + "-" + b) + "×";
}

struct LabelSeeds {
  std::string task, method, label;
  std::vector<TransferMeasures> seeds;
};

std::vector<std::string> row_of(const LabelSeeds& group, bool states) {
  std::vector<double> d1, held, d2, held_over_d1, d2_over_d1, d2_over_held;
  for (const TransferMeasures& m : group.seeds) {
    const double a = states ? m.d1_state : m.d1_action;
    const double h = states ? m.held_state : m.held_action;
    const double b = states ? m.d2_state_from_best : m.d2_action_from_best;
    d1.push_back(a);
    d2.push_back(b);
    d2_over_d1.push_back(b / a);
    if (std::isnan(h)) continue;
    held.push_back(h);
    held_over_d1.push_back(h / a);
    d2_over_held.push_back(b / h);
  }
  std::string held_text = "-", share = "-";
  if (!held.empty()) {
    held_text = fmt::format("{:.3g}", mean_of(held));
    if (held.size() != group.seeds.size()) held_text += fmt::format(" ({})", held.size());
  }
  // The share is of the means, over every seed; none unless D1 < held < D2, where the held windows
  // split the gap in two parts (near no gap, noise puts held anywhere).
  if (held.size() == group.seeds.size() && mean_of(d1) < mean_of(held) && mean_of(held) < mean_of(d2)) {
    share = fmt::format("{:.0f}%", 100.0 * (mean_of(d2) - mean_of(held)) / (mean_of(d2) - mean_of(d1)));
  }
  return {group.task,
          group.method,
          group.label,
          std::to_string(group.seeds.size()),
          fmt::format("{:.3g}", mean_of(d1)),
          held_text,
          fmt::format("{:.3g}", mean_of(d2)),
          ratio_range(held_over_d1),
          ratio_range(d2_over_d1),
          ratio_range(d2_over_held),
          share};
}

std::string joined(const std::set<long long>& values, bool env_steps) {
  std::string text;
  for (const long long value : values) {
    text += (text.empty() ? "" : ", ") + (env_steps ? format_env_step(value) : std::to_string(value));
  }
  return text;
}

}  // namespace

ProbeTransfer read_probe_transfer(const std::filesystem::path& file) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(read_text_file(file));
  } catch (const nlohmann::json::exception& e) {
    usage_error("{} is not valid JSON: {}", file.string(), e.what());
  }
  if (!json.is_object() || !json.contains("transfer")) {
    usage_error("{}: not a probe file (`skipframe probe --json`): it has no transfer", file.string());
  }
  ProbeTransfer result;
  if (json.contains("scale") && json["scale"].is_string()) result.scale = json["scale"].get<std::string>();
  if (json.contains("samples") && json["samples"].is_number_integer()) result.samples = json["samples"].get<long long>();
  if (json.contains("env_steps") && json["env_steps"].is_number_integer()) result.env_steps = json["env_steps"].get<long long>();
  const nlohmann::json& transfer = json["transfer"];
  if (transfer.is_null()) return result;
  if (!transfer.is_object()) usage_error("{}: transfer = {} is not an object", file.string(), transfer.dump());
  for (const auto& [label, entry] : transfer.items()) {
    if (!entry.is_object()) usage_error("{}: transfer.{} = {} is not an object", file.string(), label, entry.dump());
    TransferMeasures m;
    m.d1_state = measure(entry, file, label, "d1_state_error", false);
    m.d2_state_from_best = measure(entry, file, label, "d2_state_from_best", false);
    m.d1_action = measure(entry, file, label, "d1_action_error", false);
    m.d2_action_from_best = measure(entry, file, label, "d2_action_from_best", false);
    // Files from before the held windows have no held values: NaN, as where none were measured.
    m.held_state = entry.contains("held_state_error") ? measure(entry, file, label, "held_state_error", true)
                                                      : std::numeric_limits<double>::quiet_NaN();
    m.held_action = entry.contains("held_action_error") ? measure(entry, file, label, "held_action_error", true)
                                                        : std::numeric_limits<double>::quiet_NaN();
    result.labels.emplace_back(label, m);
  }
  return result;
}

std::string transfer_report_table(const std::vector<CurveGroup>& runs, const std::string& file_name, bool markdown) {
  std::vector<LabelSeeds> groups;
  std::set<std::string> scales;
  std::set<long long> samples, env_steps;
  int files = 0;
  for (const CurveGroup& group : runs) {
    if (group.reference) continue;
    std::map<std::string, std::size_t> by_label;  // label -> index in groups
    std::string group_scale, scale_source;
    std::vector<std::string> unprobed;
    for (const SeedCurve& seed : group.seeds) {
      const std::filesystem::path file = std::filesystem::path(seed.source) / file_name;
      if (!std::filesystem::is_regular_file(file)) {
        unprobed.push_back(std::to_string(seed.seed));
        continue;
      }
      const ProbeTransfer transfer = read_probe_transfer(file);
      ++files;
      if (!scale_source.empty() && transfer.scale != group_scale) {
        usage_error("{} on {}: {}'s {} is in the {} scale, {}'s in the {} scale; probe them alike (probe --scale)",
                    group.label, group.task, scale_source, file_name, group_scale, seed.source, transfer.scale);
      }
      group_scale = transfer.scale;
      scale_source = seed.source;
      scales.insert(transfer.scale);
      samples.insert(transfer.samples);
      env_steps.insert(transfer.env_steps);
      for (const auto& [label, measures] : transfer.labels) {
        auto found = by_label.find(label);
        if (found == by_label.end()) {
          found = by_label.emplace(label, groups.size()).first;
          groups.push_back({group.task, group.label, label, {}});
        }
        groups[found->second].seeds.push_back(measures);
      }
    }
    if (!unprobed.empty()) {
      spdlog::warn("{} on {}: seed{} {} ha{} no {}, left out", group.label, group.task, unprobed.size() == 1 ? "" : "s",
                   fmt::join(unprobed, ", "), unprobed.size() == 1 ? "s" : "ve", file_name);
    }
  }
  if (files == 0) {
    usage_error("no run here has {}; `skipframe probe --run DIR --json > DIR/{}` makes one from a run's checkpoint",
                file_name, file_name);
  }
  if (groups.empty()) return fmt::format("no label to transfer in the {} files read (agents without an IDM)\n", files);
  const std::vector<std::string> header = {"task", "method", "label", "seeds", "on D1", "on held windows",
                                           "on D2, from best", "held / D1", "D2 / D1", "D2 / held", "switching share"};
  std::vector<ColumnAlign> align(header.size(), ColumnAlign::Right);
  align[0] = align[1] = align[2] = ColumnAlign::Left;
  const TableStyle style = markdown ? TableStyle::Markdown : TableStyle::Plain;
  std::vector<std::vector<std::string>> states, actions;
  for (const LabelSeeds& group : groups) {
    states.push_back(row_of(group, true));
    actions.push_back(row_of(group, false));
  }
  std::string scale_text;
  for (const std::string& scale : scales) scale_text += (scale_text.empty() ? "" : ", ") + scale;
  return fmt::format(
      "States (each qpos and qvel coordinate in units of D2's spread):\n\n{}\nActions (root mean square over action "
      "dimensions):\n\n{}\nFrom D1 to D2 (docs/probe.md): a label's error on D1 windows against the recorded action; on "
      "the held windows (each D2 sample's start, its window's first action held for K steps: constant windows the "
      "IDM never trained on) against that action; on D2, its distance from where `best`'s constant action ends. "
      "Means over seeds; the ratios are each seed's, min-max; switching share: (D2 - held) / (D2 - D1) of the means, "
      "the part of the gap the held windows do not explain (only where D1 < held < D2). {} files {} ({} scale, {} samples a view, at env step "
      "{}); a number in brackets counts the seeds with held windows.\n",
      format_table(header, states, align, style), format_table(header, actions, align, style), files, file_name,
      scale_text, joined(samples, false), joined(env_steps, true));
}

}  // namespace skipframe
