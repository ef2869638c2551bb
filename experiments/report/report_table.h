#pragma once
// The results table of `skipframe report` (and the demo's report.md): eval return at given env
// steps, mean ± std over seeds, one row per task and method, each task's peers under it.
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

std::string report_table(const std::vector<CurveGroup>& runs, const std::vector<CurveGroup>& references,
                         const std::vector<std::int64_t>& steps, bool markdown);

}  // namespace skipframe
