// `skipframe report` and `skipframe plot` on hand-made run directories, run as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/util/png_image.h"
#include "experiments/report/text_width.h"
#include "tests/cli/program_runner.h"
#include "tests/run_directory_writer.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::FakeRun;
using testing::run_skipframe;
using testing::write_fake_run;

int count_lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

FakeRun make_run(const std::string& task, const std::string& method, std::int64_t seed,
                 std::vector<std::pair<std::int64_t, double>> evaluations) {
  FakeRun run;
  run.task = task;
  run.method = method;
  run.seed = seed;
  run.action_repeat = task == "cartpole-swingup" ? 8 : 4;
  run.evaluations = std::move(evaluations);
  return run;
}

// cartpole-swingup: sac (3 seeds) and sac_idm (2 seeds, one still training); cheetah-run: sac (1 seed).
std::string write_sweep(const std::string& name) {
  const fs::path dir = testing::fresh_temp_dir(name);
  write_fake_run(dir / "sweep" / "cartpole_sac_1", make_run("cartpole-swingup", "sac", 1, {{0, 10}, {100000, 300}, {500000, 700}}));
  write_fake_run(dir / "sweep" / "cartpole_sac_2", make_run("cartpole-swingup", "sac", 2, {{0, 20}, {100000, 500}, {500000, 800}}));
  write_fake_run(dir / "sweep" / "cartpole_sac_3", make_run("cartpole-swingup", "sac", 3, {{0, 30}, {100000, 700}, {500000, 900}}));
  write_fake_run(dir / "sweep" / "cartpole_idm_1", make_run("cartpole-swingup", "sac_idm", 1, {{0, 5}, {100000, 600}, {500000, 850}}));
  write_fake_run(dir / "sweep" / "cartpole_idm_2", make_run("cartpole-swingup", "sac_idm", 2, {{0, 15}, {100000, 400}}));
  write_fake_run(dir / "cheetah_sac_1", make_run("cheetah-run", "sac", 1, {{0, 1}, {100000, 250.4}, {500000, 612.5}}));
  return dir.string();
}

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A text the plot's script places on the canvas (`set label N 'text' at screen X, screen Y ...`).
struct ScriptLabel {
  std::string text;
  double x = 0, y = 0;  // screen fractions, y upwards
  std::string align;
  bool vertical = false;
  double points = 0;
};

std::vector<ScriptLabel> labels_of(const std::string& script) {
  static const std::regex label(R"(set label \d+ '((?:[^']|'')*)' at screen ([-0-9.e]+), screen ([-0-9.e]+) )"
                                 R"((left|center|right)( rotate by 90)? font 'DejaVu Sans,([0-9.]+)')");
  std::vector<ScriptLabel> labels;
  const std::sregex_iterator end;
  for (auto match = std::sregex_iterator(script.begin(), script.end(), label); match != end; ++match) {
    ScriptLabel found;
    found.text = std::regex_replace((*match)[1].str(), std::regex("''"), "'");
    found.x = std::stod((*match)[2].str());
    found.y = std::stod((*match)[3].str());
    found.align = (*match)[4].str();
    found.vertical = (*match)[5].matched;
    found.points = std::stod((*match)[6].str());
    labels.push_back(found);
  }
  return labels;
}

// The canvas in layout units, from the script's "# canvas W x H units" line.
std::pair<double, double> canvas_of(const std::string& script) {
  std::smatch match;
  if (!std::regex_search(script, match, std::regex(R"(# canvas (\d+) x (\d+) units)"))) return {0, 0};
  return {std::stod(match[1].str()), std::stod(match[2].str())};
}

// Every label's text, at the width DejaVu Sans can take at most (a 1 pt font is 4/3 units), lies
// inside the canvas.
void expect_every_label_inside_the_canvas(const std::string& script) {
  const auto [width, height] = canvas_of(script);
  ASSERT_GT(width, 0) << script;
  for (const ScriptLabel& label : labels_of(script)) {
    const double extent = text_width_in_ems(label.text) * label.points * 4.0 / 3.0;
    const double along = label.vertical ? label.y * height : label.x * width;
    const double room = label.vertical ? height : width;
    const double start = label.align == "left" ? along : label.align == "right" ? along - extent : along - extent / 2;
    EXPECT_GE(start, 0.0) << label.text;
    EXPECT_LE(start + extent, room) << label.text;
  }
}

// No pixel of the outermost `frame` rows and columns is drawn on: a text or line running off the
// canvas would cross them.
void expect_blank_frame(const std::string& png, int frame) {
  int width = 0, height = 0;
  const std::vector<std::uint8_t> rgb = read_png(png, &width, &height);
  int drawn = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (x >= frame && x < width - frame && y >= frame && y < height - frame) continue;
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
      if (rgb[i] < 245 || rgb[i + 1] < 245 || rgb[i + 2] < 245) ++drawn;
    }
  }
  EXPECT_EQ(drawn, 0) << png;
}

// train.csv with the probe columns of the candidates, errors falling with training.
void write_probe_log(const fs::path& run) {
  std::ofstream csv(run / "train.csv");
  csv << "env_step,agent_step,wall_s,probe_env_step,probe_recorded_state_error,probe_average_state_error,"
         "probe_idm_state_error,probe_best_state_error,probe_hold_state_error,probe_random_state_error\n";
  for (int row = 0; row <= 2; ++row) {
    csv << row * 10000 << "," << row * 1250 << "," << row * 10 << "," << row * 10000 << ",0," << 0.01 - 0.002 * row
        << "," << 0.02 - 0.008 * row << "," << 0.005 - 0.001 * row << ",0.05,0.2\n";
  }
}

TEST(ReportCommand, PrintsOneAlignedRowPerTaskAndMethod) {
  const std::string dir = write_sweep("report_table");
  // A sweep folder and a single run directory, mixed.
  const auto result = run_skipframe("report " + dir + "/sweep " + dir + "/cheetah_sac_1");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const std::string expected_table =
      "task              method   obs                  100k               500k              final\n"
      "----------------  -------  ------  -----------------  -----------------  -----------------\n"
      "cheetah-run       sac      pixels    250.4 ± 0.0 (1)    612.5 ± 0.0 (1)    612.5 ± 0.0 (1)\n"
      "cartpole-swingup  sac      pixels  500.0 ± 163.3 (3)   800.0 ± 81.6 (3)   800.0 ± 81.6 (3)\n"
      "cartpole-swingup  sac_idm  pixels  500.0 ± 100.0 (2)  850.0 ± 0.0 (1/2)  625.0 ± 225.0 (2)\n";
  // The sac_idm seed 2 has not reached 500k: it is left out there and the count says so.
  EXPECT_EQ(result.out.substr(0, result.out.find("\n\n") + 1), expected_table) << result.out;
  EXPECT_NE(result.out.find("last evaluation at or before the step"), std::string::npos);
}

TEST(ReportCommand, MarkdownAndCustomStepsAndReferenceRows) {
  const std::string dir = write_sweep("report_markdown");
  std::ofstream(dir + "/drqv2.csv") << ",agent,task,seed,frame,episode_reward,hour\n"
                                       "0,DrQ-v2,cartpole_swingup,1,0,0.0,0\n"
                                       "1,DrQ-v2,cartpole_swingup,1,100000,640.0,1\n"
                                       "2,DrQ-v2,walker_walk,1,0,0.0,0\n";
  const auto result = run_skipframe("report " + dir + "/sweep --at 100k --markdown --reference " + dir + "/drqv2.csv");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("| task             | method             | obs    |              100k |             final |\n"
                            "| :--------------- | :----------------- | :----- | ----------------: | ----------------: |\n"),
            std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("| cartpole-swingup | DrQ-v2 (reference) | pixels |   640.0 ± 0.0 (1) |"), std::string::npos)
      << result.out;
  EXPECT_EQ(result.out.find("walker"), std::string::npos) << "peers' rows only for the tasks we ran";
  EXPECT_EQ(result.out.find("500k"), std::string::npos);
}

TEST(ReportCommand, ImprovementComparesEveryPairOfMethodsTaskByTask) {
  const std::string dir = write_sweep("report_improvement");
  const auto result = run_skipframe("report " + dir + " --at 100k,500k --improvement");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  // 100k: sac_idm's 600 and 400 against sac's 300, 500 and 700 win 3 of the 6 pairs; cheetah-run
  // has no sac_idm, so only cartpole-swingup counts.
  const auto at_100k = result.out.find("P(X > Y) at env step 100k");
  const auto at_500k = result.out.find("P(X > Y) at env step 500k");
  ASSERT_NE(at_100k, std::string::npos) << result.out;
  ASSERT_NE(at_500k, std::string::npos) << result.out;
  const std::string first = result.out.substr(at_100k, at_500k - at_100k), second = result.out.substr(at_500k);
  EXPECT_NE(first.find("pair           cheetah-run  cartpole-swingup"), std::string::npos) << first;
  EXPECT_NE(first.find("sac_idm > sac            -      0.50 (n=2x3)"), std::string::npos) << first;
  // Two seeds or more on both sides: an interval around the estimate.
  EXPECT_NE(first.find("0.50 ["), std::string::npos) << first;
  EXPECT_NE(first.find("] (1 task)"), std::string::npos) << first;
  // 500k: sac_idm's seed 2 has not got there; its seed 1 (850) beats 700 and 800, not 900. One
  // seed drawn again is that seed: no interval, and the row says why.
  EXPECT_NE(second.find("0.67 (n=1x3)"), std::string::npos) << second;
  EXPECT_NE(second.find("0.67 (1 task; no CI: 1 seed on cartpole-swingup)"), std::string::npos) << second;
  EXPECT_EQ(second.find("0.67 ["), std::string::npos) << second;
  EXPECT_EQ(result.out.find("sac > sac_idm"), std::string::npos) << "the later method of the paper's order comes first";

  const auto both = run_skipframe("report " + dir + " --improvement --cost");
  EXPECT_EQ(both.exit_status, 2) << both.out;
}

TEST(PlotCommand, WritesAPngWithOnePanelPerTask) {
  const std::string dir = write_sweep("plot_png");
  std::ofstream(dir + "/drqv2.csv") << ",agent,task,seed,frame,episode_reward,hour\n"
                                       "0,DrQ-v2,cartpole_swingup,1,0,0.0,0\n"
                                       "1,DrQ-v2,cartpole_swingup,1,250000,640.0,1\n"
                                       "2,DrQ-v2,cartpole_swingup,1,500000,840.0,2\n";
  const std::string png = dir + "/figures/curves.png";  // its folder does not exist yet
  const auto result =
      run_skipframe("plot " + dir + " --out " + png + " --reference " + dir + "/drqv2.csv --title 'Two tasks'");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  int width = 0, height = 0;
  const std::vector<std::uint8_t> rgb = read_png(png, &width, &height);
  EXPECT_EQ(width, 2 * 2 * 460);  // two panels of 460 units side by side, 2 pixels a unit
  EXPECT_GT(height, 2 * 340);
  EXPECT_LT(height, 2 * 700);
  // The first method's colour (#1f77b4) is drawn, so the curves are there, not just the axes.
  int blue = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    if (std::abs(rgb[i] - 0x1f) < 12 && std::abs(rgb[i + 1] - 0x77) < 12 && std::abs(rgb[i + 2] - 0xb4) < 12) ++blue;
  }
  EXPECT_GT(blue, 100);
  EXPECT_FALSE(fs::exists(dir + "/figures/curves.gp"));  // the script is temporary unless asked for
  for (const auto& entry : fs::directory_iterator(dir + "/figures")) {
    EXPECT_EQ(entry.path().filename(), "curves.png") << "no temporary file is left behind";
  }
}

TEST(PlotCommand, KeepScriptLeavesAScriptThatGnuplotRedraws) {
  const std::string dir = write_sweep("plot_keep");
  const auto result = run_skipframe("plot " + dir + "/sweep --out " + dir + "/c.png --keep-script --max-env-steps 200k");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  ASSERT_TRUE(fs::exists(dir + "/c.gp"));
  ASSERT_TRUE(fs::is_directory(dir + "/c.data"));
  EXPECT_FALSE(fs::is_empty(dir + "/c.data"));
  fs::remove(dir + "/c.png");
  const std::string redraw = "cd '" + dir + "' && gnuplot c.gp >/dev/null 2>&1";
  ASSERT_EQ(std::system(redraw.c_str()), 0);
  int width = 0, height = 0;
  read_png(dir + "/c.png", &width, &height);
  EXPECT_EQ(width, 2 * 460);  // one task, one panel
}

TEST(PlotCommand, BandsWiderThanTheMeanStopAtZeroAndKeepTheirTop) {
  // Near-zero returns whose spread exceeds their mean (hopper-hop at 100k env steps): 0, 0 and 0.3.
  const fs::path dir = testing::fresh_temp_dir("plot_band_floor");
  for (std::int64_t seed = 1; seed <= 3; ++seed) {
    write_fake_run(dir / "sweep" / ("hop_" + std::to_string(seed)),
                   make_run("hopper-hop", "sac", seed, {{0, 0}, {100000, seed == 3 ? 0.3 : 0.0}}));
  }
  const auto result = run_skipframe("plot " + (dir / "sweep").string() + " --out " + (dir / "h.png").string() + " --keep-script");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  std::ifstream data(dir / "h.data" / "series_01.dat");
  ASSERT_TRUE(data.good());
  std::string line;
  std::getline(data, line);  // the header
  double step = 0, mean = 0, low = 0, high = 0;
  int seeds = 0;
  std::vector<double> lows, highs;
  while (data >> step >> mean >> low >> high >> seeds) {
    lows.push_back(low);
    highs.push_back(high);
  }
  ASSERT_EQ(lows.size(), 2u);
  EXPECT_EQ(lows[1], 0.0);  // 0.1 - 0.141 would lie below the axis
  EXPECT_NEAR(highs[1], 0.1 + 0.1414, 1e-3);  // the top is mean + std, untouched
}

TEST(ReportCommand, DefaultStepsAreTheRunsOwnEvaluations) {
  // A short run (the demo's 30k, evaluated every 5k): 100k and 500k would show only dashes.
  const fs::path dir = testing::fresh_temp_dir("report_default_steps");
  for (std::int64_t seed = 1; seed <= 2; ++seed) {
    std::vector<std::pair<std::int64_t, double>> evaluations;
    for (std::int64_t step = 0; step <= 30000; step += 5000) evaluations.push_back({step, step / 100.0 + seed});
    write_fake_run(dir / ("sac_" + std::to_string(seed)), make_run("cartpole-swingup", "sac", seed, evaluations));
  }
  const auto result = run_skipframe("report " + dir.string());
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_EQ(words_of(result.out.substr(0, result.out.find('\n'))),
            (std::vector<std::string>{"task", "method", "obs", "10k", "20k", "30k", "final"}))
      << result.out;
  EXPECT_NE(result.out.find("301.5 ± 0.5 (2)"), std::string::npos) << result.out;  // 30k: 301 and 302
  // --at still picks the steps.
  const auto at = run_skipframe("report " + dir.string() + " --at 5k");
  ASSERT_EQ(at.exit_status, 0) << at.err;
  EXPECT_EQ(words_of(at.out.substr(0, at.out.find('\n'))),
            (std::vector<std::string>{"task", "method", "obs", "5k", "final"}))
      << at.out;
}

TEST(ReportCommand, CostSkipsRunsTooShortToMeasureAndNamesThem) {
  const fs::path dir = testing::fresh_temp_dir("report_cost_short");
  const auto write_run = [&](const std::string& name, const std::string& train_csv) {
    const fs::path run = dir / name;
    fs::create_directories(run);
    std::ofstream(run / "config.toml") << "[run]\ntask = \"cheetah-run\"\nmethod = \"sac\"\nobs = \"pixels\"\n"
                                          "seed = 1\nthreads = 1\n[env]\naction_repeat = 4\n"
                                          "[train]\nseed_agent_steps = 200\n";
    std::ofstream(run / "eval.csv") << "env_step,episode_return_mean\n0,0\n";
    if (!train_csv.empty()) std::ofstream(run / "train.csv") << train_csv;
  };
  // 1 s per iteration after the seed phase; the short run stops inside it, the newest has no train.csv.
  write_run("long", "env_step,agent_step,wall_s\n400,100,10\n800,200,20\n1200,300,500\n1600,400,600\n2000,500,700\n");
  write_run("short", "env_step,agent_step,wall_s\n400,100,10\n800,200,20\n");
  write_run("newest", "");
  const auto result = run_skipframe("report " + dir.string() + " --cost");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("cheetah-run  pixels  sac"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("1000.0"), std::string::npos) << result.out;  // ms per iteration, from the long run only
  EXPECT_NE(result.err.find("skipping " + (dir / "short").string() + ": its train.csv has too few rows"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("skipping " + (dir / "newest").string() + ": it has no train.csv yet"), std::string::npos)
      << result.err;
  EXPECT_EQ(result.out.find("skipping"), std::string::npos) << "the table alone goes to stdout";
  // Nothing to measure at all: one line saying so.
  const auto none = run_skipframe("report " + (dir / "short").string() + " --cost");
  EXPECT_EQ(none.exit_status, 2) << none.err;
  EXPECT_EQ(count_lines(none.err), 1) << none.err;
  EXPECT_NE(none.err.find("none of the 1 runs"), std::string::npos) << none.err;
}

TEST(ReportCommand, ImprovementPrintsNoIntervalFromOneSeed) {
  const fs::path dir = testing::fresh_temp_dir("report_improvement_single");
  write_fake_run(dir / "sac", make_run("cheetah-run", "sac", 1, {{0, 0}, {10000, 300}}));
  write_fake_run(dir / "idm", make_run("cheetah-run", "sac_idm", 1, {{0, 0}, {10000, 200}}));
  const auto result = run_skipframe("report " + dir.string() + " --improvement");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("0.00 (n=1x1)"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("0.00 (1 task; no CI: 1 seed on cheetah-run)"), std::string::npos) << result.out;
  EXPECT_EQ(result.out.find("[0.00, 0.00]"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("a single seed has none"), std::string::npos) << result.out;
}

// cartpole-swingup at 100k: sac at critic_lr 1e-3 (300, 500) and at 1e-4 (600, 800), sac_idm at
// 1e-3 (400, 700), and a sac seed from a binary that did not record the key (900).
fs::path write_learning_rate_sweep(const std::string& name) {
  const fs::path dir = testing::fresh_temp_dir(name);
  const auto at = [](const std::string& method, std::int64_t seed, double value, const std::string& critic_lr) {
    FakeRun run = make_run("cartpole-swingup", method, seed, {{0, 0}, {100000, value}});
    if (!critic_lr.empty()) run.extra_toml = "\n[agent]\ncritic_lr = " + critic_lr + "\nactor_lr = 0.001\n";
    return run;
  };
  write_fake_run(dir / "states-100k" / "sac1", at("sac", 1, 300, "0.001"));
  write_fake_run(dir / "states-100k" / "sac2", at("sac", 2, 500, "1e-3"));
  write_fake_run(dir / "states-100k" / "idm1", at("sac_idm", 1, 400, "0.001"));
  write_fake_run(dir / "states-100k" / "idm2", at("sac_idm", 2, 700, "0.001"));
  write_fake_run(dir / "paper-lr" / "sac1", at("sac", 1, 600, "1e-4"));
  write_fake_run(dir / "paper-lr" / "sac2", at("sac", 2, 800, "0.0001"));
  return dir;
}

TEST(ReportCommand, RunsPooledAsSeedsThatDifferInASettingAreNamedAndSeparatedByIt) {
  const fs::path dir = write_learning_rate_sweep("report_by");
  // Pooled, the four sac runs are one row of 4 seeds, and stderr says which setting they differ in.
  const auto pooled = run_skipframe("report " + dir.string() + " --at 100k");
  ASSERT_EQ(pooled.exit_status, 0) << pooled.err;
  EXPECT_NE(pooled.out.find("550.0 ± 180.3 (4)"), std::string::npos) << pooled.out;
  EXPECT_EQ(pooled.err.find("sac_idm"), std::string::npos) << pooled.err << "sac_idm's runs agree: no line for them";
  EXPECT_NE(pooled.err.find("seed 1 appears twice"), std::string::npos) << pooled.err;
  EXPECT_NE(pooled.err.find("sac on cartpole-swingup pools runs that differ in agent.critic_lr (0.0001, 0.001); "
                            "`--by agent.critic_lr` separates them"),
            std::string::npos)
      << pooled.err << "1e-3 and 0.001 are one value; actor_lr agrees";

  const auto by = run_skipframe("report " + dir.string() + " --at 100k --by agent.critic_lr");
  ASSERT_EQ(by.exit_status, 0) << by.err;
  EXPECT_EQ(by.err, "") << "separated, no group mixes two values";
  EXPECT_TRUE(std::regex_search(by.out, std::regex(R"(sac \(critic_lr=0\.0001\)\s+pixels\s+700\.0 ± 100\.0 \(2\))"))) << by.out;
  EXPECT_TRUE(std::regex_search(by.out, std::regex(R"(sac \(critic_lr=0\.001\)\s+pixels\s+400\.0 ± 100\.0 \(2\))"))) << by.out;

  // A run whose config.toml lacks the key is its own group, "unset", and does not make a warning.
  write_fake_run(dir / "old" / "sac3", make_run("cartpole-swingup", "sac", 3, {{0, 0}, {100000, 900}}));
  const auto unset = run_skipframe("report " + dir.string() + " --at 100k --by agent.critic_lr");
  ASSERT_EQ(unset.exit_status, 0) << unset.err;
  EXPECT_TRUE(std::regex_search(unset.out, std::regex(R"(sac \(critic_lr=unset\)\s+pixels\s+900\.0 ± 0\.0 \(1\))"))) << unset.out;
  EXPECT_EQ(unset.err, "");
  fs::remove_all(dir / "old");

  // The probability of improvement across the settings, the same method's included.
  const auto improvement = run_skipframe("report " + dir.string() + " --at 100k --by agent.critic_lr --improvement");
  ASSERT_EQ(improvement.exit_status, 0) << improvement.err;
  // sac at 1e-3 (300, 500) never beats sac at 1e-4 (600, 800).
  EXPECT_TRUE(std::regex_search(improvement.out, std::regex(R"(\nsac \(critic_lr=0\.001\) > sac \(critic_lr=0\.0001\)\s+0\.00 \(n=2x2\))")))
      << improvement.out;
  // sac_idm (400, 700) against sac at 1e-4: 1 of 4 pairs; against sac at 1e-3: 3 of 4.
  EXPECT_TRUE(std::regex_search(improvement.out, std::regex(R"(\nsac_idm \(critic_lr=0\.001\) > sac \(critic_lr=0\.0001\)\s+0\.25 \(n=2x2\))")))
      << improvement.out;
  EXPECT_TRUE(std::regex_search(improvement.out, std::regex(R"(\nsac_idm \(critic_lr=0\.001\) > sac \(critic_lr=0\.001\)\s+0\.75 \(n=2x2\))")))
      << improvement.out;
  EXPECT_EQ(improvement.out.find("sac (critic_lr=0.0001) > sac (critic_lr=0.001)"), std::string::npos) << improvement.out;

  // The IQM's rows are the separated groups.
  const auto iqm = run_skipframe("report " + dir.string() + " --at 100k --by agent.critic_lr --iqm");
  ASSERT_EQ(iqm.exit_status, 0) << iqm.err;
  EXPECT_TRUE(std::regex_search(iqm.out, std::regex(R"(\nsac \(critic_lr=0\.0001\)\s+1\s+2\s+0\.700 )"))) << iqm.out;

  // A key no run recorded: one line naming it and the nearest key, exit 2.
  const auto typo = run_skipframe("report " + dir.string() + " --by agent.critc_lr");
  EXPECT_EQ(typo.exit_status, 2) << typo.out;
  EXPECT_EQ(count_lines(typo.err), 1) << typo.err;
  EXPECT_NE(typo.err.find("--by agent.critc_lr: no run's config.toml has this key (did you mean 'agent.critic_lr'?)"),
            std::string::npos)
      << typo.err;

  // plot draws the separated groups as their own curves.
  const auto plot = run_skipframe("plot " + dir.string() + " --by agent.critic_lr --out " + (dir / "lr.png").string());
  ASSERT_EQ(plot.exit_status, 0) << plot.err;
  EXPECT_NE(plot.out.find("(6 runs in 3 curves, 1 panel)"), std::string::npos) << plot.out;
}

TEST(ReportCommand, ByValuesSortAsNumbersAndARepeatedKeyCountsOnce) {
  const fs::path dir = testing::fresh_temp_dir("report_by_order");
  // critic_lr 1e-05, 0.0003 and 0.001 sort as numbers, not as text ("0.0003" < "0.001" < "1e-05");
  // batch sizes 256 and 1024 likewise.
  int seed = 0;
  for (const auto& [lr, batch, value] : std::vector<std::tuple<std::string, int, double>>{
           {"1e-05", 1024, 100}, {"1e-05", 1024, 120}, {"0.0003", 256, 300}, {"0.0003", 256, 320},
           {"0.001", 256, 500}, {"0.001", 256, 520}}) {
    FakeRun run = make_run("cheetah-run", "sac", ++seed % 2 + 1, {{0, 0}, {100000, value}});
    run.extra_toml = fmt::format("\n[agent]\ncritic_lr = {}\n\n[train]\nbatch_size = {}\n", lr, batch);
    write_fake_run(dir / fmt::format("run{}", seed), run);
  }
  const auto table = run_skipframe("report " + dir.string() + " --at 100k --by agent.critic_lr --by agent.critic_lr");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  const auto low = table.out.find("sac (critic_lr=1e-05)"), middle = table.out.find("sac (critic_lr=0.0003)"),
             high = table.out.find("sac (critic_lr=0.001)");
  ASSERT_NE(low, std::string::npos) << table.out;
  ASSERT_NE(middle, std::string::npos) << table.out;
  ASSERT_NE(high, std::string::npos) << table.out;
  EXPECT_LT(low, middle) << table.out;
  EXPECT_LT(middle, high) << table.out;
  EXPECT_EQ(table.out.find("critic_lr=1e-05, "), std::string::npos) << "a key given twice is one key";
  // Separated by the learning rate, no group mixes batch sizes: no warning.
  EXPECT_EQ(table.err, "");

  const auto improvement =
      run_skipframe("report " + dir.string() + " --at 100k --by agent.critic_lr --improvement");
  ASSERT_EQ(improvement.exit_status, 0) << improvement.err;
  // The larger value is X: 0.001 > 1e-05, never the other way round.
  EXPECT_TRUE(std::regex_search(improvement.out, std::regex(R"(\nsac \(critic_lr=0\.001\) > sac \(critic_lr=1e-05\)\s+1\.00 )")))
      << improvement.out;
  EXPECT_EQ(improvement.out.find("sac (critic_lr=1e-05) >"), std::string::npos) << improvement.out;
  // Rows in the return table's value order, X's value then Y's; ordered as text, "0.001 > 0.0003"
  // came before "0.001 > 1e-05".
  const auto first = improvement.out.find("sac (critic_lr=0.0003) > sac (critic_lr=1e-05)"),
             second = improvement.out.find("sac (critic_lr=0.001) > sac (critic_lr=1e-05)"),
             third = improvement.out.find("sac (critic_lr=0.001) > sac (critic_lr=0.0003)");
  ASSERT_NE(third, std::string::npos) << improvement.out;
  EXPECT_LT(first, second) << improvement.out;
  EXPECT_LT(second, third) << improvement.out;

  // By batch size: 256 before 1024; the 256 group pools two learning rates, and the warning says
  // that one key, batch_size, decides nothing about it: --by agent.critic_lr.
  const auto by_batch = run_skipframe("report " + dir.string() + " --at 100k --by train.batch_size");
  ASSERT_EQ(by_batch.exit_status, 0) << by_batch.err;
  EXPECT_LT(by_batch.out.find("sac (batch_size=256)"), by_batch.out.find("sac (batch_size=1024)")) << by_batch.out;
  EXPECT_NE(by_batch.err.find("sac (batch_size=256) on cheetah-run pools runs that differ in agent.critic_lr "
                              "(0.0003, 0.001); `--by agent.critic_lr` separates them"),
            std::string::npos)
      << by_batch.err;
  // Pooled whole: the learning rate fixes the batch size here, so one --by is enough.
  const auto pooled = run_skipframe("report " + dir.string() + " --at 100k");
  EXPECT_NE(pooled.err.find("agent.critic_lr (1e-05, 0.0003, 0.001); train.batch_size (256, 1024); `--by "
                            "agent.critic_lr` separates them"),
            std::string::npos)
      << pooled.err;
  // Where it does not (batch 1024 at 0.001 too), both keys are named.
  FakeRun crossed = make_run("cheetah-run", "sac", 3, {{0, 0}, {100000, 510}});
  crossed.extra_toml = "\n[agent]\ncritic_lr = 0.001\n\n[train]\nbatch_size = 1024\n";
  write_fake_run(dir / "run7", crossed);
  const auto crossed_pooled = run_skipframe("report " + dir.string() + " --at 100k");
  EXPECT_NE(crossed_pooled.err.find("`--by agent.critic_lr --by train.batch_size` separates them"), std::string::npos)
      << crossed_pooled.err;
  fs::remove_all(dir / "run7");

  EXPECT_EQ(run_skipframe("report " + dir.string() + " --cost --by agent.critic_lr").exit_status, 2)
      << "the cost table does not group by settings";
}

TEST(ReportCommand, ProbeWarnsWhereTheRecordedActionsDoNotReplayToZero) {
  const fs::path dir = testing::fresh_temp_dir("report_probe_unfaithful");
  for (const std::int64_t seed : {1, 2}) {
    const fs::path run = dir / fmt::format("s{}", seed);
    write_fake_run(run, make_run("reacher-easy", "sac_avg", seed, {{0, 0}, {10000, 50}}));
    std::ofstream train(run / "train.csv");
    train << "env_step,probe_env_step,probe_recorded_state_error,probe_average_state_error,"
             "probe_recorded_reward_error,probe_average_reward_error\n"
          << "10000,10000,0,0.3,2.9,2.8\n";
  }
  const auto states = run_skipframe("report " + dir.string() + " --probe --at 10k");
  ASSERT_EQ(states.exit_status, 0) << states.err;
  EXPECT_EQ(states.err, "") << "the state errors replay to 0";
  const auto rewards = run_skipframe("report " + dir.string() + " --probe --at 10k --probe-error reward_error");
  ASSERT_EQ(rewards.exit_status, 0) << rewards.err;
  EXPECT_EQ(count_lines(rewards.err), 1) << rewards.err;
  EXPECT_NE(rewards.err.find("reacher-easy sac_avg: the recorded actions replay to a reward_error of up to 2.9, "
                             "not 0, so its reward_errors are not the episode's"),
            std::string::npos)
      << rewards.err;
  // An error no run logged is refused rather than shown as a table of dashes.
  const auto velocity = run_skipframe("report " + dir.string() + " --probe --probe-error velocity_error");
  EXPECT_EQ(velocity.exit_status, 2);
  EXPECT_NE(velocity.err.find("--probe-error velocity_error: none of the 1 run groups logged it"), std::string::npos)
      << velocity.err;
}

TEST(ReportCommand, IqmOfNormalisedReturnsAcrossTasks) {
  const std::string dir = write_sweep("report_iqm");
  const auto result = run_skipframe("report " + dir + " --at 100k --iqm");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("IQM of normalised return across tasks at env step 100k"), std::string::npos) << result.out;
  // sac: cartpole-swingup's 300, 500, 700 and cheetah-run's 250.4, over 1000: of the 4 scores the
  // lowest (0.2504) and highest (0.7) go, (0.3 + 0.5) / 2 is left. cheetah-run has one seed: no interval.
  EXPECT_TRUE(std::regex_search(result.out, std::regex(R"(\nsac\s+2\s+4\s+0\.400 \(no CI: 1 seed on cheetah-run\)\n)")))
      << result.out;
  // sac_idm: 600 and 400 on cartpole-swingup, an interval around their mean.
  std::istringstream lines(result.out);
  std::string line, idm;
  while (std::getline(lines, line)) {
    if (line.rfind("sac_idm ", 0) == 0) idm = line;
  }
  ASSERT_FALSE(idm.empty()) << result.out;
  std::smatch numbers;
  ASSERT_TRUE(std::regex_search(idm, numbers, std::regex(R"(1\s+2\s+0\.500 \[([0-9.]+), ([0-9.]+)\])"))) << idm;
  EXPECT_LE(std::stod(numbers[1].str()), 0.5);
  EXPECT_GE(std::stod(numbers[2].str()), 0.5);
  EXPECT_LT(std::stod(numbers[1].str()), std::stod(numbers[2].str()));
  EXPECT_NE(result.out.find("Agarwal et al. 2021"), std::string::npos);
  // The bootstrap's generator has a fixed seed: the same table every time.
  EXPECT_EQ(run_skipframe("report " + dir + " --at 100k --iqm").out, result.out);
  EXPECT_EQ(run_skipframe("report " + dir + " --iqm --improvement").exit_status, 2);
}

// Each line's point at 100k of a plot --iqm --keep-script, by the label in its data file's header:
// centre, band low, band high, seeds counted.
std::map<std::string, std::vector<double>> iqm_points_at_100k(const fs::path& data_dir) {
  std::map<std::string, std::vector<double>> at_100k;
  for (const auto& entry : fs::directory_iterator(data_dir)) {
    std::ifstream data(entry.path());
    std::string header, line;
    std::getline(data, header);
    const std::size_t from = header.find(" / ") + 3;
    const std::string label = header.substr(from, header.find(':', from) - from);
    while (std::getline(data, line)) {
      const std::vector<std::string> words = words_of(line);
      if (words.size() == 5 && words[0] == "100") {
        at_100k[label] = {std::stod(words[1]), std::stod(words[2]), std::stod(words[3]), std::stod(words[4])};
      }
    }
  }
  return at_100k;
}

TEST(PlotCommand, IqmDrawsEachMethodsIqmAcrossTasksWithReportsInterval) {
  const fs::path root = testing::fresh_temp_dir("plot_iqm"), dir = root / "main";
  // sac and sac_idm on both tasks (sac_idm with one cheetah-run seed), sac_avg on cartpole-swingup only.
  const std::vector<std::tuple<std::string, std::string, int, double>> runs = {
      {"cartpole-swingup", "sac", 1, 300},   {"cartpole-swingup", "sac", 2, 500},  {"cartpole-swingup", "sac", 3, 700},
      {"cheetah-run", "sac", 1, 200},        {"cheetah-run", "sac", 2, 400},       {"cartpole-swingup", "sac_idm", 1, 600},
      {"cartpole-swingup", "sac_idm", 2, 800}, {"cheetah-run", "sac_idm", 1, 100}, {"cartpole-swingup", "sac_avg", 1, 900}};
  for (const auto& [task, method, seed, value] : runs) {
    write_fake_run(dir / fmt::format("{}__{}__s{}", task, method, seed),
                   make_run(task, method, seed, {{0, 0}, {100000, value}}));
  }
  const auto result = run_skipframe("plot " + dir.string() + " --iqm --keep-script --out " + (root / "iqm.png").string());
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("wrote " + (root / "iqm.png").string() + " (the IQM of 8 runs over 2 tasks, 2 curves)"),
            std::string::npos)
      << result.out;
  EXPECT_TRUE(fs::exists(root / "iqm.png"));
  // A method without a run of every task would be an IQM over other tasks: left out, and said so.
  EXPECT_NE(result.err.find("--iqm: sac_avg has no run of cheetah-run, so it is left out"), std::string::npos)
      << result.err;
  const auto at_100k = iqm_points_at_100k(root / "iqm.data");
  ASSERT_EQ(at_100k.size(), 2u);
  // Each line's point is report --iqm's number, to its 3 digits, interval included.
  const auto table = run_skipframe("report " + dir.string() + " --at 100k --iqm");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  std::smatch numbers;
  ASSERT_TRUE(std::regex_search(table.out, numbers, std::regex(R"(\nsac\s+2\s+5\s+([0-9.]+) \[([0-9.]+), ([0-9.]+)\])")))
      << table.out;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(at_100k.at("sac")[i], std::stod(numbers[i + 1].str()), 5e-4);
  EXPECT_EQ(at_100k.at("sac")[3], 5);
  // sac: 0.3, 0.5, 0.7, 0.2, 0.4 less 0.2 and 0.7.
  EXPECT_NEAR(at_100k.at("sac")[0], 0.4, 1e-9);
  EXPECT_LT(at_100k.at("sac")[1], at_100k.at("sac")[2]);
  // sac_idm: one cheetah-run seed, so no interval: report prints none, the plot no band (NaN edges).
  ASSERT_TRUE(std::regex_search(table.out, numbers, std::regex(R"(\nsac_idm\s+2\s+3\s+([0-9.]+) \(no CI: 1 seed on cheetah-run\))")))
      << table.out;
  EXPECT_NEAR(at_100k.at("sac_idm")[0], std::stod(numbers[1].str()), 5e-4);
  EXPECT_TRUE(std::isnan(at_100k.at("sac_idm")[1])) << at_100k.at("sac_idm")[1];
  EXPECT_TRUE(std::isnan(at_100k.at("sac_idm")[2]));
  const std::string script = slurp(root / "iqm.gp");
  EXPECT_NE(script.find("95% stratified bootstrap CI of the IQM"), std::string::npos);
  EXPECT_NE(script.find("IQM of return"), std::string::npos) << "the y axis says what is drawn";

  // --by makes each value its own line.
  write_fake_run(root / "by" / "a", make_run("cartpole-swingup", "sac", 1, {{0, 0}, {100000, 300}}));
  FakeRun slow = make_run("cartpole-swingup", "sac", 1, {{0, 0}, {100000, 100}});
  slow.extra_toml = "\n[agent]\ncritic_lr = 0.0001\n";
  write_fake_run(root / "by" / "b", slow);
  const auto by = run_skipframe("plot " + (root / "by").string() + " --iqm --by agent.critic_lr --keep-script --out " +
                                (root / "by.png").string());
  ASSERT_EQ(by.exit_status, 0) << by.err;
  const auto by_points = iqm_points_at_100k(root / "by.data");
  ASSERT_EQ(by_points.size(), 2u) << by.out;
  EXPECT_NEAR(by_points.at("sac (critic_lr=0.0001)")[0], 0.1, 1e-9);

  // A preset's IQM figure goes beside its learning curves, not over them.
  const auto preset = run_skipframe("plot " + dir.string() + " --preset paper-lr-states --iqm");
  ASSERT_EQ(preset.exit_status, 0) << preset.err;
  EXPECT_TRUE(fs::exists(dir / "paper-lr-states-iqm.png")) << preset.out;
  EXPECT_FALSE(fs::exists(dir / "paper-lr-states.png"));

  // Peers' per-task curves and the probe's errors are no returns to aggregate; nor is a set of
  // runs where no method ran every task.
  write_fake_run(root / "apart" / "a", make_run("cartpole-swingup", "sac", 1, {{0, 0}, {100000, 300}}));
  write_fake_run(root / "apart" / "b", make_run("cheetah-run", "sac_idm", 1, {{0, 0}, {100000, 300}}));
  for (const std::string& arguments :
       {dir.string() + " --probe state_error", dir.string() + " --reference " + (root / "peer.csv").string(),
        (root / "apart").string()}) {
    const auto refused = run_skipframe("plot " + arguments + " --iqm --out " + (root / "x.png").string());
    EXPECT_EQ(refused.exit_status, 2) << arguments;
    EXPECT_NE(refused.err.find("--iqm"), std::string::npos) << refused.err;
  }
  EXPECT_FALSE(fs::exists(root / "x.png"));
}

TEST(PlotCommand, TitlesAndLabelsFitTheCanvasForTheLongestNames) {
  // One panel (the narrowest canvas), the longest task name, the longest method name with a long
  // variant, and the demo's title, which ran off both sides of its 460-pixel canvas.
  const fs::path dir = testing::fresh_temp_dir("plot_titles_fit");
  for (std::int64_t seed = 1; seed <= 2; ++seed) {
    FakeRun run =
        make_run("ball_in_cup-catch", "sac_avg_aux", seed, {{0, 10}, {50000, 300 + 10.0 * seed}, {100000, 500}});
    run.variant = "D2 capacity 100000 transitions, K=10";
    write_fake_run(dir / ("aux_" + std::to_string(seed)), run);
    write_probe_log(dir / ("aux_" + std::to_string(seed)));
  }
  const std::string title = "Demo: SAC vs SAC+IDM from states on cartpole-swingup, plus a short pixel run";
  const std::string png = (dir / "fit.png").string();
  const auto result =
      run_skipframe("plot " + dir.string() + " --out " + png + " --keep-script --title '" + title + "'");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const std::string script = slurp(dir / "fit.gp");
  expect_every_label_inside_the_canvas(script);
  expect_blank_frame(png, 4);
  // The title is all there, over more than one line.
  std::string title_text;
  int title_lines = 0;
  for (const ScriptLabel& label : labels_of(script)) {
    if (label.points != 15) continue;
    title_text += (title_text.empty() ? "" : " ") + label.text;
    ++title_lines;
  }
  EXPECT_EQ(title_text, title);
  EXPECT_GT(title_lines, 1);

  // The probe's panels are titled "<task> <label>": the longest titles a panel gets.
  const std::string probe_png = (dir / "probe.png").string();
  const auto probe =
      run_skipframe("plot " + dir.string() + " --probe state_error --out " + probe_png + " --keep-script");
  ASSERT_EQ(probe.exit_status, 0) << probe.err;
  const std::string probe_script = slurp(dir / "probe.gp");
  expect_every_label_inside_the_canvas(probe_script);
  expect_blank_frame(probe_png, 4);
  std::string panel_title;
  for (const ScriptLabel& label : labels_of(probe_script)) {
    if (label.points == 13) panel_title += (panel_title.empty() ? "" : " ") + label.text;
  }
  EXPECT_EQ(panel_title, "ball_in_cup-catch sac_avg_aux (D2 capacity 100000 transitions, K=10)");
}

TEST(PlotCommand, LegendGivesEachCurvesSeedsAndOneSeedHasNoBand) {
  const std::string dir = write_sweep("plot_legend_seeds");
  const auto result = run_skipframe("plot " + dir + " --out " + dir + "/all.png --keep-script");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const std::string script = slurp(dir + "/all.gp");
  std::vector<std::string> texts;
  for (const ScriptLabel& label : labels_of(script)) texts.push_back(label.text);
  const auto shows = [&](const std::string& text) {
    return std::find(texts.begin(), texts.end(), text) != texts.end();
  };
  // sac has 3 seeds on cartpole-swingup and 1 on cheetah-run; sac_idm 2.
  EXPECT_TRUE(shows("sac (n=1–3)")) << script;
  EXPECT_TRUE(shows("sac_idm (n=2)")) << script;
  EXPECT_TRUE(shows("shaded: ±1 std over seeds")) << script;
  EXPECT_NE(script.find("filledcurves"), std::string::npos);
  EXPECT_NE(result.out.find("(6 runs in 3 curves, 2 panels)"), std::string::npos) << result.out;

  // One seed: no band to shade and no caption for one.
  const auto single = run_skipframe("plot " + dir + "/cheetah_sac_1 --out " + dir + "/one.png --keep-script");
  ASSERT_EQ(single.exit_status, 0) << single.err;
  const std::string one = slurp(dir + "/one.gp");
  EXPECT_NE(one.find("'sac (n=1)'"), std::string::npos) << one;
  EXPECT_EQ(one.find("filledcurves"), std::string::npos) << one;
  EXPECT_EQ(one.find("±1 std"), std::string::npos) << one;
  EXPECT_EQ(one.find("set object"), std::string::npos) << "no band sample in the legend either";
}

TEST(PlotCommand, LabelsSayEachThingOnceAndEveryAxisIsLabelled) {
  // The demo's runs: variants named after their observation kinds.
  const fs::path dir = testing::fresh_temp_dir("plot_labels_once");
  for (const auto& [method, obs] : std::vector<std::pair<std::string, std::string>>{
           {"sac", "states"}, {"sac_idm", "states"}, {"sac_idm", "pixels"}}) {
    for (std::int64_t seed = 1; seed <= 2; ++seed) {
      FakeRun run = make_run("cartpole-swingup", method, seed, {{0, 1}, {10000, 200.0 + seed}, {20000, 400}});
      run.obs = obs;
      run.variant = obs;
      const fs::path run_dir = dir / (method + "_" + obs + "_" + std::to_string(seed));
      write_fake_run(run_dir, run);
      write_probe_log(run_dir);
    }
  }
  const auto report = run_skipframe("report " + dir.string());
  ASSERT_EQ(report.exit_status, 0) << report.err;
  EXPECT_NE(report.out.find("sac (states)"), std::string::npos) << report.out;
  EXPECT_NE(report.out.find("sac_idm (pixels)"), std::string::npos) << report.out;
  EXPECT_EQ(report.out.find("[states]"), std::string::npos) << report.out;
  EXPECT_EQ(report.out.find("[pixels]"), std::string::npos) << report.out;

  const auto plot = run_skipframe("plot " + dir.string() + " --out " + (dir / "c.png").string() + " --keep-script");
  ASSERT_EQ(plot.exit_status, 0) << plot.err;
  const std::vector<ScriptLabel> labels = labels_of(slurp(dir / "c.gp"));
  const auto label_with = [&](const std::string& text) {
    return std::find_if(labels.begin(), labels.end(), [&](const ScriptLabel& l) { return l.text == text; });
  };
  EXPECT_NE(label_with("sac (states) (n=2)"), labels.end());
  EXPECT_NE(label_with("sac_idm (pixels) (n=2)"), labels.end());
  ASSERT_NE(label_with("episode return"), labels.end());
  EXPECT_TRUE(label_with("episode return")->vertical);
  EXPECT_NE(label_with("env steps (×1000)"), labels.end());

  // The probe's figure: one panel per task and method, its y axis labelled too, and the message
  // counts what is drawn.
  const auto probe = run_skipframe("plot " + dir.string() + " --probe state_error --out " + (dir / "p.png").string() +
                                   " --keep-script");
  ASSERT_EQ(probe.exit_status, 0) << probe.err;
  EXPECT_NE(probe.out.find("(3 panels, one per task and method, with 15 candidate curves in all, from 6 runs)"),
            std::string::npos)
      << probe.out;
  const std::string probe_script = slurp(dir / "p.gp");
  const std::vector<ScriptLabel> probe_labels = labels_of(probe_script);
  const auto y_label = std::find_if(probe_labels.begin(), probe_labels.end(),
                                    [](const ScriptLabel& l) { return l.text == "probe state error"; });
  ASSERT_NE(y_label, probe_labels.end()) << probe_script;
  EXPECT_TRUE(y_label->vertical);
  int panel_titles = 0;
  for (const ScriptLabel& label : probe_labels) panel_titles += label.points == 13 ? 1 : 0;
  EXPECT_EQ(panel_titles, 3) << probe_script;
}

TEST(PlotCommand, WritesSvgAndPdfByTheirExtension) {
  const std::string dir = write_sweep("plot_formats");
  const auto svg = run_skipframe("plot " + dir + " --out " + dir + "/figures/c.svg");
  ASSERT_EQ(svg.exit_status, 0) << svg.err;
  const std::string svg_text = slurp(dir + "/figures/c.svg");
  EXPECT_EQ(svg_text.rfind("<?xml", 0), 0u) << svg_text.substr(0, 100);
  EXPECT_NE(svg_text.find("<svg"), std::string::npos);
  EXPECT_NE(svg_text.find("cartpole-swingup"), std::string::npos);
  const auto pdf = run_skipframe("plot " + dir + " --out " + dir + "/figures/c.pdf");
  ASSERT_EQ(pdf.exit_status, 0) << pdf.err;
  EXPECT_EQ(slurp(dir + "/figures/c.pdf").rfind("%PDF-", 0), 0u);
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir + "/figures")) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"c.pdf", "c.svg"})) << "no temporary file is left behind";
}

TEST(ResultsCommands, BadInputExitsWithStatusTwoAndOneLineNamingIt) {
  const std::string dir = write_sweep("results_bad");
  fs::create_directories(dir + "/no_runs/empty");
  const fs::path broken = fs::path(dir) / "broken";
  write_fake_run(broken, make_run("cartpole-swingup", "sac", 1, {{0, 1}}));
  std::ofstream(broken / "eval.csv") << "env_step,episode_return_mean\n0,1.0\n10000,oops\n";
  struct Case {
    std::string arguments;
    std::string named;  // what the message must mention
  };
  const Case cases[] = {
      {"report " + dir + "/no_runs", "no run directory"},
      {"report " + dir + "/nowhere", "nowhere"},
      {"report " + broken.string(), "oops"},
      {"report " + dir + "/sweep --at 100k,abc", "abc"},
      {"report " + dir + "/sweep --at ''", "--at"},
      {"report " + dir + "/sweep --reference " + dir + "/missing.csv", "missing.csv"},
      {"report", "paths"},
      {"plot " + dir + "/no_runs --out " + dir + "/x.png", "no run directory"},
      {"plot " + broken.string() + " --out " + dir + "/x.png", "oops"},
      {"plot " + dir + "/sweep --out " + dir + "/x.jpg", ".png, .svg, .pdf"},
      {"plot " + dir + "/sweep --out " + dir + "/x.png --max-env-steps lots", "lots"},
      {"plot " + dir + "/sweep", "--out"},
  };
  for (const Case& c : cases) {
    const auto result = run_skipframe(c.arguments);
    EXPECT_EQ(result.exit_status, 2) << c.arguments << ": " << result.err;
    EXPECT_EQ(count_lines(result.err), 1) << c.arguments << ": " << result.err;
    EXPECT_NE(result.err.find("error"), std::string::npos) << c.arguments;
    EXPECT_NE(result.err.find(c.named), std::string::npos) << c.arguments << ": " << result.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
}

TEST(PlotCommand, SaysSoWhenGnuplotIsMissing) {
  const std::string dir = write_sweep("plot_no_gnuplot");
  const char* saved = std::getenv("PATH");
  const std::string path = saved != nullptr ? saved : "";
  ::setenv("PATH", "/nonexistent", 1);  // the program path is absolute; gnuplot is looked up in PATH
  const auto result = run_skipframe("plot " + dir + " --out " + dir + "/x.png");
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(result.exit_status, 2) << result.err;
  EXPECT_EQ(count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("gnuplot-nox"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
}

TEST(ResultsCommands, HaveHelp) {
  for (const char* command : {"plot", "report"}) {
    const auto result = run_skipframe(std::string(command) + " --help");
    EXPECT_EQ(result.exit_status, 0) << command;
    EXPECT_NE(result.out.find("Usage"), std::string::npos) << command;
  }
}

}  // namespace
}  // namespace skipframe
