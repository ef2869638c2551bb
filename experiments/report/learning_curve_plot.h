#pragma once
// Learning-curve figures drawn with gnuplot (pngcairo): one panel per task in a grid, one line per
// method with a ±1 std band over seeds, peers' curves dashed with a lighter band, one shared
// legend under the panels. A method keeps its colour in every panel.
//
// The data files and the script are written to a temporary folder (or kept next to the PNG as
// FILE.gp and FILE.data/, re-drawable with `gnuplot FILE.gp` from the PNG's folder); gnuplot
// renders to a temporary name that is renamed over FILE.png, so a reader never sees half a PNG.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

struct LearningCurvePlotOptions {
  std::filesystem::path out;      // FILE.png; its folder is created
  std::string title;              // over the whole figure; empty for none
  std::int64_t max_env_steps = 0;  // x axis end; 0: each panel ends at its runs' last evaluation
  bool keep_script = false;       // keep FILE.gp and FILE.data/ beside the PNG
  std::string y_label = "episode return";  // what the curves are (plot --probe draws errors)
  bool log_y = false;             // a logarithmic y axis (errors spanning decades); values must be > 0
  int panel_width = 460;          // pixels per panel
  int panel_height = 340;
};

// Panels are the tasks of `runs`, in task_order. References for other tasks are ignored (with a
// warning when a reference file contributes to no panel at all). Throws UsageError when there is
// nothing to draw, the output name is not a .png, or gnuplot is missing; std::runtime_error when
// gnuplot fails.
void plot_learning_curves(const std::vector<CurveGroup>& runs, const std::vector<CurveGroup>& references,
                          const LearningCurvePlotOptions& options);

}  // namespace skipframe
