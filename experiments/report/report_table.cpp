#include "experiments/report/report_table.h"

#include <fmt/format.h>

#include "core/util/env_step_text.h"
#include "core/util/text_table.h"

namespace skipframe {
namespace {

// "mean ± std (n)"; "(n/N)" when only n of the group's N seeds have reached the step.
std::string format_cell(const SeedStatistic& statistic) {
  if (statistic.count == 0) return "-";
  const std::string seeds = statistic.count == statistic.total ? fmt::format("{}", statistic.count)
                                                               : fmt::format("{}/{}", statistic.count, statistic.total);
  return fmt::format("{:.1f} ± {:.1f} ({})", statistic.mean, statistic.std, seeds);
}

std::vector<std::string> row_of(const CurveGroup& group, const std::vector<std::int64_t>& steps) {
  std::vector<std::string> row = {group.task, group.reference ? group.label + " (reference)" : group.label, group.obs};
  for (std::int64_t step : steps) row.push_back(format_cell(statistic_at(group, step)));
  row.push_back(format_cell(final_statistic(group)));
  return row;
}

}  // namespace

std::string report_table(const std::vector<CurveGroup>& runs, const std::vector<CurveGroup>& references,
                         const std::vector<std::int64_t>& steps, bool markdown) {
  std::vector<std::string> header = {"task", "method", "obs"};
  for (std::int64_t step : steps) header.push_back(format_env_step(step));
  header.push_back("final");
  std::vector<ColumnAlign> align(3, ColumnAlign::Left);
  align.resize(header.size(), ColumnAlign::Right);

  // Our runs task by task, each task's peers right under them; peers on tasks we did not run are left out.
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    rows.push_back(row_of(runs[i], steps));
    const bool last_of_task = i + 1 == runs.size() || runs[i + 1].task != runs[i].task;
    if (!last_of_task) continue;
    for (const CurveGroup& reference : references) {
      if (reference.task == runs[i].task) rows.push_back(row_of(reference, steps));
    }
  }
  return format_table(header, rows, align, markdown ? TableStyle::Markdown : TableStyle::Plain) +
         "\nEpisode return, mean ± population std over seeds (seeds counted; n/N when only n of N have reached the "
         "step): each seed's last evaluation at or before the step. final: each run's last evaluation.\n";
}

}  // namespace skipframe
