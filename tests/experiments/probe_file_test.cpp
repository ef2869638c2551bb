// The walk over the run groups' probe files that `report --transfer` and `report --probe
// --probe-file` share: which seeds it reads, in which order, what it says of the others, and what
// it refuses.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "experiments/report/probe_file.h"
#include "tests/report_test_support.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::CapturedWarnings;
using testing::usage_error_message;
using testing::write_run;

std::vector<CurveGroup> runs_in(const fs::path& dir) { return group_runs(load_runs({dir})); }

void write_header(const fs::path& file, long long seed) {
  std::ofstream(file) << nlohmann::json{{"scale", "samples"}, {"samples", 64},   {"env_steps", 1000},
                                        {"task", "cartpole-swingup"}, {"seed", seed}}
                             .dump();
}

// Reads a header with read_probe_header, noting each (group's method, seed) it was asked for.
ReadProbeFile noting(const std::vector<CurveGroup>& runs, std::vector<std::pair<std::string, long long>>& read) {
  return [&runs, &read](std::size_t g, std::size_t s, const fs::path& file) {
    read.emplace_back(runs[g].method, runs[g].seeds[s].seed);
    std::ifstream in(file);
    return read_probe_header(nlohmann::json::parse(in), file);
  };
}

TEST(ProbeFileWalk, ReadsTheSeedsThatHaveTheFileAndNamesTheOthers) {
  const fs::path dir = testing::fresh_directory("skipframe_probe_file_walk");
  write_header(write_run(dir, "sac_avg", 2) / "probe.json", 2);
  write_run(dir, "sac_avg", 1);  // no file: named, its group kept
  write_header(write_run(dir, "sac_avg", 3) / "probe.json", 3);
  write_run(dir, "sac", 1);  // no seed has one: named, its group left out
  std::vector<CurveGroup> runs = runs_in(dir);
  CurveGroup peer = runs.front();  // a peer's curve is not a run: its seeds' folders are not looked in
  peer.reference = true;
  peer.method = peer.label = "peer";
  for (SeedCurve& seed : peer.seeds) seed.source = (dir / "cartpole-swingup__sac_avg__s2").string();
  runs.insert(runs.begin(), peer);
  std::vector<std::pair<std::string, long long>> read;
  CapturedWarnings warnings;
  const std::vector<std::size_t> probed = walk_probe_files(runs, "probe.json", "--opt", noting(runs, read));
  ASSERT_EQ(probed.size(), 1u);
  EXPECT_EQ(runs[probed[0]].method, "sac_avg");
  const std::vector<std::pair<std::string, long long>> expected = {{"sac_avg", 2}, {"sac_avg", 3}};
  EXPECT_EQ(read, expected);
  EXPECT_NE(warnings.text().find("sac_avg on cartpole-swingup: seed 1 has no probe.json, left out\n"), std::string::npos)
      << warnings.text();
  EXPECT_NE(warnings.text().find("sac on cartpole-swingup: seed 1 has no probe.json, left out of the tables"),
            std::string::npos)
      << warnings.text();
}

TEST(ProbeFileWalk, RefusesNoFileAFolderAndAnotherRunsFile) {
  const fs::path dir = testing::fresh_directory("skipframe_probe_file_walk_refusals");
  const fs::path run = write_run(dir, "sac_avg", 1);
  const std::vector<CurveGroup> runs = runs_in(dir);
  std::vector<std::pair<std::string, long long>> read;
  EXPECT_NE(usage_error_message([&] { walk_probe_files(runs, "probe.json", "--opt", noting(runs, read)); })
                .find("--opt probe.json: no run here has it; `skipframe probe --run DIR --samples 1024 --json > "
                      "DIR/probe.json`"),
            std::string::npos);
  EXPECT_NE(usage_error_message([&] { walk_probe_files(runs, "sub/probe.json", "--opt", noting(runs, read)); })
                .find("--opt sub/probe.json: allowed: a file name (no folder)"),
            std::string::npos);
  write_header(run / "probe.json", 4);  // seed 4's file in seed 1's run
  EXPECT_NE(usage_error_message([&] { walk_probe_files(runs, "probe.json", "--opt", noting(runs, read)); })
                .find("seed = 4, but it lies in a run of seed 1"),
            std::string::npos);
  EXPECT_TRUE(read.size() == 1u && read[0].second == 1) << read.size();  // the run's own file was read first
}

}  // namespace
}  // namespace skipframe
