#include "experiments/report/learning_curve_plot.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/output_directory.h"
#include "core/util/run_program.h"
#include "experiments/report/text_width.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

// Tableau 10 without its grey (kept for peers): distinct, print-safe, colour-blind tolerable.
const std::vector<std::string>& method_palette() {
  static const std::vector<std::string> colours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                   "#8c564b", "#e377c2", "#17becf", "#bcbd22"};
  return colours;
}
// Peers are drawn dashed in neutral tones so that our methods stand out.
const std::vector<std::string>& reference_palette() {
  static const std::vector<std::string> colours = {"#222222", "#7f7f7f", "#a05d2c", "#5a7d9a"};
  return colours;
}

// A gnuplot single-quoted string: only the quote itself needs escaping (by doubling it).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n' || c == '\r' || c == '\t') out += ' ';
    else out += c;
  }
  return out + "'";
}

// A temporary folder that is removed with everything in it when it goes out of scope.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "skipframe_plot_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) usage_error("cannot create a temporary folder in {}", fs::temp_directory_path().string());
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct Series {
  const CurveGroup* group = nullptr;
  std::string colour;
  std::string file_name;  // inside the data folder
  std::size_t points = 0;
  bool band = false;  // a ±1 std band needs two seeds or more; a summary's, a point with low < high
};

struct Panel {
  std::string task;
  std::int64_t x_max = 0;
  std::vector<Series> runs;
  std::vector<Series> references;
};

// Colours by label over the whole figure, in the legend's order, so a method matches across panels.
std::map<std::string, std::string> assign_colours(const std::vector<const CurveGroup*>& groups,
                                                  const std::vector<std::string>& palette) {
  std::map<std::string, std::string> colours;
  for (const CurveGroup* group : groups) {
    if (colours.count(group->label) == 0) {
      colours[group->label] = palette[colours.size() % palette.size()];
    }
  }
  return colours;
}

// Legend order: the methods' paper order (group_runs already sorts by it within each task).
std::vector<const CurveGroup*> in_legend_order(const std::vector<const CurveGroup*>& groups) {
  std::vector<const CurveGroup*> ordered = groups;
  std::stable_sort(ordered.begin(), ordered.end(), [](const CurveGroup* a, const CurveGroup* b) {
    if (method_order(a->method) != method_order(b->method)) return method_order(a->method) < method_order(b->method);
    return a->method < b->method;
  });
  return ordered;
}

// mean ± 1 std over the group's seeds, the band where it has two seeds or more.
std::vector<CurvePoint> mean_and_std(const CurveGroup& group, std::int64_t x_max) {
  std::vector<CurvePoint> points;
  for (const CurveStatistic& point : mean_curve(group, x_max)) {
    const SeedStatistic& s = point.statistic;
    points.push_back(CurvePoint{point.env_step, s.mean, s.mean - s.std, s.mean + s.std, s.count});
  }
  return points;
}

std::string series_data(const CurveGroup& group, const std::vector<CurvePoint>& curve, bool log_y,
                        const std::string& band_note) {
  std::string text = fmt::format("# {} / {}: env step / 1000, centre, band low, band high ({}), seeds counted\n",
                                 group.task, group.label, band_note);
  for (const CurvePoint& point : curve) {
    // The band's low edge stops at a floor. On a log axis a band reaching 0 or below would vanish: the
    // floor is a tenth of the centre. The linear axis starts at 0, and gnuplot leaves a point whose low
    // edge lies below it out of the autoscale, top edge included, which would cut the band off at the
    // centres: the floor is 0.
    const double band_floor = log_y ? 0.1 * point.centre : 0.0;
    text += fmt::format("{} {} {} {} {}\n", static_cast<double>(point.env_step) / 1000.0, point.centre,
                        std::max(point.low, band_floor), point.high, point.count);
  }
  return text;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) usage_error("cannot write {}", path.string());
}

std::string read_gnuplot_error(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") != std::string::npos) last = line;
  }
  return last.empty() ? "no message" : last;
}

// ---- layout: units, fonts and the texts placed in screen coordinates ----

// gnuplot's cairo terminals (and its svg terminal at fontscale 4/3) set a 1 pt font 4/3 units high.
constexpr double kUnitsPerPoint = 4.0 / 3.0;
constexpr double kTickPoints = 11, kAxisLabelPoints = 11, kLegendPoints = 11;
constexpr double kPanelTitlePoints = 13, kTitlePoints = 15, kNotePoints = 9;
constexpr double kPadding = 8;  // units between a text and the edge of its panel or canvas
constexpr double kLegendSample = 34, kLegendGap = 8, kLegendColumnGap = 24, kLegendRow = 22;

double em_of(double points) { return points * kUnitsPerPoint; }
double line_of(double points) { return 1.25 * em_of(points); }
double width_of(const std::string& text, double points) { return text_width_in_ems(text) * em_of(points); }

enum class FigureFormat { png, svg, pdf };

FigureFormat format_of(const fs::path& out) {
  std::string extension = out.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".png") return FigureFormat::png;
  if (extension == ".svg") return FigureFormat::svg;
  if (extension == ".pdf") return FigureFormat::pdf;
  usage_error("--out {}: expected a file name ending in {}", out.string(), fmt::join(plot_extensions(), ", "));
}

// The terminal at `width` x `height` units: a PNG at 2 pixels a unit, an SVG at 1, a PDF at 1 pt.
// Line widths are given for 1 unit; pdfcairo's line width 1 is 0.5 pt.
std::string terminal_line(FigureFormat format, int width, int height) {
  const std::string text = "noenhanced font 'DejaVu Sans,11'";
  switch (format) {
    case FigureFormat::png:
      return fmt::format("set terminal pngcairo size {},{} {} fontscale 2 linewidth 2.4 pointscale 2\n", 2 * width,
                         2 * height, text);
    case FigureFormat::svg:
      return fmt::format("set terminal svg size {},{} fixed {} fontscale {:.6f} linewidth 1.2 background rgb 'white'\n",
                         width, height, text, kUnitsPerPoint);
    case FigureFormat::pdf:
      return fmt::format(
          "set terminal pdfcairo size {:.4f}in,{:.4f}in {} fontscale 1 linewidth 2.4 background rgb 'white'\n",
          width / 72.0, height / 72.0, text);
  }
  return "";
}

// A line of text at a point given in units from the canvas's left and top edges.
struct PlacedText {
  std::string text;
  double x = 0, y = 0;
  const char* align = "center";  // left | center | right, along the text
  double points = kAxisLabelPoints;
  bool vertical = false;  // read bottom to top
  std::string colour = "#222222";
};

// A legend entry: its sample line (and band) and its text.
struct LegendEntry {
  std::string label;  // the curves' label, the key of their colour
  std::string text;   // label and seed counts
  std::string colour;
  bool reference = false;
  bool band = false;
};

// "(n=3)", or "(n=1–3)" where one label's curves have different numbers of seeds across panels.
std::string seed_count_text(const std::set<std::size_t>& counts) {
  if (counts.size() == 1) return fmt::format("(n={})", *counts.begin());
  return fmt::format("(n={}–{})", *counts.begin(), *counts.rbegin());
}

// gnuplot draws the greater of these over a y axis's tick labels: 5 characters on a linear axis
// ("-1000", "0.025" with format %g), 6 on a logarithmic one ("0.0001").
double y_tick_label_width(bool log_y) { return (log_y ? 6 : 5) * 0.64 * em_of(kTickPoints); }


}  // namespace


const std::vector<std::string>& plot_extensions() {
  static const std::vector<std::string> extensions = {".png", ".svg", ".pdf"};
  return extensions;
}

LearningCurvePlotSummary plot_learning_curves(const std::vector<CurveGroup>& runs,
                                              const std::vector<CurveGroup>& references,
                                              const LearningCurvePlotOptions& options) {
  const FigureFormat format = format_of(options.out);
  if (options.max_env_steps < 0) usage_error("--max-env-steps {} must be positive", options.max_env_steps);
  if (runs.empty()) usage_error("nothing to plot: no runs were given");
  check_writable_output(options.out, "--out", MissingFolder::create);  // figures/ is made for you

  // ---- panels: the runs' tasks, in the suite's order ----
  std::vector<Panel> panels;
  for (const CurveGroup& group : runs) {
    const bool known = std::any_of(panels.begin(), panels.end(), [&](const Panel& p) { return p.task == group.task; });
    if (!known) {
      Panel panel;
      panel.task = group.task;
      panels.push_back(panel);
    }
  }
  std::stable_sort(panels.begin(), panels.end(), [](const Panel& a, const Panel& b) {
    return task_order(a.task) != task_order(b.task) ? task_order(a.task) < task_order(b.task) : a.task < b.task;
  });

  std::vector<const CurveGroup*> run_groups, reference_groups;
  for (const CurveGroup& group : runs) run_groups.push_back(&group);
  std::set<std::string> used_sources, all_sources;
  for (const CurveGroup& group : references) {
    for (const SeedCurve& seed : group.seeds) all_sources.insert(seed.source);
    const bool has_panel =
        std::any_of(panels.begin(), panels.end(), [&](const Panel& panel) { return panel.task == group.task; });
    if (!has_panel) continue;
    reference_groups.push_back(&group);
    for (const SeedCurve& seed : group.seeds) used_sources.insert(seed.source);
  }
  std::vector<std::string> task_names;
  for (const Panel& panel : panels) task_names.push_back(panel.task);
  for (const std::string& source : all_sources) {
    if (used_sources.count(source) == 0) {
      spdlog::warn("reference {} has no curve for the plotted tasks ({})", source, fmt::join(task_names, ", "));
    }
  }
  const std::vector<const CurveGroup*> legend_runs = in_legend_order(run_groups);
  const std::vector<const CurveGroup*> legend_references = in_legend_order(reference_groups);
  const auto run_colours = assign_colours(legend_runs, method_palette());
  const auto reference_colours = assign_colours(legend_references, reference_palette());

  // ---- data files ----
  std::unique_ptr<TemporaryFolder> temporary;
  fs::path data_dir;
  const fs::path out = options.out;
  std::error_code folder_error;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), folder_error);
  if (folder_error) usage_error("--out {}: cannot create its folder: {}", out.string(), folder_error.message());
  fs::path kept_script = out;
  kept_script.replace_extension(".gp");
  fs::path kept_data = out;
  kept_data.replace_extension(".data");
  if (options.keep_script) {
    data_dir = kept_data;
    fs::create_directories(data_dir, folder_error);
    if (folder_error) usage_error("--keep-script: cannot create {}: {}", data_dir.string(), folder_error.message());
    for (const auto& entry : fs::directory_iterator(data_dir)) {
      if (entry.path().extension() == ".dat") fs::remove(entry.path());  // a previous drawing's series
    }
  } else {
    temporary = std::make_unique<TemporaryFolder>();
    data_dir = temporary->path();
  }

  int series_number = 0;
  const auto add_series = [&](const CurveGroup& group, std::int64_t x_max, const std::string& colour,
                              std::vector<Series>* into) {
    Series series;
    series.group = &group;
    series.colour = colour;
    series.file_name = fmt::format("series_{:02d}.dat", ++series_number);
    const std::vector<CurvePoint> curve = options.summary ? options.summary(group, x_max) : mean_and_std(group, x_max);
    series.points = curve.size();
    series.band = options.summary ? std::any_of(curve.begin(), curve.end(),
                                                [](const CurvePoint& point) { return point.high > point.low; })
                                  : group.seeds.size() >= 2;
    write_text(data_dir / series.file_name, series_data(group, curve, options.log_y, options.band_note));
    if (series.points > 0) into->push_back(series);
  };
  for (Panel& panel : panels) {
    std::int64_t last = 0;
    for (const CurveGroup* group : run_groups) {
      if (group->task == panel.task) last = std::max(last, last_env_step(*group));
    }
    panel.x_max = options.max_env_steps > 0 ? options.max_env_steps : std::max<std::int64_t>(last, 1000);
    for (const CurveGroup* group : run_groups) {
      if (group->task == panel.task) add_series(*group, panel.x_max, run_colours.at(group->label), &panel.runs);
    }
    for (const CurveGroup* group : legend_references) {
      if (group->task == panel.task) {
        add_series(*group, panel.x_max, reference_colours.at(group->label), &panel.references);
      }
    }
  }

  LearningCurvePlotSummary summary;
  summary.panels = static_cast<int>(panels.size());
  bool any_band = false;
  // The legend: one entry per label drawn, ours in the paper's order, then the peers'.
  std::vector<LegendEntry> legend;
  std::map<std::pair<bool, std::string>, std::set<std::size_t>> seed_counts;  // by (reference, label)
  std::set<std::pair<bool, std::string>> banded;  // the labels shaded in some panel
  for (const Panel& panel : panels) {
    for (const auto* drawn : {&panel.runs, &panel.references}) {
      for (const Series& s : *drawn) {
        seed_counts[{drawn == &panel.references, s.group->label}].insert(s.group->seeds.size());
        if (s.band) banded.insert({drawn == &panel.references, s.group->label});
        any_band = any_band || s.band;
      }
    }
    summary.curves += static_cast<int>(panel.runs.size());
    summary.reference_curves += static_cast<int>(panel.references.size());
    for (const Series& s : panel.runs) summary.seeds += static_cast<int>(s.group->seeds.size());
  }
  const auto add_entries = [&](const std::vector<const CurveGroup*>& groups, bool reference) {
    for (const CurveGroup* group : groups) {
      const bool listed = std::any_of(legend.begin(), legend.end(), [&](const LegendEntry& e) {
        return e.label == group->label && e.reference == reference;
      });
      const auto counted = seed_counts.find({reference, group->label});
      if (listed || counted == seed_counts.end()) continue;  // drawn in no panel
      const std::set<std::size_t>& counts = counted->second;
      LegendEntry entry;
      entry.label = group->label;
      entry.text = group->label + " " + seed_count_text(counts);
      entry.colour = reference ? reference_colours.at(group->label) : run_colours.at(group->label);
      entry.reference = reference;
      entry.band = banded.count({reference, group->label}) != 0;
      legend.push_back(entry);
    }
  };
  add_entries(legend_runs, false);
  add_entries(legend_references, true);

  // ---- layout, in units ----
  const int count = static_cast<int>(panels.size());
  const int columns = count <= 3 ? count : count == 4 ? 2 : std::min(4, (count + 1) / 2);
  const int rows = (count + columns - 1) / columns;
  const double panel_width = options.panel_width, panel_height = options.panel_height;
  const std::string x_label = "env steps (×1000)";
  // Inside a panel: margins around the graph. The titles' lines and the y label's lines depend on
  // the graph's size and the other way round; the counts only grow, so a few passes settle them.
  double top = 0, bottom = 0, left = 0, right = 24, graph_width = 0, graph_height = 0;
  std::vector<std::string> y_label_lines;
  std::vector<std::vector<std::string>> panel_title_lines(panels.size());
  std::size_t title_lines = 1;
  for (int pass = 0; pass < 8; ++pass) {
    top = kPadding + static_cast<double>(title_lines) * line_of(kPanelTitlePoints) + 6;
    bottom = 8 + line_of(kTickPoints) + 4 + line_of(kAxisLabelPoints) + 6;
    graph_height = panel_height - top - bottom;
    y_label_lines = wrap_to_width(options.y_label, em_of(kAxisLabelPoints), graph_height - 2 * kPadding);
    left = kPadding + static_cast<double>(y_label_lines.size()) * line_of(kAxisLabelPoints) + 6 +
           y_tick_label_width(options.log_y) + 10;
    graph_width = panel_width - left - right;
    // A title centred over the graph reaches no further than the panel's right edge.
    const double title_room = graph_width + 2 * right - 2 * kPadding;
    std::size_t needed = 1;
    for (std::size_t p = 0; p < panels.size(); ++p) {
      panel_title_lines[p] = wrap_to_width(panels[p].task, em_of(kPanelTitlePoints), title_room);
      needed = std::max(needed, panel_title_lines[p].size());
    }
    if (needed == title_lines) break;
    title_lines = needed;
  }
  const std::vector<std::string> x_label_lines = wrap_to_width(x_label, em_of(kAxisLabelPoints), graph_width);

  // The canvas is the panels side by side, wider when a legend entry alone needs more room.
  double widest_entry = 0;
  for (const LegendEntry& entry : legend) {
    widest_entry = std::max(widest_entry, kLegendSample + kLegendGap + width_of(entry.text, kLegendPoints));
  }
  const int width = static_cast<int>(std::ceil(std::max(columns * panel_width, widest_entry + 2 * kPadding)));
  const double panels_left = (width - columns * panel_width) / 2;
  const double column_width = widest_entry + kLegendColumnGap;
  const int per_row = std::max(
      1, std::min(static_cast<int>(legend.size()),
                  static_cast<int>(std::floor((width - 2 * kPadding + kLegendColumnGap) / column_width))));
  const int legend_rows = (static_cast<int>(legend.size()) + per_row - 1) / per_row;
  std::vector<std::string> notes;
  if (any_band) notes.push_back("shaded: " + options.band_note);
  if (summary.reference_curves > 0) notes.push_back("dashed: published curves");
  const std::vector<std::string> note_lines =
      wrap_to_width(fmt::format("{}", fmt::join(notes, "; ")), em_of(kNotePoints), width - 2 * kPadding);
  const double note_height = static_cast<double>(note_lines.size()) * line_of(kNotePoints);
  const double legend_height = kPadding + legend_rows * kLegendRow + 4 + note_height + kPadding;
  const std::vector<std::string> figure_title_lines =
      wrap_to_width(options.title, em_of(kTitlePoints), width - 2 * kPadding);
  const double title_height =
      figure_title_lines.empty() ? 0 : 10 + static_cast<double>(figure_title_lines.size()) * line_of(kTitlePoints) + 2;
  const int height = static_cast<int>(std::ceil(title_height + rows * panel_height + legend_height));
  const auto screen_x = [&](double x) { return x / width; };
  const auto screen_y = [&](double y_from_top) { return 1.0 - y_from_top / height; };

  // Every text, placed by the layout rather than by gnuplot, so that none runs off the canvas.
  std::vector<PlacedText> texts;
  for (std::size_t i = 0; i < figure_title_lines.size(); ++i) {
    PlacedText line{figure_title_lines[i], width / 2.0, 10 + (static_cast<double>(i) + 0.5) * line_of(kTitlePoints)};
    line.points = kTitlePoints;
    line.colour = "#000000";
    texts.push_back(line);
  }

  // ---- the script ----
  const std::string script_name = kept_script.filename().string();
  std::string script;
  script += fmt::format("# Learning curves drawn by `skipframe plot`. Re-draw from this folder with: gnuplot {}\n",
                        script_name);
  script += fmt::format("# canvas {} x {} units; text widths are bounded by experiments/report/text_width.h\n", width,
                        height);
  script += fmt::format("if (!exists('datadir')) datadir = {}\n", quoted(kept_data.filename().string()));
  script += fmt::format("if (!exists('outfile')) outfile = {}\n", quoted(out.filename().string()));
  script += "set encoding utf8\n";
  // noenhanced: task names have underscores, which enhanced text would turn into subscripts.
  script += terminal_line(format, width, height);
  script += "set output outfile\n";
  script += "set multiplot\n";
  script += "set border 3 lc rgb '#444444'\nset tics nomirror out scale 0.6\nset format y '%g'\n";
  script += "set grid xtics ytics lc rgb '#e4e4e4' lw 1 dt solid\nunset key\nunset title\nunset xlabel\nunset ylabel\n";
  script += "set style fill transparent solid 0.2 noborder\n";
  for (int index = 0; index < count; ++index) {
    const Panel& panel = panels[static_cast<std::size_t>(index)];
    const int row = index / columns, column = index % columns;
    // A panel's x label shows when no panel sits below it; its y label in the first column.
    const bool bottom_row = index + columns >= count;
    const double panel_x = panels_left + column * panel_width, panel_y = title_height + row * panel_height;
    const double graph_left = panel_x + left, graph_top = panel_y + top;
    script += fmt::format("\n# ---- {} ----\n", panel.task);
    script += fmt::format("set lmargin at screen {:.6f}\nset rmargin at screen {:.6f}\n", screen_x(graph_left),
                          screen_x(graph_left + graph_width));
    script += fmt::format("set tmargin at screen {:.6f}\nset bmargin at screen {:.6f}\n", screen_y(graph_top),
                          screen_y(graph_top + graph_height));
    script += fmt::format("set xrange [0:{}]\n", static_cast<double>(panel.x_max) / 1000.0);
    // Returns (and probe errors) are non-negative; the top follows the data (not the next tic) plus headroom.
    script += options.log_y ? "set logscale y\nset yrange [*:*]\nset offsets 0, 0, 0, 0\n"
                            : "set yrange [0:*]\nset autoscale yfixmax\nset offsets 0, 0, graph 0.06, 0\n";
    const auto& title_lines_here = panel_title_lines[static_cast<std::size_t>(index)];
    const double title_block = static_cast<double>(title_lines_here.size()) * line_of(kPanelTitlePoints);
    for (std::size_t i = 0; i < title_lines_here.size(); ++i) {
      // A title's last line sits just above the graph, however many lines it has.
      PlacedText line{title_lines_here[i], graph_left + graph_width / 2,
                      graph_top - 6 - title_block + (static_cast<double>(i) + 0.5) * line_of(kPanelTitlePoints)};
      line.points = kPanelTitlePoints;
      line.colour = "#000000";
      texts.push_back(line);
    }
    if (bottom_row) {
      for (std::size_t i = 0; i < x_label_lines.size(); ++i) {
        const double lines_below = static_cast<double>(x_label_lines.size() - i) - 0.5;
        texts.push_back(PlacedText{x_label_lines[i], graph_left + graph_width / 2,
                                   panel_y + panel_height - 6 - lines_below * line_of(kAxisLabelPoints)});
      }
    }
    if (column == 0) {
      for (std::size_t i = 0; i < y_label_lines.size(); ++i) {
        const double x = panel_x + kPadding + (static_cast<double>(i) + 0.5) * line_of(kAxisLabelPoints);
        PlacedText line{y_label_lines[i], x, graph_top + graph_height / 2};
        line.vertical = true;
        texts.push_back(line);
      }
    }
    std::vector<std::string> elements;
    const auto band = [&](const Series& s, double opacity) {
      if (!s.band) return;  // one seed has no spread to shade
      elements.push_back(fmt::format(
          "datadir.'/{}' using 1:3:4 with filledcurves fc rgb '{}' fs transparent solid {} noborder notitle",
          s.file_name, s.colour, opacity));
    };
    const auto line = [&](const Series& s, const char* style) {
      // A curve of one or two evaluations is hard to see as a line alone.
      const char* with = s.points < 3 ? "linespoints pt 7 ps 0.6" : "lines";
      elements.push_back(fmt::format("datadir.'/{}' using 1:2 with {} lc rgb '{}' {} notitle", s.file_name, with,
                                     s.colour, style));
    };
    // Bands under lines, peers under ours.
    for (const Series& s : panel.references) band(s, 0.10);
    for (const Series& s : panel.runs) band(s, 0.20);
    for (const Series& s : panel.references) line(s, "lw 1.8 dt (7,4)");
    for (const Series& s : panel.runs) line(s, "lw 2.2");
    script += "plot " + fmt::format("{}", fmt::join(elements, ", \\\n     ")) + "\n";
  }

  // ---- the shared legend, under the panels: drawn sample lines and texts ----
  const double legend_top = title_height + rows * panel_height + kPadding;
  const double legend_block = per_row * column_width - kLegendColumnGap;
  std::string legend_objects;
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const LegendEntry& entry = legend[i];
    const int row = static_cast<int>(i) / per_row, column = static_cast<int>(i) % per_row;
    const double x = (width - legend_block) / 2 + column * column_width;
    const double y = legend_top + (row + 0.5) * kLegendRow;
    if (entry.band) {
      legend_objects += fmt::format(
          "set object {} rect from screen {:.6f}, screen {:.6f} to screen {:.6f}, screen {:.6f} fc rgb '{}' "
          "fs transparent solid {} noborder\n",
          i + 1, screen_x(x), screen_y(y + 6), screen_x(x + kLegendSample), screen_y(y - 6), entry.colour,
          entry.reference ? 0.10 : 0.20);
    }
    legend_objects += fmt::format(
        "set arrow {} from screen {:.6f}, screen {:.6f} to screen {:.6f}, screen {:.6f} nohead lc rgb '{}' {}\n", i + 1,
        screen_x(x), screen_y(y), screen_x(x + kLegendSample), screen_y(y), entry.colour,
        entry.reference ? "lw 1.8 dt (7,4)" : "lw 2.2 dt solid");
    PlacedText text{entry.text, x + kLegendSample + kLegendGap, y};
    text.align = "left";
    text.points = kLegendPoints;
    texts.push_back(text);
  }
  for (std::size_t i = 0; i < note_lines.size(); ++i) {
    PlacedText line{note_lines[i], width - kPadding,
                    legend_top + legend_rows * kLegendRow + 4 + (static_cast<double>(i) + 0.5) * line_of(kNotePoints)};
    line.align = "right";
    line.points = kNotePoints;
    line.colour = "#666666";
    texts.push_back(line);
  }

  script += "\n# ---- titles, axis labels and legend over the whole canvas ----\n";
  script += "set lmargin at screen 0\nset rmargin at screen 1\nset tmargin at screen 1\nset bmargin at screen 0\n";
  script += "unset border\nunset tics\nunset grid\nunset logscale y\nset offsets 0, 0, 0, 0\n";
  script += "set xrange [0:1]\nset yrange [0:1]\n";
  script += legend_objects;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const PlacedText& text = texts[i];
    script += fmt::format("set label {} {} at screen {:.6f}, screen {:.6f} {}{} font 'DejaVu Sans,{}' tc rgb '{}'\n",
                          i + 1, quoted(text.text), screen_x(text.x), screen_y(text.y), text.align,
                          text.vertical ? " rotate by 90" : "", text.points, text.colour);
  }
  // A constant outside the y range gives the canvas its axes and draws nothing.
  script += "plot -1 notitle\n";
  script += "unset multiplot\nset output\n";

  const fs::path script_path = options.keep_script ? kept_script : data_dir / script_name;
  write_file_atomically(script_path, script);

  // ---- render to a temporary name, then rename: readers never see a half-written figure ----
  const fs::path partial = out.string() + fmt::format(".partial.{}{}", ::getpid(), out.extension().string());
  const fs::path log = (temporary ? temporary->path() : fs::temp_directory_path()) /
                       fmt::format("skipframe_gnuplot_{}.log", ::getpid());
  const std::string settings = fmt::format("datadir = {}; outfile = {}", quoted(fs::absolute(data_dir).string()),
                                           quoted(fs::absolute(partial).string()));
  const ProgramOutcome outcome = run_program({"gnuplot", "-e", settings, script_path.string()}, log);
  const std::string message = outcome.started ? read_gnuplot_error(log) : std::string();
  std::error_code ignored;
  if (!temporary) fs::remove(log, ignored);
  if (!outcome.started) {
    fs::remove(partial, ignored);
    usage_error("cannot run gnuplot ({}): `skipframe plot` draws with it; install the Debian package gnuplot-nox",
                outcome.start_error);
  }
  if (outcome.exit_status != 0 || !fs::exists(partial) || fs::file_size(partial, ignored) == 0) {
    fs::remove(partial, ignored);
    throw std::runtime_error(fmt::format("gnuplot failed ({}): {} (run with --keep-script to inspect {})",
                                         outcome.signal != 0 ? fmt::format("signal {}", outcome.signal)
                                                             : fmt::format("exit status {}", outcome.exit_status),
                                         message, script_name));
  }
  // Flush the figure before the rename makes it visible under the final name.
  const int fd = ::open(partial.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  std::error_code rename_error;
  fs::rename(partial, out, rename_error);
  if (rename_error) {
    fs::remove(partial, ignored);
    usage_error("cannot write {}: {}", out.string(), rename_error.message());
  }
  return summary;
}

}  // namespace skipframe
