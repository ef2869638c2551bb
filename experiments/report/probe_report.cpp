#include "experiments/report/probe_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/util/config.h"
#include "core/util/csv_table.h"
#include "core/util/errors.h"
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

namespace {

// The run.probe_scale a run's probes were logged with ("samples" for a run begun before the
// setting existed, as the trainer resolves it on resume); empty for a source without config.toml
// (a peer's CSV), which logged no probes.
std::string logged_probe_scale(const std::filesystem::path& source) {
  const std::filesystem::path config = source / "config.toml";
  if (!std::filesystem::is_regular_file(config)) return "";
  return Config::load_file(config).get_string("run.probe_scale", "samples");
}

// The scale all of a group's seeds logged with: a mean over seeds scaled two ways would mix two
// measures, so that is refused, naming a run of each.
std::string group_probe_scale(const CurveGroup& group) {
  std::string scale, first_source;
  for (const SeedCurve& seed : group.seeds) {
    const std::string seed_scale = logged_probe_scale(seed.source);
    if (seed_scale.empty()) continue;
    if (scale.empty()) {
      scale = seed_scale;
      first_source = seed.source;
    } else if (seed_scale != scale) {
      usage_error("the runs of {} {} logged their probes with different scales: {} with run.probe_scale = {}, {} "
                  "with {}; report them apart",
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

std::string probe_report_table(const std::vector<CurveGroup>& runs, const std::vector<std::int64_t>& steps,
                               bool markdown) {
  // Which error kinds any run measured: pixel columns only when some pixel run rendered.
  std::vector<std::vector<ProbeRows>> probes(runs.size());
  bool any_pixels = false;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    for (const SeedCurve& seed : runs[g].seeds) {
      probes[g].push_back(read_probe_rows(seed.source));
      for (const auto& [step, values] : probes[g].back()) {
        for (const auto& [name, value] : values) {
          if (name.find("pixel_error") != std::string::npos && !std::isnan(value)) any_pixels = true;
        }
      }
    }
  }
  std::vector<std::string> kinds = {"state_error"};
  if (any_pixels) kinds.push_back("pixel_error");
  std::vector<std::string> scales(runs.size());
  std::vector<std::string> distinct_scales;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    scales[g] = group_probe_scale(runs[g]);
    const bool seen = std::find(distinct_scales.begin(), distinct_scales.end(), scales[g]) != distinct_scales.end();
    if (!scales[g].empty() && !seen) distinct_scales.push_back(scales[g]);
  }
  // A scale column only when the groups shown differ in it; the note under the table says which.
  const bool scale_column = distinct_scales.size() > 1;

  std::vector<std::string> header = {"task", "method", "env step"};
  if (scale_column) header.push_back("scale");
  for (const std::string& kind : kinds) {
    for (const std::string& candidate : probe_candidate_names()) {
      header.push_back(kinds.size() > 1 ? fmt::format("{} ({})", candidate, kind == "state_error" ? "state" : "pixel")
                                        : candidate);
    }
  }
  std::vector<ColumnAlign> align(scale_column ? 4 : 3, ColumnAlign::Left);
  align.resize(header.size(), ColumnAlign::Right);

  std::vector<std::vector<std::string>> rows;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    std::vector<CurveGroup> columns;  // in header order
    for (const std::string& kind : kinds) {
      for (const std::string& candidate : probe_candidate_names()) {
        columns.push_back(candidate_curve(runs[g], probes[g], candidate, kind));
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
  const std::string scale_note =
      scale_column ? "each coordinate scaled by the spread of the recorded end states over the probed samples "
                     "(samples) or over every D2 transition drawn from (d2), as the scale column says (run.probe_scale)"
      : distinct_scales.size() == 1 && distinct_scales.front() == "d2"
          ? "each coordinate scaled by the spread of the recorded end states over every D2 transition drawn from "
            "(run.probe_scale = d2)"
          : "each coordinate scaled by the spread of the recorded end states over the probed samples "
            "(run.probe_scale = samples)";
  return format_table(header, rows, align, markdown ? TableStyle::Markdown : TableStyle::Plain) +
         "\nPseudo-action probe (docs/probe.md): normalised state error reached by replaying skipped-frame "
         "transitions with each candidate action, " + scale_note + "; mean ± population std over seeds (seeds "
         "counted), each seed's last probe at or before the step. recorded is the zero-error check; - where not "
         "measured (idm: agents without an IDM).\n";
}

std::vector<CurveGroup> probe_curves(const std::vector<CurveGroup>& runs, const std::string& kind) {
  std::vector<CurveGroup> curves;
  for (const CurveGroup& group : runs) {
    if (group.reference) continue;
    group_probe_scale(group);  // refuses a group whose seeds logged with different scales
    std::vector<ProbeRows> seeds;
    for (const SeedCurve& seed : group.seeds) seeds.push_back(read_probe_rows(seed.source));
    for (const std::string& candidate : probe_candidate_names()) {
      if (candidate == "recorded") continue;
      CurveGroup curve = candidate_curve(group, seeds, candidate, kind);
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
