// `report --transfer FILE`: the probe files' D1-to-D2 measures, by task, method and label, on
// hand-made run directories whose numbers make the means, ratios and shares easy to check.
#include "experiments/report/transfer_report.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "tests/report_test_support.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::CapturedWarnings;
using testing::write_run;

fs::path fresh_dir(const std::string& name) { return testing::fresh_directory("skipframe_transfer_" + name); }


// The probe file's transfer of one label; held_state "null" for none measured.
void write_probe(const fs::path& file, double d1_state, const std::string& held_state, double d2_state,
                 double d1_action, const std::string& held_action, double d2_action,
                 const std::string& scale = "samples") {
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
  write_run(dir, "sac_avg_aux", 3);  // not probed: left out, and said
  CapturedWarnings warnings;
  const std::string text = transfer_report_table(runs_in(dir), "probe.json", true);
  EXPECT_NE(warnings.text().find("sac_avg_aux on cartpole-swingup: seed 3 has no probe.json, left out"),
            std::string::npos)
      << warnings.text();
  const auto rows = testing::markdown_rows(text, "cartpole-swingup");
  ASSERT_EQ(rows.size(), 2u) << text;
  const std::vector<std::string> states = {
      "cartpole-swingup", "sac_avg_aux",     "idm", "2", "0.15", "0.17", "0.35", "1.10-1.20×", "2.00-2.50×",
      "1.67-2.27×",       "90% (80% to 93%)"};
  EXPECT_EQ(rows[0], states) << text;
  // Actions: means 0.4, 0.45, 0.5; the held windows take 0.05 of the 0.1 gap.
  const std::vector<std::string> actions = {
      "cartpole-swingup", "sac_avg_aux",     "idm", "2", "0.4", "0.45", "0.5", "1.00-1.33×", "1.20-1.33×",
      "1.00-1.20×",       "50% (0% to 100%)"};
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
  EXPECT_EQ(idm[7], "1.50× (1)");  // held / D1 of the one seed with held windows, counted
  EXPECT_EQ(idm[8], "2.00×");      // both seeds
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

TEST(TransferReport, AnExactLabelHasNoRatioAndLabelsComeSortedByName) {
  const fs::path dir = fresh_dir("exact");
  // Seed 1 labels D1 exactly (0): no ratio over it, so the ranges are seed 2's alone, counted.
  write_probe(write_run(dir, "sac_idm", 1) / "probe.json", 0.0, "0.1", 0.2, 0.0, "0.1", 0.2);
  write_probe(write_run(dir, "sac_idm", 2) / "probe.json", 0.1, "0.1", 0.3, 0.1, "0.1", 0.3);
  const std::string text = transfer_report_table(runs_in(dir), "probe.json", true);
  const auto rows = testing::markdown_rows(text, "cartpole-swingup");
  ASSERT_EQ(rows.size(), 2u) << text;
  EXPECT_EQ(rows[0].at(7), "1.00× (1)") << text;   // held / D1
  EXPECT_EQ(rows[0].at(8), "3.00× (1)") << text;   // D2 / D1
  EXPECT_EQ(rows[0].at(9), "2.00-3.00×") << text;  // D2 / held: both seeds

  const fs::path labels = fresh_dir("labels");
  std::ofstream(write_run(labels, "sac_idm", 1) / "probe.json")
      << R"({"samples": 8, "scale": "samples", "env_steps": 600, "transfer": {
      "zeta": {"d1_state_error": 1, "d2_state_from_best": 2, "d1_action_error": 1, "d2_action_from_best": 2},
      "alpha": {"d1_state_error": 1, "d2_state_from_best": 3, "d1_action_error": 1, "d2_action_from_best": 3}}})";
  const auto sorted =
      testing::markdown_rows(transfer_report_table(runs_in(labels), "probe.json", true), "cartpole-swingup");
  ASSERT_EQ(sorted.size(), 4u);
  EXPECT_EQ(sorted[0].at(2), "alpha");
  EXPECT_EQ(sorted[0].at(5), "-") << "a file from before the held windows has none";
  EXPECT_EQ(sorted[1].at(2), "zeta");
}

TEST(TransferReport, SeedsMustBeProbedAlikeAndInTheirOwnRun) {
  const fs::path steps = fresh_dir("steps");
  write_probe(write_run(steps, "sac_idm", 1) / "probe.json", 0.1, "0.1", 0.2, 0.1, "0.1", 0.2);
  std::ofstream(write_run(steps, "sac_idm", 2) / "probe.json")
      << R"({"samples": 1024, "scale": "samples", "env_steps": 50000, "transfer": null})";
  const std::string mixed_steps =
      testing::usage_error_message([&] { transfer_report_table(runs_in(steps), "probe.json", false); });
  EXPECT_NE(mixed_steps.find("has env_steps 100k"), std::string::npos) << mixed_steps;
  EXPECT_NE(mixed_steps.find("'s 50k; probe every seed alike"), std::string::npos) << mixed_steps;

  const fs::path scales = fresh_dir("scales");
  write_probe(write_run(scales, "sac_idm", 1) / "probe.json", 0.1, "0.1", 0.2, 0.1, "0.1", 0.2, "samples");
  write_probe(write_run(scales, "sac_avg_aux", 1) / "probe.json", 0.1, "0.1", 0.2, 0.1, "0.1", 0.2, "d2");
  const std::string mixed =
      testing::usage_error_message([&] { transfer_report_table(runs_in(scales), "probe.json", false); });
  EXPECT_NE(mixed.find("in the samples scale"), std::string::npos) << mixed;
  EXPECT_NE(mixed.find("in the d2 scale; probe them alike"), std::string::npos) << mixed;

  // A file copied in from another run is refused, not counted as this run's seed.
  const fs::path copied = fresh_dir("copied");
  std::ofstream(write_run(copied, "sac_idm", 1) / "probe.json")
      << R"({"samples": 8, "scale": "samples", "env_steps": 600, "task": "cartpole-swingup", "method": "sac_idm",
      "seed": 7, "transfer": null})";
  const std::string other =
      testing::usage_error_message([&] { transfer_report_table(runs_in(copied), "probe.json", false); });
  EXPECT_NE(other.find("seed = 7, but it lies in a run of seed 1"), std::string::npos) << other;

  // A seed probed without `best` has no transfer: said, and left out of its row.
  const fs::path no_best = fresh_dir("no_best");
  write_probe(write_run(no_best, "sac_idm", 1) / "probe.json", 0.1, "0.1", 0.2, 0.1, "0.1", 0.2);
  std::ofstream(write_run(no_best, "sac_idm", 2) / "probe.json")
      << R"({"samples": 1024, "scale": "samples", "env_steps": 100000, "transfer": null})";
  CapturedWarnings warnings;
  const auto rows =
      testing::markdown_rows(transfer_report_table(runs_in(no_best), "probe.json", true), "cartpole-swingup");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at(3), "1");
  EXPECT_NE(warnings.text().find("the probe.json of seed 2 has no transfer of idm"), std::string::npos)
      << warnings.text();
}

TEST(TransferReport, RefusesWhatCannotBeReadNamingIt) {
  const fs::path none = fresh_dir("none");
  write_run(none, "sac_idm", 1);
  EXPECT_NE(testing::usage_error_message([&] {
              transfer_report_table(runs_in(none), "probe.json", false);
            }).find("--transfer probe.json: no run here has it; `skipframe probe --run DIR --samples 1024 --json > "
                    "DIR/probe.json`"),
            std::string::npos);
  // A name with a folder would read one file for every seed.
  for (const std::string name : {"../probe.json", "/tmp/probe.json", "sub/probe.json", ""}) {
    EXPECT_NE(testing::usage_error_message([&] {
                transfer_report_table(runs_in(none), name, false);
              }).find("allowed: a file name (no folder)"),
              std::string::npos)
        << name;
  }

  const fs::path bad = fresh_dir("bad");
  const fs::path run = write_run(bad, "sac_idm", 1);
  const fs::path file = run / "probe.json";
  const auto refusal = [&](const std::string& json) {
    std::ofstream(file) << json;
    return testing::usage_error_message([&] { read_probe_transfer(file); });
  };
  const std::string header = R"("samples": 8, "scale": "samples", "env_steps": 600)";
  EXPECT_NE(refusal("{" + header + R"(, "transfer": {"idm": {"d1_state_error": "x"}}})")
                .find("transfer.idm.d1_state_error = \"x\"; allowed: a finite number >= 0"),
            std::string::npos);
  EXPECT_NE(refusal("{" + header + R"(, "transfer": {"idm": {"d1_state_error": -0.5}}})")
                .find("transfer.idm.d1_state_error = -0.5; allowed: a finite number >= 0"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"scale": "samples", "env_steps": 600, "transfer": null})")
                .find("samples = (missing); allowed: an integer"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"candidates": {}})").find("it has no transfer; allowed: a file of one checkpoint"),
            std::string::npos);
  EXPECT_NE(refusal("{").find("is not valid JSON"), std::string::npos);

  // An agent without an IDM has nothing to transfer.
  std::ofstream(file) << "{" + header + R"(, "transfer": null})";
  EXPECT_NE(transfer_report_table(runs_in(bad), "probe.json", false).find("no label to transfer in the 1 files read"),
            std::string::npos);
}

}  // namespace
}  // namespace skipframe
