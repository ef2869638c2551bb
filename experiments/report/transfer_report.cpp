#include "experiments/report/transfer_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/util/env_step_text.h"
#include "core/util/errors.h"
#include "core/util/text_table.h"

namespace skipframe {
namespace {

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// A measure of transfer.<label>: a finite number >= 0 (a root mean square), or with `may_be_null`
// null for one not measured.
double read_transfer_measure(const nlohmann::json& entry, const std::filesystem::path& file, const std::string& label,
                             const char* key, bool may_be_null) {
  if (!entry.contains(key)) {
    if (may_be_null) return kNotMeasured;  // files from before the held windows
    usage_error("{}: transfer.{} has no {}", file.string(), label, key);
  }
  const nlohmann::json& value = entry.at(key);
  if (value.is_null() && may_be_null) return kNotMeasured;
  if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0) {
    usage_error("{}: transfer.{}.{} = {}; allowed: a finite number >= 0{}", file.string(), label, key, value.dump(),
                may_be_null ? ", or null" : "");
  }
  return value.get<double>();
}

double mean_of(const std::vector<double>& values) {
  double total = 0.0;
  for (const double value : values) total += value;
  return total / static_cast<double>(values.size());
}

// Each seed's ratio, min-max to two decimals ("1.10-1.19×", one value where they agree), with the
// seeds counted where fewer than the row's have it.
std::string ratio_range(const std::vector<double>& ratios, std::size_t seeds) {
  if (ratios.empty()) return "-";
  const auto [low, high] = std::minmax_element(ratios.begin(), ratios.end());
  const std::string a = fmt::format("{:.2f}", *low), b = fmt::format("{:.2f}", *high);
  return (a == b ? a : a + "-" + b) + "×" + (ratios.size() < seeds ? fmt::format(" ({})", ratios.size()) : "");
}

struct LabelSeeds {
  std::string task, method, label;
  std::vector<TransferMeasures> seeds;
};

enum class TransferTable { States, Actions };

std::vector<std::string> row_of(const LabelSeeds& group, TransferTable table) {
  const bool states = table == TransferTable::States;
  std::vector<double> d1, held, d2, held_over_d1, d2_over_d1, d2_over_held, seed_shares;
  for (const TransferMeasures& m : group.seeds) {
    const double a = states ? m.d1_state : m.d1_action;
    const double h = states ? m.held_state : m.held_action;
    const double b = states ? m.d2_state_from_best : m.d2_action_from_best;
    d1.push_back(a);
    d2.push_back(b);
    // A ratio over 0 (an exact label) is no ratio: that seed is left out of the range, and counted.
    if (a > 0.0) d2_over_d1.push_back(b / a);
    if (std::isnan(h)) continue;
    held.push_back(h);
    if (a > 0.0) held_over_d1.push_back(h / a);
    if (h > 0.0) d2_over_held.push_back(b / h);
    if (b > a) seed_shares.push_back((b - h) / (b - a));
  }
  const std::size_t n = group.seeds.size();
  const double mean_d1 = mean_of(d1), mean_d2 = mean_of(d2);
  const double mean_held = held.empty() ? kNotMeasured : mean_of(held);
  std::string held_text = "-", share = "-";
  if (!held.empty())
    held_text = fmt::format("{:.3g}", mean_held) + (held.size() < n ? fmt::format(" ({})", held.size()) : "");
  // Of the means, where the held windows split the gap in two parts; the seeds' own shares beside
  // it show how far they agree (a seed's may fall outside 0-100%: its held error above its D2 one).
  if (held.size() == n && mean_d1 < mean_held && mean_held < mean_d2) {
    share = fmt::format("{:.0f}%", 100.0 * (mean_d2 - mean_held) / (mean_d2 - mean_d1));
    if (seed_shares.size() > 1) {
      const auto [low, high] = std::minmax_element(seed_shares.begin(), seed_shares.end());
      share += fmt::format(" ({:.0f}% to {:.0f}%{})", 100.0 * *low, 100.0 * *high,
                           seed_shares.size() < n ? fmt::format(", {} seeds", seed_shares.size()) : "");
    }
  }
  return {group.task,
          group.method,
          group.label,
          std::to_string(n),
          fmt::format("{:.3g}", mean_d1),
          held_text,
          fmt::format("{:.3g}", mean_d2),
          ratio_range(held_over_d1, n),
          ratio_range(d2_over_d1, n),
          ratio_range(d2_over_held, n),
          share};
}

// "64, 1024"; with `env_steps`, "100k, 500k".
std::string listed(const std::set<long long>& values, bool env_steps) {
  std::vector<std::string> parts;
  for (const long long value : values) parts.push_back(env_steps ? format_env_step(value) : std::to_string(value));
  return fmt::format("{}", fmt::join(parts, ", "));
}

// What one group's seeds must share, and the seed that set it, for the messages.
struct GroupProbe {
  std::string source;
  long long samples = 0, env_steps = 0;
};

// What one group's files gave: the first seed's probe (the others must match it), the seeds with a
// file, and each label's row and the seeds that have it.
struct GroupFiles {
  GroupProbe first;  // source empty until the group's first file
  std::vector<std::int64_t> probed;
  std::map<std::string, std::size_t> row_of_label;
  std::map<std::string, std::vector<std::int64_t>> seeds_of_label;
};

void check_alike(const GroupProbe& first, const ProbeFileHeader& file, const std::string& source,
                 const std::string& file_name, const CurveGroup& group) {
  const auto refuse = [&](const char* key, const std::string& a, const std::string& b) {
    usage_error("{} on {}: {}'s {} has {} {}, {}'s {}; probe every seed alike", group.label, group.task, first.source,
                file_name, key, a, source, b);
  };
  if (file.env_steps != first.env_steps) {
    refuse("env_steps", format_env_step(first.env_steps), format_env_step(file.env_steps));
  }
  if (file.samples != first.samples) refuse("samples", std::to_string(first.samples), std::to_string(file.samples));
}

}  // namespace

ProbeTransfer read_probe_transfer(const std::filesystem::path& file) {
  nlohmann::json json = read_json_object_file(file);
  if (!json.contains("transfer")) {
    usage_error(
        "{}: it has no transfer; allowed: a file of one checkpoint, `skipframe probe --run DIR --json` "
        "(without --every-evaluation)",
        file.string());
  }
  ProbeTransfer result;
  result.header = read_probe_header(json, file);
  const nlohmann::json& transfer = json["transfer"];
  if (transfer.is_null()) return result;
  if (!transfer.is_object())
    usage_error("{}: transfer = {}; allowed: an object, or null", file.string(), transfer.dump());
  for (const auto& [label, entry] : transfer.items()) {
    if (!entry.is_object()) usage_error("{}: transfer.{} = {}; allowed: an object", file.string(), label, entry.dump());
    TransferMeasures m;
    m.d1_state = read_transfer_measure(entry, file, label, "d1_state_error", false);
    m.d2_state_from_best = read_transfer_measure(entry, file, label, "d2_state_from_best", false);
    m.d1_action = read_transfer_measure(entry, file, label, "d1_action_error", false);
    m.d2_action_from_best = read_transfer_measure(entry, file, label, "d2_action_from_best", false);
    m.held_state = read_transfer_measure(entry, file, label, "held_state_error", true);
    m.held_action = read_transfer_measure(entry, file, label, "held_action_error", true);
    result.labels.emplace_back(label, m);
  }
  return result;
}

std::string transfer_report_table(const std::vector<CurveGroup>& runs, const std::string& file_name, bool markdown) {
  std::vector<LabelSeeds> rows;
  std::string scale, scale_source;  // every file's, and the first file that had it
  std::set<long long> samples, env_steps;
  int files = 0;
  std::vector<GroupFiles> groups(runs.size());
  const std::vector<std::size_t> probed_groups =
      walk_probe_files(runs, file_name, "--transfer", [&](std::size_t g, std::size_t s, const std::filesystem::path& file) {
        const CurveGroup& group = runs[g];
        const SeedCurve& seed = group.seeds[s];
        GroupFiles& files_of_group = groups[g];
        const ProbeTransfer transfer = read_probe_transfer(file);
        const ProbeFileHeader& header = transfer.header;
        if (files_of_group.first.source.empty()) {
          files_of_group.first = {seed.source, header.samples, header.env_steps};
        } else {
          check_alike(files_of_group.first, header, seed.source, file_name, group);
        }
        if (scale_source.empty()) {
          scale = header.scale;
          scale_source = seed.source;
        } else if (header.scale != scale) {
          usage_error("{}'s {} is in the {} scale, {}'s in the {} scale; probe them alike (probe --scale)",
                      scale_source, file_name, scale, seed.source, header.scale);
        }
        samples.insert(header.samples);
        env_steps.insert(header.env_steps);
        ++files;
        files_of_group.probed.push_back(seed.seed);
        for (const auto& [label, measures] : transfer.labels) {
          auto found = files_of_group.row_of_label.find(label);
          if (found == files_of_group.row_of_label.end()) {
            found = files_of_group.row_of_label.emplace(label, rows.size()).first;
            rows.push_back({group.task, group.label, label, {}});
          }
          rows[found->second].seeds.push_back(measures);
          files_of_group.seeds_of_label[label].push_back(seed.seed);
        }
        return header;
      });
  for (const std::size_t g : probed_groups) {
    const std::vector<std::int64_t>& probed = groups[g].probed;
    for (const auto& [label, seeds] : groups[g].seeds_of_label) {
      if (seeds.size() == probed.size()) continue;
      std::vector<std::int64_t> without;
      for (const std::int64_t s : probed) {
        if (std::find(seeds.begin(), seeds.end(), s) == seeds.end()) without.push_back(s);
      }
      spdlog::warn(
          "{} on {}: the {} of {} no transfer of {} (probed with --no-best, or by a binary without it), "
          "left out of its row",
          runs[g].label, runs[g].task, file_name, seeds_have(without), label);
    }
  }
  if (rows.empty()) return fmt::format("no label to transfer in the {} files read (agents without an IDM)\n", files);
  const std::vector<std::string> header = {
      "task",      "method",  "label",     "seeds",          "on D1", "on held windows", "on D2, from best",
      "held / D1", "D2 / D1", "D2 / held", "switching share"};
  std::vector<ColumnAlign> align(header.size(), ColumnAlign::Right);
  align[0] = align[1] = align[2] = ColumnAlign::Left;
  const TableStyle style = markdown ? TableStyle::Markdown : TableStyle::Plain;
  std::vector<std::vector<std::string>> states, actions;
  for (const LabelSeeds& row : rows) {
    states.push_back(row_of(row, TransferTable::States));
    actions.push_back(row_of(row, TransferTable::Actions));
  }
  return fmt::format(
      "States (each qpos and qvel coordinate in units of the D2 view's spread):\n\n{}\nActions (root mean square over "
      "action dimensions):\n\n{}\nFrom D1 to D2 (docs/probe.md): a label's error on D1 windows, against the recorded "
      "end state (states) and action (actions); on the held windows (each D2 sample's start, its window's first "
      "action held for K steps: constant windows the IDM never trained on), against the held end state and that "
      "action; on D2, its distance from where `best`'s constant action ends, and from that action. Means over seeds; "
      "the ratios are each seed's, min-max; switching share: (D2 - held) / (D2 - D1) of the means, the part of the "
      "gap the held windows leave to the switching windows, given where D1 < held < D2, each seed's own in brackets. "
      "A number in brackets after a mean or a ratio counts the seeds that have it. {} files {} ({} scale, {} samples "
      "a view, at env step {}).\n",
      format_table(header, states, align, style), format_table(header, actions, align, style), files, file_name, scale,
      listed(samples, false), listed(env_steps, true));
}

}  // namespace skipframe
