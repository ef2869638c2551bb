#include "experiments/report/learning_curve_plot.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/output_directory.h"
#include "core/util/run_program.h"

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

std::string series_data(const CurveGroup& group, std::int64_t x_max, bool log_y, std::size_t* points) {
  std::string text = fmt::format("# {} / {}: env step / 1000, mean, mean - std, mean + std, seeds counted\n",
                                 group.task, group.label);
  const std::vector<CurveStatistic> curve = mean_curve(group, x_max);
  for (const CurveStatistic& point : curve) {
    const SeedStatistic& s = point.statistic;
    // The band's low edge stops at a floor. On a log axis a band reaching 0 or below would vanish: the
    // floor is a tenth of the mean. The linear axis starts at 0, and gnuplot leaves a point whose low
    // edge lies below it out of the autoscale, top edge included, which would cut the band off at the
    // means: the floor is 0.
    const double band_floor = log_y ? 0.1 * s.mean : 0.0;
    const double low = std::max(s.mean - s.std, band_floor);
    text += fmt::format("{} {} {} {} {}\n", static_cast<double>(point.env_step) / 1000.0, s.mean, low,
                        s.mean + s.std, s.count);
  }
  *points = curve.size();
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

}  // namespace

void plot_learning_curves(const std::vector<CurveGroup>& runs, const std::vector<CurveGroup>& references,
                          const LearningCurvePlotOptions& options) {
  if (options.out.extension() != ".png") {
    usage_error("--out {}: expected a file name ending in .png", options.out.string());
  }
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
    write_text(data_dir / series.file_name, series_data(group, x_max, options.log_y, &series.points));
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

  // ---- layout, in pixels ----
  const int count = static_cast<int>(panels.size());
  const int columns = count <= 3 ? count : count == 4 ? 2 : std::min(4, (count + 1) / 2);
  const int rows = (count + columns - 1) / columns;
  const int width = columns * options.panel_width;
  std::vector<std::string> legend_labels;
  for (const auto* group : legend_runs) {
    if (std::find(legend_labels.begin(), legend_labels.end(), group->label) == legend_labels.end()) {
      legend_labels.push_back(group->label);
    }
  }
  const std::size_t run_entries = legend_labels.size();
  for (const auto* group : legend_references) {
    if (std::find(legend_labels.begin(), legend_labels.end(), group->label) == legend_labels.end()) {
      legend_labels.push_back(group->label);
    }
  }
  std::size_t longest = 1;
  for (const std::string& label : legend_labels) longest = std::max(longest, label.size());
  const int entry_width = static_cast<int>(longest) * 8 + 80;  // text at ~8 px a character plus the sample line
  const int per_row = std::max(1, std::min(static_cast<int>(legend_labels.size()), (width - 60) / entry_width));
  const int legend_rows = (static_cast<int>(legend_labels.size()) + per_row - 1) / per_row;
  // The note on the bands gets a line of its own under the key: beside it, a full key row ran into it.
  const int note_height = 16;
  const int legend_height = 22 * legend_rows + 34 + note_height;
  const int title_height = options.title.empty() ? 0 : 40;
  const int height = title_height + rows * options.panel_height + legend_height;

  // ---- the script ----
  const std::string script_name = kept_script.filename().string();
  std::string script;
  script += fmt::format("# Learning curves drawn by `skipframe plot`. Re-draw from this folder with: gnuplot {}\n",
                        script_name);
  script += fmt::format("if (!exists('datadir')) datadir = {}\n", quoted(kept_data.filename().string()));
  script += fmt::format("if (!exists('outfile')) outfile = {}\n", quoted(out.filename().string()));
  script += "set encoding utf8\n";
  // noenhanced: task names have underscores, which enhanced text would turn into subscripts.
  script += fmt::format("set terminal pngcairo size {},{} noenhanced font 'DejaVu Sans,11' linewidth 1.2\n", width,
                        height);
  script += "set output outfile\n";
  script += "set multiplot\n";
  script += "set border 3 lc rgb '#444444'\nset tics nomirror out scale 0.6\n";
  script += "set grid xtics ytics lc rgb '#e4e4e4' lw 1 dt solid\nunset key\n";
  script += "set lmargin 9\nset rmargin 3\nset tmargin 2.2\nset bmargin 3.4\n";
  script += "set style fill transparent solid 0.2 noborder\n";
  if (!options.title.empty()) {
    script += fmt::format("set label 1 {} at screen 0.5, screen {} center font 'DejaVu Sans,15'\n",
                          quoted(options.title), 1.0 - 0.5 * title_height / height);
  }
  const double legend_fraction = static_cast<double>(legend_height) / height;
  for (int index = 0; index < count; ++index) {
    const Panel& panel = panels[static_cast<std::size_t>(index)];
    const int row = index / columns, column = index % columns;
    // A panel's x label shows when no panel sits below it; its y label in the first column.
    const bool bottom = index + columns >= count;
    const double origin_x = static_cast<double>(column * options.panel_width) / width;
    const double origin_y = legend_fraction + static_cast<double>((rows - 1 - row) * options.panel_height) / height;
    script += fmt::format("\n# ---- {} ----\n", panel.task);
    script += fmt::format("set origin {},{}\nset size {},{}\n", origin_x, origin_y,
                          static_cast<double>(options.panel_width) / width,
                          static_cast<double>(options.panel_height) / height);
    script += fmt::format("set title {} font 'DejaVu Sans,13'\n", quoted(panel.task));
    script += fmt::format("set xrange [0:{}]\n", static_cast<double>(panel.x_max) / 1000.0);
    // Returns (and probe errors) are non-negative; the top follows the data (not the next tic) plus headroom.
    script += options.log_y ? "set logscale y\nset yrange [*:*]\nset offsets 0, 0, 0, 0\n"
                            : "set yrange [0:*]\nset autoscale yfixmax\nset offsets 0, 0, graph 0.06, 0\n";
    script += bottom ? "set xlabel 'env steps (×1000)'\n" : "unset xlabel\n";
    script += column == 0 ? fmt::format("set ylabel {}\n", quoted(options.y_label)) : "unset ylabel\n";
    std::vector<std::string> elements;
    const auto band = [&](const Series& s, double opacity) {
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
    if (index == 0 && !options.title.empty()) script += "unset label 1\n";
  }

  // ---- the shared legend: a plot with key entries only, under the panels ----
  script += "\n# ---- legend ----\n";
  const double note_fraction = static_cast<double>(note_height) / height;
  script += fmt::format("set origin 0,{}\nset size 1,{}\n", note_fraction, legend_fraction - note_fraction);
  script += "unset title\nunset xlabel\nunset ylabel\nunset border\nunset tics\nunset grid\n";
  script += "set lmargin 0\nset rmargin 0\nset tmargin 0\nset bmargin 0\nset offsets 0, 0, 0, 0\n";
  script += "unset logscale y\nset xrange [0:1]\nset yrange [0:1]\n";
  script += fmt::format("set key horizontal center center reverse Left maxcols {} samplen 3.5 spacing 1.3 width 1 font 'DejaVu Sans,11'\n",
                        per_row);
  script += fmt::format("set label 2 {} at screen 0.99, screen {} right font 'DejaVu Sans,9' tc rgb '#666666'\n",
                        quoted(std::string("shaded: ±1 std over seeds") +
                               (legend_references.empty() ? "" : "; dashed: published curves")),
                        0.5 * note_fraction);
  // keyentry alone trips a gnuplot 5.4 assertion; a constant outside the y range gives it an axis and draws nothing.
  std::vector<std::string> entries = {"-1 with lines lc rgb '#ffffff' notitle"};
  for (std::size_t i = 0; i < legend_labels.size(); ++i) {
    const std::string& label = legend_labels[i];
    if (i < run_entries) {
      entries.push_back(fmt::format("keyentry with lines lc rgb '{}' lw 2.2 title {}", run_colours.at(label), quoted(label)));
    } else {
      entries.push_back(fmt::format("keyentry with lines lc rgb '{}' lw 1.8 dt (7,4) title {}",
                                    reference_colours.at(label), quoted(label)));
    }
  }
  script += "plot " + fmt::format("{}", fmt::join(entries, ", \\\n     ")) + "\n";
  script += "unset label 2\nunset multiplot\nset output\n";

  const fs::path script_path = options.keep_script ? kept_script : data_dir / script_name;
  write_file_atomically(script_path, script);

  // ---- render to a temporary name, then rename: readers never see a half-written PNG ----
  const fs::path partial = out.string() + fmt::format(".partial.{}.png", ::getpid());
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
  // Flush the pixels before the rename makes them visible under the final name.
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
}

}  // namespace skipframe
