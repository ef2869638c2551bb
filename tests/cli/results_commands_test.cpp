// `skipframe report` and `skipframe plot` on hand-made run directories, run as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/util/png_image.h"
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
  EXPECT_NE(first.find("sac_idm > sac            -        0.50 (2x3)"), std::string::npos) << first;
  EXPECT_NE(first.find("(1 task)"), std::string::npos) << first;
  // 500k: sac_idm's seed 2 has not got there; its seed 1 (850) beats 700 and 800, not 900.
  EXPECT_NE(second.find("0.67 (1x3)"), std::string::npos) << second;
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
  EXPECT_EQ(width, 2 * 460);  // two panels side by side
  EXPECT_GT(height, 340);
  EXPECT_LT(height, 700);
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
  EXPECT_EQ(width, 460);  // one task, one panel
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
      {"plot " + dir + "/sweep --out " + dir + "/x.jpg", ".png"},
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
