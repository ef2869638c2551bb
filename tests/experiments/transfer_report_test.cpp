// `report --transfer FILE`: the probe files' D1-to-D2 measures, by task, method and label, on
// hand-made run directories whose numbers make the means, ratios and shares easy to check.
#include "experiments/report/transfer_report.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "tests/report_test_support.h"
#include "tests/run_directory_writer.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::FakeRun;
using testing::write_fake_run;

fs::path fresh_dir(const std::string& name) { return testing::fresh_directory("skipframe_transfer_" + name); }

// A finished state run of `method` on cartpole-swingup, seed `seed`.
fs::path write_run(const fs::path& sweep, const std::string& method, std::int64_t seed) {
  FakeRun run;
  run.method = method;
  run.obs = "states";
  run.seed = seed;
  run.evaluations = {{0, 10.0}, {1000, 20.0}};
  run.finished_env_steps = 1000;
  const fs::path dir = sweep / fmt::format("cartpole-swingup__{}__s{}", method, seed);
  write_fake_run(dir, run);
  return dir;
}

// The probe file's transfer of one label; held_state "null" for none measured.
void write_probe(const fs::path& file, double d1_state, const std::string& held_state, double d2_state, double d1_action,
                 const std::string& held_action, double d2_action, const std::string& scale = "samples") {
  std::ofstream(file) << fmt::format(
      R"({{"samples": 1024, "scale": "{}", "env_steps": 100000, "transfer": {{"idm": {{"d1_state_error": {},
      "held_state_error": {}, "d2_state_from_best": {}, "d1_action_error": {}, "held_action_error": {},
      "d2_action_from_best": {}}}}}}})",
      scale, d1_state, held_state, d2_state, d1_action, held_action, d2_action);
}

std::vector<CurveGroup> runs_in(const fs::path& dir) { return group_runs(load_runs({dir})); }


TEST(TransferReport, MeansOverSeedsRatiosPerSeedAndTheSwitchingShare) {
  const fs::path dir = fresh_dir("means");
  // Seed 1: D1 0.1, held 0.12, D2 0.2 (ratios 1.2, 2, 1.667); seed 2: D1 0.2, held 0.22, D2 0.5
  // (1.1, 2.5, 2.273). Means 0.15, 0.17, 0.35: the held windows explain 0.02 of the 0.2 gap, so the
  // switching windows' share is 90%. Actions: D1 0.3 and 0.5, held 0.4 and 0.5, D2 0.4 and 0.6.
  write_probe(write_run(dir, "sac_avg_aux", 1) / "probe.json", 0.1, "0.12", 0.2, 0.3, "0.4", 0.4);
  write_probe(write_run(dir, "sac_avg_aux", 2) / "probe.json", 0.2, "0.22", 0.5, 0.5, "0.5", 0.6);
  write_run(dir, "sac_avg_aux", 3);  // not probed: left out
  const std::string text = transfer_report_table(runs_in(dir), "probe.json", true);
  const auto rows = testing::markdown_rows(text, "cartpole-swingup");
  ASSERT_EQ(rows.size(), 2u) << text;
  const std::vector<std::string> states = {"cartpole-swingup", "sac_avg_aux", "idm", "2", "0.15", "0.17", "0.35",
                                           "1.10-1.20×", "2.00-2.50×", "1.67-2.27×", "90%"};
  EXPECT_EQ(rows[0], states) << text;
  // Actions: means 0.4, 0.45, 0.5; the held windows take 0.05 of the 0.1 gap.
  const std::vector<std::string> actions = {"cartpole-swingup", "sac_avg_aux", "idm", "2", "0.4", "0.45", "0.5",
                                            "1.00-1.33×", "1.20-1.33×", "1.00-1.20×", "50%"};
  EXPECT_EQ(rows[1], actions) << text;
  EXPECT_NE(text.find("2 files probe.json (samples scale, 1024 samples a view, at env step 100k)"), std::string::npos)
      << text;
}

TEST(TransferReport, SeedsWithoutHeldWindowsAreCountedAndNoGapHasNoShare) {
  const fs::path dir = fresh_dir("held");
  // Seed 2 has no held windows: the held mean is seed 1's alone, counted; no share over mixed seeds.
  write_probe(write_run(dir, "sac_idm", 1) / "probe.json", 0.1, "0.15", 0.2, 0.2, "0.3", 0.4);
  write_probe(write_run(dir, "sac_idm", 2) / "probe.json", 0.1, "null", 0.2, 0.2, "null", 0.4);
  // Another method whose D2 is below its D1: no gap to share; in actions the held windows are
  // above D2 (0.3 against 0.25 of a 0.05 gap), which splits nothing either.
  write_probe(write_run(dir, "sac_avg_aux", 1) / "probe.json", 0.2, "0.2", 0.1, 0.2, "0.3", 0.25);
  const std::string text = transfer_report_table(runs_in(dir), "probe.json", true);
  const auto rows = testing::markdown_rows(text, "cartpole-swingup");
  ASSERT_EQ(rows.size(), 4u) << text;  // two groups, states and actions
  const auto row = [&](const std::string& method) {
    for (const auto& cells : rows)
      if (cells.at(1) == method) return cells;
    return std::vector<std::string>{};
  };
  const std::vector<std::string> idm = row("sac_idm");
  ASSERT_EQ(idm.size(), 11u) << text;
  EXPECT_EQ(idm[3], "2");
  EXPECT_EQ(idm[5], "0.15 (1)");
  EXPECT_EQ(idm[7], "1.50×");  // held / D1 of the one seed with held windows
  EXPECT_EQ(idm[8], "2.00×");  // both seeds
  EXPECT_EQ(idm[10], "-");
  std::vector<std::vector<std::string>> average;
  for (const auto& cells : rows)
    if (cells.at(1) == "sac_avg_aux") average.push_back(cells);
  ASSERT_EQ(average.size(), 2u) << text;
  EXPECT_EQ(average[0].at(8), "0.50×");
  EXPECT_EQ(average[0].at(10), "-");
  EXPECT_EQ(average[1].at(8), "1.25×");
  EXPECT_EQ(average[1].at(10), "-");
}

TEST(TransferReport, RefusesWhatCannotBeReadNamingIt) {
  const fs::path none = fresh_dir("none");
  write_run(none, "sac_idm", 1);
  EXPECT_NE(testing::usage_error_message([&] { transfer_report_table(runs_in(none), "probe.json", false); })
                .find("no run here has probe.json; `skipframe probe --run DIR --json > DIR/probe.json`"),
            std::string::npos);

  const fs::path scales = fresh_dir("scales");
  write_probe(write_run(scales, "sac_idm", 1) / "probe.json", 0.1, "0.1", 0.2, 0.1, "0.1", 0.2, "samples");
  write_probe(write_run(scales, "sac_idm", 2) / "probe.json", 0.1, "0.1", 0.2, 0.1, "0.1", 0.2, "d2");
  const std::string mixed = testing::usage_error_message([&] { transfer_report_table(runs_in(scales), "probe.json", false); });
  EXPECT_NE(mixed.find("in the samples scale"), std::string::npos) << mixed;
  EXPECT_NE(mixed.find("in the d2 scale"), std::string::npos) << mixed;

  const fs::path bad = fresh_dir("bad");
  const fs::path run = write_run(bad, "sac_idm", 1);
  std::ofstream(run / "probe.json") << R"({"transfer": {"idm": {"d1_state_error": "x"}}})";
  const std::string not_number = testing::usage_error_message([&] { read_probe_transfer(run / "probe.json"); });
  EXPECT_NE(not_number.find("transfer.idm.d1_state_error = \"x\" is not a number"), std::string::npos) << not_number;
  std::ofstream(run / "probe.json") << R"({"candidates": {}})";
  EXPECT_NE(testing::usage_error_message([&] { read_probe_transfer(run / "probe.json"); }).find("it has no transfer"), std::string::npos);
  std::ofstream(run / "probe.json") << "{";
  EXPECT_NE(testing::usage_error_message([&] { read_probe_transfer(run / "probe.json"); }).find("is not valid JSON"), std::string::npos);

  // An agent without an IDM has nothing to transfer.
  std::ofstream(run / "probe.json") << R"({"transfer": null})";
  EXPECT_NE(transfer_report_table(runs_in(bad), "probe.json", false).find("no label to transfer in the 1 files read"),
            std::string::npos);
}

}  // namespace
}  // namespace skipframe
