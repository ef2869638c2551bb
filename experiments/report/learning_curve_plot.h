#pragma once
// Learning-curve figures drawn with gnuplot: one panel per task in a grid, one line per method
// with a ±1 std band over seeds (none for a single seed), peers' curves dashed with a lighter band,
// one shared legend under the panels that gives each curve's number of seeds ("sac_idm (n=3)").
// A method keeps its colour in every panel.
//
// The layout is worked out in "units" (a 1 pt font is 4/3 units high, as in gnuplot's cairo
// terminals) from an upper bound on the width of every text (experiments/report/text_width.h):
// the figure title, panel titles and axis labels are wrapped onto more lines where they would not
// fit, and the canvas widens for a legend entry wider than the panels, so no text is clipped.
// FILE.png is drawn at 2 pixels a unit (pngcairo), FILE.svg at 1 (svg), FILE.pdf at 1 pt (pdfcairo).
//
// The data files and the script are written to a temporary folder (or kept next to the figure as
// FILE.gp and FILE.data/, re-drawable with `gnuplot FILE.gp` from the figure's folder); gnuplot
// renders to a temporary name that is renamed over FILE, so a reader never sees half a figure.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

// One point of a drawn line: its centre and the band around it (low and high NaN where it has none,
// which leaves the band unshaded there).
struct CurvePoint {
  std::int64_t env_step = 0;
  double centre = 0.0, low = 0.0, high = 0.0;
  int count = 0;  // the seeds behind it, for the data file
};

// A group's line up to `x_max` (inclusive). An empty one draws the mean and ±1 std over the group's
// seeds (mean_curve); plot --iqm draws each label's IQM across tasks (experiments/report/iqm_curves.h).
using CurveSummary = std::function<std::vector<CurvePoint>(const CurveGroup& group, std::int64_t x_max)>;

struct LearningCurvePlotOptions {
  std::filesystem::path out;      // FILE.png, FILE.svg or FILE.pdf; its folder is created
  std::string title;              // over the whole figure; empty for none
  std::int64_t max_env_steps = 0;  // x axis end; 0: each panel ends at its runs' last evaluation
  bool keep_script = false;       // keep FILE.gp and FILE.data/ beside the figure
  std::string y_label = "episode return";  // what the curves are (plot --probe draws errors)
  bool log_y = false;             // a logarithmic y axis (errors spanning decades); values must be > 0
  CurveSummary summary;           // what a line and its band are; empty: mean ± 1 std over seeds
  std::string band_note = "±1 std over seeds";  // what the shading is, under the legend
  int panel_width = 460;          // units per panel
  int panel_height = 340;
};

// What a figure shows, for the command's message.
struct LearningCurvePlotSummary {
  int panels = 0;
  int curves = 0;            // lines of our runs drawn over all panels
  int reference_curves = 0;  // peers' lines drawn
  int seeds = 0;             // seed curves behind our lines
};

// The figure's output formats, by the file name's extension.
const std::vector<std::string>& plot_extensions();

// Panels are the tasks of `runs`, in task_order. References for other tasks are ignored (with a
// warning when a reference file contributes to no panel at all). Throws UsageError when there is
// nothing to draw, the output name ends in none of plot_extensions(), or gnuplot is missing;
// std::runtime_error when gnuplot fails.
LearningCurvePlotSummary plot_learning_curves(const std::vector<CurveGroup>& runs,
                                              const std::vector<CurveGroup>& references,
                                              const LearningCurvePlotOptions& options);

}  // namespace skipframe
