// `report --probe --probe-file FILE`: the probe tables read from the probe files kept in the run
// directories, on hand-made runs whose numbers make the means easy to check.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "experiments/report/probe_report.h"
#include "tests/report_test_support.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::CapturedWarnings;
using testing::write_run;

fs::path fresh_dir(const std::string& name) { return testing::fresh_directory("skipframe_probe_file_" + name); }

std::vector<CurveGroup> runs_in(const fs::path& dir) { return group_runs(load_runs({dir})); }

// A probe file of one checkpoint at env step 1000: hold's and the oracle's policy distances and
// state errors, the recorded sequence switching (no policy distance), and the d1 view's recorded.
void write_probe(const fs::path& file, double hold_policy, double oracle_policy, double hold_state,
                 const std::string& scale = "samples") {
  std::ofstream(file) << fmt::format(
      R"({{"samples": 64, "scale": "{}", "env_steps": 1000, "transfer": null,
      "candidates": {{"recorded": {{"state_error": 0, "policy_distance": null}},
                     "hold": {{"state_error": {}, "policy_distance": {}}},
                     "oracle": {{"state_error": 0.01, "policy_distance": {}}}, "idm": null}},
      "d1": {{"recorded": {{"state_error": 0, "policy_distance": 0.5}}}}}})",
      scale, hold_state, hold_policy, oracle_policy);
}

// The cell of `header`'s column in `row`, found through `headers` (the table's header row).
std::string cell(const std::vector<std::string>& headers, const std::vector<std::string>& row,
                 const std::string& header) {
  const auto at = std::find(headers.begin(), headers.end(), header);
  return at == headers.end() ? "(no column " + header + ")" : row.at(static_cast<std::size_t>(at - headers.begin()));
}

TEST(ProbeFileReport, MeansOverTheSeedsFilesAtTheirEnvStep) {
  const fs::path dir = fresh_dir("means");
  // hold 0.4 and 0.6 from the policy (mean 0.5, std 0.1); the oracle 0.3 and 0.3.
  write_probe(write_run(dir, "sac_oracle", 1) / "probe.json", 0.4, 0.3, 0.2);
  write_probe(write_run(dir, "sac_oracle", 2) / "probe.json", 0.6, 0.3, 0.4);
  write_run(dir, "sac_oracle", 3);  // not probed: left out of its row, and said
  write_run(dir, "sac_avg", 1);     // no seed probed: left out of the tables, and said
  CapturedWarnings warnings;
  const std::string text = probe_report_table(runs_in(dir), {}, true, {"policy_distance", "state_error"}, "probe.json");
  EXPECT_NE(warnings.text().find("sac_oracle on cartpole-swingup: seed 3 has no probe.json, left out"),
            std::string::npos)
      << warnings.text();
  EXPECT_NE(warnings.text().find("sac_avg on cartpole-swingup: seed 1 has no probe.json, left out of the tables"),
            std::string::npos)
      << warnings.text();
  const auto headers = testing::markdown_rows(text, "task");
  const auto rows = testing::markdown_rows(text, "cartpole-swingup");
  ASSERT_EQ(headers.size(), 2u) << text;  // D2's table and the d1 view's
  ASSERT_EQ(rows.size(), 2u) << text;     // sac_oracle alone, at the files' env step only
  EXPECT_EQ(rows[0].at(1), "sac_oracle");
  EXPECT_EQ(rows[0].at(2), "1k");
  // Seed 3 has no file: two of the three seeds count.
  EXPECT_EQ(cell(headers[0], rows[0], "hold (policy)"), "0.5 ± 0.1 (2/3)") << text;
  EXPECT_EQ(cell(headers[0], rows[0], "oracle (policy)"), "0.3 ± 0 (2/3)") << text;
  EXPECT_EQ(cell(headers[0], rows[0], "recorded (policy)"), "-") << text;
  EXPECT_EQ(cell(headers[0], rows[0], "hold (state)"), "0.3 ± 0.1 (2/3)") << text;
  EXPECT_EQ(cell(headers[0], rows[0], "idm (state)"), "-") << text;
  EXPECT_EQ(cell(headers[1], rows[1], "recorded (policy)"), "0.5 ± 0 (2/3)") << text;
  EXPECT_NE(text.find("each seed's probe in its probe.json"), std::string::npos) << text;
  EXPECT_NE(text.find("probe --scale samples"), std::string::npos) << text;
  EXPECT_NE(text.find("policy_distance, each candidate's action against the policy's mean action"),
            std::string::npos)
      << text;
  // A file is one checkpoint's probe: its rows are at the files' env steps, whatever steps are asked.
  const auto asked = testing::markdown_rows(
      probe_report_table(runs_in(dir), {2000}, true, {"policy_distance"}, "probe.json"), "cartpole-swingup");
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[0].at(2), "1k");
}

TEST(ProbeFileReport, FilesWithoutTheD1ViewOrTheTransferAreRead) {
  // A file from before the d1 view and the transfer (`probe --no-best` still writes a null transfer).
  const fs::path dir = fresh_dir("older");
  std::ofstream(write_run(dir, "sac_avg", 1) / "probe.json")
      << R"({"samples": 64, "scale": "d2", "env_steps": 1000, "candidates": {"hold": {"state_error": 0.25}}})";
  const std::string text = probe_report_table(runs_in(dir), {}, true, {}, "probe.json");
  const auto rows = testing::markdown_rows(text, "cartpole-swingup");
  ASSERT_EQ(rows.size(), 1u) << text;  // no d1 table
  const auto headers = testing::markdown_rows(text, "task");
  ASSERT_EQ(headers.size(), 1u) << text;
  EXPECT_EQ(cell(headers[0], rows[0], "hold"), "0.25 ± 0 (1)") << text;
  EXPECT_EQ(cell(headers[0], rows[0], "average"), "-") << text;
  EXPECT_NE(text.find("probe --scale d2"), std::string::npos) << text;
}

TEST(ProbeFileReport, RefusesWhatCannotBeReadNamingIt) {
  const fs::path none = fresh_dir("none");
  write_run(none, "sac_oracle", 1);
  EXPECT_NE(testing::usage_error_message([&] { probe_report_table(runs_in(none), {}, false, {}, "probe.json"); })
                .find("--probe-file probe.json: no run here has it"),
            std::string::npos);
  EXPECT_NE(testing::usage_error_message([&] { probe_report_table(runs_in(none), {}, false, {}, "a/probe.json"); })
                .find("--probe-file a/probe.json: allowed: a file name (no folder)"),
            std::string::npos);
  // The trainer logs no policy distance: train.csv's probes are told where it is.
  EXPECT_NE(testing::usage_error_message([&] { probe_report_table(runs_in(none), {1000}, false, {"policy_distance"}); })
                .find("it is in the files of `skipframe probe --run DIR --json > DIR/FILE`, read with --probe-file"),
            std::string::npos);

  // An --every-evaluation file holds many evaluations' probes, not one checkpoint's.
  const fs::path every = fresh_dir("every");
  std::ofstream(write_run(every, "sac_oracle", 1) / "probe.json")
      << R"({"run": "r", "task": "cartpole-swingup", "method": "sac_oracle", "obs": "states", "seed": 1,
      "scale": "samples", "logged_scale": "samples", "evaluations": [{}, {}]})";
  const std::string many =
      testing::usage_error_message([&] { probe_report_table(runs_in(every), {}, false, {}, "probe.json"); });
  EXPECT_NE(many.find("probe.json: it holds the probes of 2 evaluations (`skipframe probe --every-evaluation`)"),
            std::string::npos)
      << many;
  // And a file without candidates is not a probe file.
  const fs::path empty = fresh_dir("empty");
  std::ofstream(write_run(empty, "sac_oracle", 1) / "probe.json") << R"({"scale": "samples", "env_steps": 1000})";
  const std::string no_candidates =
      testing::usage_error_message([&] { probe_report_table(runs_in(empty), {}, false, {}, "probe.json"); });
  EXPECT_NE(no_candidates.find("probe.json: candidates = (missing); allowed: an object"), std::string::npos)
      << no_candidates;

  // A measure that is not a number.
  const fs::path text_value = fresh_dir("text_value");
  std::ofstream(write_run(text_value, "sac_oracle", 1) / "probe.json")
      << R"({"scale": "samples", "samples": 64, "env_steps": 1000, "transfer": null,
      "candidates": {"hold": {"state_error": "0.2"}}})";
  const std::string not_number =
      testing::usage_error_message([&] { probe_report_table(runs_in(text_value), {}, false, {}, "probe.json"); });
  EXPECT_NE(not_number.find("candidates.hold.state_error = \"0.2\"; allowed: a number, or null"), std::string::npos)
      << not_number;

  // One group's seeds probed in two scales would mix two measures.
  const fs::path scales = fresh_dir("scales");
  write_probe(write_run(scales, "sac_oracle", 1) / "probe.json", 0.4, 0.3, 0.2, "samples");
  write_probe(write_run(scales, "sac_oracle", 2) / "probe.json", 0.4, 0.3, 0.2, "d2");
  const std::string mixed =
      testing::usage_error_message([&] { probe_report_table(runs_in(scales), {}, false, {}, "probe.json"); });
  EXPECT_NE(mixed.find("different scales"), std::string::npos) << mixed;

  // A file copied in from another run is refused, not counted as this run's seed.
  const fs::path copied = fresh_dir("copied");
  std::ofstream(write_run(copied, "sac_oracle", 1) / "probe.json")
      << R"({"samples": 64, "scale": "samples", "env_steps": 1000, "method": "sac_avg", "transfer": null,
      "candidates": {}})";
  const std::string other =
      testing::usage_error_message([&] { probe_report_table(runs_in(copied), {}, false, {}, "probe.json"); });
  EXPECT_NE(other.find("method = sac_avg, but it lies in a run of method sac_oracle"), std::string::npos) << other;
}

}  // namespace
}  // namespace skipframe
