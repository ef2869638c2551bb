#include "experiments/report/probe_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <set>

#include "core/util/config.h"
#include "core/util/csv_table.h"
#include "core/util/errors.h"
#include "core/util/nearest_name.h"
#include "core/util/env_step_text.h"
#include "core/util/text_table.h"
#include "core/trainer/pseudo_action_probe.h"

namespace skipframe {

ProbeRows read_probe_rows(const std::filesystem::path& run_directory) {
  ProbeRows rows;
  const std::filesystem::path path = run_directory / "train.csv";
  if (!std::filesystem::exists(path)) return rows;
  CsvTable table = CsvTable::read(path);
  if (table.last_row_unterminated()) table.drop_last_row();  // a run still writing it
  const std::optional<std::size_t> step_column = table.find_column("probe_env_step");
  if (!step_column) return rows;
  for (std::size_t row = 0; row < table.row_count(); ++row) {
    const std::string& step_text = table.text(row, *step_column);
    if (step_text == "nan") continue;
    std::map<std::string, double>& values = rows[static_cast<std::int64_t>(table.number(row, *step_column))];
    for (std::size_t column = 0; column < table.header().size(); ++column) {
      const std::string& name = table.header()[column];
      if ((name.rfind("probe_", 0) != 0 && name != "d2_size" && name != "d1_size") || column == *step_column) continue;
      const std::string& text = table.text(row, column);
      values[name] = text == "nan" ? std::nan("") : table.number(row, column);
    }
  }
  return rows;
}

ProbeFile read_probe_file(const std::filesystem::path& file) {
  const nlohmann::json json = read_json_object_file(file);
  if (json.contains("evaluations")) {
    usage_error("{}: it holds the probes of {} evaluations (`skipframe probe --every-evaluation`); allowed: a file of "
                "one checkpoint, `skipframe probe --run DIR --json`",
                file.string(), json["evaluations"].is_array() ? std::to_string(json["evaluations"].size()) : "its");
  }
  const auto view = [&](const char* key) -> const nlohmann::json& {
    if (!json.contains(key) || !(json[key].is_object() || json[key].is_null())) {
      usage_error("{}: {} = {}; allowed: an object (a file of one checkpoint, `skipframe probe --run DIR --json`, "
                  "without --every-evaluation)",
                  file.string(), key, json.contains(key) ? json[key].dump() : "(missing)");
    }
    return json[key];
  };
  const nlohmann::json& candidates = view("candidates");
  const nlohmann::json& d1 = json.contains("d1") ? view("d1") : nlohmann::json();
  ProbeFile probe;
  probe.header = read_probe_header(json, file);
  std::map<std::string, double>& values = probe.rows[probe.header.env_steps];
  for (const auto& [prefix, entries] : {std::pair<std::string, const nlohmann::json*>{"probe_", &candidates},
                                        std::pair<std::string, const nlohmann::json*>{"probe_d1_", &d1}}) {
    if (entries->is_null()) continue;
    for (const auto& [candidate, measures] : entries->items()) {
      if (measures.is_null()) continue;  // a candidate the run has not (idm without an IDM)
      for (const std::string& kind : probe_error_kinds()) {
        if (!measures.contains(kind)) continue;  // a measure added after the file was written
        const nlohmann::json& value = measures[kind];
        if (!value.is_number() && !value.is_null()) {
          usage_error("{}: {}.{}.{} = {}; allowed: a number, or null", file.string(),
                      prefix == "probe_" ? "candidates" : "d1", candidate, kind, value.dump());
        }
        values[prefix + candidate + "_" + kind] = value.is_null() ? std::nan("") : value.get<double>();
      }
    }
  }
  return probe;
}

namespace {

// The run.probe_scale a run's probes were logged with ("samples" for a run begun before the
// setting existed, as the trainer resolves it on resume); empty for a source without config.toml
// (a peer's CSV), which logged no probes.
std::string logged_probe_scale(const std::filesystem::path& source) {
  const std::filesystem::path config = source / "config.toml";
  if (!std::filesystem::is_regular_file(config)) return "";
  return Config::load_file(config).get_string("run.probe_scale", "samples");
}

// The scale all of a group's seeds logged with (`seed_scales`, one a seed: its config's
// run.probe_scale or its probe file's scale; empty for none): a mean over seeds scaled two ways
// would mix two measures, so that is refused, naming a run of each.
std::string group_probe_scale(const CurveGroup& group, const std::vector<std::string>& seed_scales) {
  std::string scale, first_source;
  for (std::size_t k = 0; k < group.seeds.size(); ++k) {
    const SeedCurve& seed = group.seeds[k];
    const std::string& seed_scale = seed_scales[k];
    if (seed_scale.empty()) continue;
    if (scale.empty()) {
      scale = seed_scale;
      first_source = seed.source;
    } else if (seed_scale != scale) {
      usage_error("the runs of {} {} were probed in different scales: {} in the {} scale, {} in the {} scale; report "
                  "them apart",
                  group.task, group.label, first_source, scale, seed.source, seed_scale);
    }
  }
  return scale;
}

// "mean ± std (n)", "(n/N)" when only n of the N seeds have reached the step; "-" without values.
std::string format_cell(const SeedStatistic& statistic) {
  if (statistic.count == 0) return "-";
  const std::string count = statistic.count == statistic.total
                                ? fmt::format("{}", statistic.total)
                                : fmt::format("{}/{}", statistic.count, statistic.total);
  return fmt::format("{:.3g} ± {:.2g} ({})", statistic.mean, statistic.std, count);
}

// One candidate's logged errors of one kind as a curve: every seed of `group` (a seed that never
// measured it has no points), each probe that measured it as a point.
CurveGroup candidate_curve(const CurveGroup& group, const std::vector<ProbeRows>& probes, const std::string& candidate,
                           const std::string& kind) {
  const std::string column = fmt::format("probe_{}_{}", candidate, kind);
  CurveGroup curve;
  curve.task = group.task + " " + group.label;
  curve.method = candidate;
  curve.label = candidate;
  curve.obs = group.obs;
  curve.action_repeat = group.action_repeat;
  for (std::size_t k = 0; k < probes.size(); ++k) {
    SeedCurve points;
    points.seed = group.seeds[k].seed;
    points.source = group.seeds[k].source;
    points.covered_env_steps = group.seeds[k].covered_env_steps;
    for (const auto& [step, values] : probes[k]) {
      const auto found = values.find(column);
      if (found != values.end() && !std::isnan(found->second)) points.points.push_back({step, found->second});
    }
    curve.seeds.push_back(points);
  }
  return curve;
}

}  // namespace

const std::vector<std::string>& probe_error_kinds() {
  static const std::vector<std::string> kinds = {"state_error", "position_error", "velocity_error", "reward_error",
                                                 "pixel_error",  "policy_distance"};
  return kinds;
}

void check_probe_error_kind(const std::string& kind, const std::string& option) {
  const std::vector<std::string>& kinds = probe_error_kinds();
  if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) return;
  // "reward" is the likeliest slip: the errors are named as train.csv's columns end.
  const bool short_name = std::find(kinds.begin(), kinds.end(), kind + "_error") != kinds.end();
  usage_error("{} {}: not a measure the probe gives; allowed: {}{}", option, kind, fmt::join(kinds, ", "),
              short_name ? fmt::format(" (did you mean '{}_error'?)", kind) : did_you_mean(kind, kinds));
}

void check_logged_probe_kind(const std::string& kind, const std::string& option) {
  check_probe_error_kind(kind, option);
  if (kind != "policy_distance") return;
  usage_error("{} policy_distance: the trainer logs no policy distance, so train.csv has none; it is in the files of "
              "`skipframe probe --run DIR --json > DIR/FILE`, read with --probe-file FILE (`skipframe report DIRS "
              "--probe --probe-file FILE --probe-error policy_distance`)",
              option);
}

namespace {

// The rows of one view's table: `prefix` "" for D2's candidates, "d1_" for the d1 view's.
std::vector<std::vector<std::string>> view_rows(const std::vector<CurveGroup>& runs,
                                               const std::vector<std::vector<ProbeRows>>& probes,
                                               const std::vector<std::string>& scales, bool scale_column,
                                               const std::vector<std::string>& candidates,
                                               const std::vector<std::string>& kinds, const std::string& prefix,
                                               const std::vector<std::int64_t>& steps) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    std::vector<CurveGroup> columns;  // in header order
    for (const std::string& kind : kinds) {
      for (const std::string& candidate : candidates) {
        columns.push_back(candidate_curve(runs[g], probes[g], prefix + candidate, kind));
      }
    }
    for (std::int64_t step : steps) {
      std::vector<std::string> row = {runs[g].task, runs[g].label, format_env_step(step)};
      if (scale_column) row.push_back(scales[g].empty() ? "-" : scales[g]);
      // The rule of the return tables: each seed's last probe at or before the step, once the seed
      // has trained up to the step.
      for (const CurveGroup& column : columns) row.push_back(format_cell(statistic_at(column, step)));
      rows.push_back(row);
    }
  }
  return rows;
}

// The recorded actions replayed from a stored state must reach the stored end: a group where they
// do not (reacher-easy's reward and frames from binaries that did not store its target) gets one
// warning per kind, as none of its candidates' errors of that kind are the episode's.
void warn_of_unfaithful_replays(const std::vector<CurveGroup>& runs, const std::vector<std::vector<ProbeRows>>& probes,
                                const std::vector<std::string>& kinds) {
  constexpr double kReplayTolerance = 1e-4;  // rewards are stored as float32: ~1e-7 off
  for (std::size_t g = 0; g < runs.size(); ++g) {
    for (const std::string& kind : kinds) {
      double worst = 0.0;
      for (const ProbeRows& seed : probes[g]) {
        for (const auto& [step, values] : seed) {
          if (kind == "policy_distance") continue;  // the recorded action is not the policy's
          for (const char* view : {"probe_recorded_", "probe_d1_recorded_"}) {
            const auto found = values.find(view + kind);
            if (found != values.end() && !std::isnan(found->second)) worst = std::max(worst, found->second);
          }
        }
      }
      if (worst > kReplayTolerance) {
        spdlog::warn("{} {}: the recorded actions replay to a {} of up to {:.3g}, not 0, so its {}s are not the "
                     "episode's (docs/probe.md, \"What is stored\")",
                     runs[g].task, runs[g].label, kind, worst, kind);
      }
    }
  }
}

// "state" for state_error: the header's short name of a kind.
std::string kind_word(const std::string& kind) { return kind.substr(0, kind.find('_')); }

}  // namespace

std::string probe_report_table(const std::vector<CurveGroup>& all_runs, std::vector<std::int64_t> steps, bool markdown,
                               std::vector<std::string> kinds, const std::string& probe_file) {
  const bool from_files = !probe_file.empty();
  for (const std::string& kind : kinds) {
    if (from_files) {
      check_probe_error_kind(kind, "--probe-error");
    } else {
      check_logged_probe_kind(kind, "--probe-error");
    }
  }
  // Each seed's probes and scale, from train.csv and config.toml or from its probe file; from files,
  // a seed without one has none, and a group none of whose seeds has one is left out of the tables.
  std::vector<CurveGroup> runs;
  std::vector<std::vector<ProbeRows>> probes;
  std::vector<std::vector<std::string>> seed_scales;
  std::set<std::int64_t> file_steps;
  const auto keep = [&](const CurveGroup& group, std::vector<ProbeRows> group_probes,
                        std::vector<std::string> group_scales) {
    runs.push_back(group);
    probes.push_back(std::move(group_probes));
    seed_scales.push_back(std::move(group_scales));
  };
  if (from_files) {
    std::vector<std::vector<ProbeRows>> file_probes(all_runs.size());
    std::vector<std::vector<std::string>> file_scales(all_runs.size());
    for (std::size_t g = 0; g < all_runs.size(); ++g) {
      file_probes[g].resize(all_runs[g].seeds.size());
      file_scales[g].resize(all_runs[g].seeds.size());
    }
    const std::vector<std::size_t> probed_groups =
        walk_probe_files(all_runs, probe_file, "--probe-file", [&](std::size_t g, std::size_t s, const auto& file) {
          ProbeFile probe = read_probe_file(file);
          file_probes[g][s] = std::move(probe.rows);
          file_scales[g][s] = probe.header.scale;
          file_steps.insert(probe.header.env_steps);
          return probe.header;
        });
    for (const std::size_t g : probed_groups) keep(all_runs[g], std::move(file_probes[g]), std::move(file_scales[g]));
    steps.assign(file_steps.begin(), file_steps.end());
  } else {
    for (const CurveGroup& group : all_runs) {
      std::vector<ProbeRows> group_probes;
      std::vector<std::string> group_scales;
      for (const SeedCurve& seed : group.seeds) {
        group_probes.push_back(read_probe_rows(seed.source));
        group_scales.push_back(logged_probe_scale(seed.source));
      }
      keep(group, std::move(group_probes), std::move(group_scales));
    }
  }
  // Which errors some run measured, and whether any logged the d1 view, in one pass over the probes.
  std::set<std::string> logged_kinds;
  bool any_d1 = false;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    for (const ProbeRows& seed_probes : probes[g]) {
      for (const auto& [step, values] : seed_probes) {
        for (const auto& [name, value] : values) {
          if (std::isnan(value)) continue;
          for (const std::string& kind : probe_error_kinds()) {
            if (name.size() > kind.size() && name.compare(name.size() - kind.size(), kind.size(), kind) == 0) {
              logged_kinds.insert(kind);
            }
          }
          if (name.rfind("probe_d1_", 0) == 0) any_d1 = true;
        }
      }
    }
  }
  // A kind asked for that no run logged would be a table of dashes.
  for (const std::string& kind : kinds) {
    if (logged_kinds.count(kind) != 0) continue;
    if (from_files) {
      usage_error("--probe-error {}: no run group's {} has it (files written before the probe measured it, or a "
                  "state run's pixel error)",
                  kind, probe_file);
    }
    usage_error("--probe-error {}: none of the {} run groups logged it (runs trained before the probe measured it, "
                "or a state run's pixel error)",
                kind, runs.size());
  }
  // By default the state error, and the pixel error when some pixel run rendered.
  if (kinds.empty()) {
    kinds = {"state_error"};
    if (logged_kinds.count("pixel_error") != 0) kinds.push_back("pixel_error");
  }
  std::vector<std::string> scales(runs.size());
  std::vector<std::string> distinct_scales;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    scales[g] = group_probe_scale(runs[g], seed_scales[g]);
    const bool seen = std::find(distinct_scales.begin(), distinct_scales.end(), scales[g]) != distinct_scales.end();
    if (!scales[g].empty() && !seen) distinct_scales.push_back(scales[g]);
  }
  // A scale column only when the groups shown differ in it; the note under the table says which.
  const bool scale_column = distinct_scales.size() > 1;
  const auto table = [&](const std::vector<std::string>& candidates, const std::vector<std::string>& view_kinds,
                         const std::string& prefix) {
    std::vector<std::string> header = {"task", "method", "env step"};
    if (scale_column) header.push_back("scale");
    for (const std::string& kind : view_kinds) {
      for (const std::string& candidate : candidates) {
        header.push_back(view_kinds.size() > 1 ? fmt::format("{} ({})", candidate, kind_word(kind)) : candidate);
      }
    }
    std::vector<ColumnAlign> align(scale_column ? 4 : 3, ColumnAlign::Left);
    align.resize(header.size(), ColumnAlign::Right);
    return format_table(header,
                        view_rows(runs, probes, scales, scale_column, candidates, view_kinds, prefix, steps), align,
                        markdown ? TableStyle::Markdown : TableStyle::Plain);
  };

  warn_of_unfaithful_replays(runs, probes, kinds);
  std::string text = table(probe_candidate_names(), kinds, "");
  // The d1 view renders nothing, so it has every kind but the pixel error.
  std::vector<std::string> d1_kinds;
  for (const std::string& kind : kinds) {
    if (kind != "pixel_error") d1_kinds.push_back(kind);
  }
  const bool d1_table = any_d1 && !d1_kinds.empty();
  if (d1_table) {
    text += "\nOn D1 windows (the d1 view: the action held for the window known exactly), the same samples count:\n\n" +
            table(probe_d1_candidate_names(), d1_kinds, "d1_");
  }
  const std::string scale_setting = from_files ? "probe --scale" : "run.probe_scale";
  const std::string set_to = from_files ? " " : " = ";
  const std::string scale_note =
      scale_column ? "each coordinate scaled by the spread of the recorded end states over the probed samples "
                     "(samples) or over every D2 transition drawn from (d2), as the scale column says (" +
                         scale_setting + ")"
      : distinct_scales.size() == 1 && distinct_scales.front() == "d2"
          ? "each coordinate scaled by the spread of the recorded end states over every D2 transition drawn from (" +
                scale_setting + set_to + "d2)"
          : "each coordinate scaled by the spread of the recorded end states over the probed samples (" +
                scale_setting + set_to + "samples)";
  const bool policy = std::find(kinds.begin(), kinds.end(), "policy_distance") != kinds.end();
  const bool errors = !policy || kinds.size() > 1;
  std::string measures;
  if (errors) {
    std::vector<std::string> error_kinds;
    std::copy_if(kinds.begin(), kinds.end(), std::back_inserter(error_kinds),
                 [](const std::string& kind) { return kind != "policy_distance"; });
    measures = fmt::format("{}", fmt::join(error_kinds, ", ")) +
               ", the error reached by replaying skipped-frame transitions with each candidate action (state, position "
               "and velocity errors normalised, " + scale_note + "; the reward error |replayed reward sum - recorded "
               "sum|; recorded's errors are the zero check)";
  }
  if (policy) {
    measures += std::string(errors ? "; " : "") +
                "policy_distance, each candidate's action against the policy's mean action at the transition's start, "
                "root mean square over action dimensions (recorded has none where it switches action)";
  }
  return text + "\nPseudo-action probe (docs/probe.md): " + measures + "; mean ± population std over seeds (seeds counted), each seed's " +
         (from_files ? "probe in its " + probe_file : std::string("last probe at or before the step")) +
         ". - where not measured (idm: agents without an IDM; best: probed without its search" +
         (d1_table ? from_files ? "; the D1 table: files without the d1 view" : "; the D1 table: runs trained before the d1 view"
                   : "") +
         ").\n";
}

std::vector<CurveGroup> probe_curves(const std::vector<CurveGroup>& runs, const std::string& kind) {
  std::vector<CurveGroup> curves;
  for (const CurveGroup& group : runs) {
    if (group.reference) continue;
    std::vector<ProbeRows> seeds;
    std::vector<std::string> seed_scales;
    for (const SeedCurve& seed : group.seeds) {
      seeds.push_back(read_probe_rows(seed.source));
      seed_scales.push_back(logged_probe_scale(seed.source));
    }
    group_probe_scale(group, seed_scales);  // refuses a group whose seeds logged with different scales
    // D2's candidates, then the d1 view's ("idm (D1)"), which renders nothing: no pixel error.
    std::vector<std::pair<std::string, std::string>> columns;  // (column's candidate, label)
    for (const std::string& candidate : probe_candidate_names()) columns.emplace_back(candidate, candidate);
    if (kind != "pixel_error") {
      for (const std::string& candidate : probe_d1_candidate_names()) {
        columns.emplace_back("d1_" + candidate, candidate + " (D1)");
      }
    }
    for (const auto& [candidate, label] : columns) {
      if (candidate == "recorded" || candidate == "d1_recorded") continue;
      CurveGroup curve = candidate_curve(group, seeds, candidate, kind);
      curve.method = curve.label = label;
      // A figure draws only the seeds that measured the candidate.
      curve.seeds.erase(std::remove_if(curve.seeds.begin(), curve.seeds.end(),
                                       [](const SeedCurve& seed) { return seed.points.empty(); }),
                        curve.seeds.end());
      if (!curve.seeds.empty()) curves.push_back(curve);
    }
  }
  return curves;
}

}  // namespace skipframe
