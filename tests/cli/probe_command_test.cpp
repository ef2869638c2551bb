// `skipframe probe --run DIR`, run as a user runs it, on short state runs: the JSON table, the
// IDM candidate only where the agent has one, and a clear refusal for runs it cannot probe.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/trainer/pseudo_action_probe.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "program_runner.h"
#include "tests/checkpoint_relisting.h"
#include "tests/report_test_support.h"

namespace skipframe {
namespace {

using testing::fresh_temp_dir;
using testing::run_skipframe;

// A short state run of cartpole-swingup with small networks; its final checkpoint is probed.
std::string train_short_run(const std::string& name, const std::string& method, const std::string& extra = "",
                            const std::string& task = "cartpole-swingup") {
  const std::string dir = fresh_temp_dir("probe_" + name) + "/run";
  const auto result = run_skipframe("train --task " + task + " --method " + method +
                                    " --obs states --seed 2 --env-steps 600 --out " + dir +
                                    " --set run.eval_every=600 --set run.eval_episodes=1 --set train.seed_agent_steps=16"
                                    " --set train.batch_size=8 --set agent.hidden_dim=32 --set agent.idm_hidden_dim=32 " +
                                    extra);
  EXPECT_EQ(result.exit_status, 0) << result.err;
  return dir;
}

// --as-of-env-step's replayed mean of one candidate against the one train.csv logged, which keeps
// 10 significant digits.
void expect_replays_the_logged_mean(const nlohmann::json& report, const char* name) {
  const double logged = report["logged_state_error"][name].get<double>();
  EXPECT_NEAR(report["candidates"][name]["state_error"].get<double>(), logged, 1e-9 * std::abs(logged) + 1e-300)
      << name;
}

TEST(ProbeCommand, SacIdmRunGivesEveryCandidate) {
  const std::string dir = train_short_run("sac_idm", "sac_idm");
  const auto result = run_skipframe("probe --run " + dir + " --samples 64 --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["samples"], 64);
  EXPECT_EQ(report["method"], "sac_idm");
  EXPECT_EQ(report["env_steps"], 600);
  const auto& candidates = report["candidates"];
  for (const char* name : {"recorded", "idm", "average", "best", "hold", "random"}) {
    ASSERT_TRUE(candidates.contains(name)) << name;
    ASSERT_TRUE(candidates[name].is_object()) << name;
    EXPECT_TRUE(candidates[name]["pixel_error"].is_null()) << name;  // a state run renders nothing
  }
  EXPECT_LT(candidates["recorded"]["state_error"].get<double>(), 1e-5);
  EXPECT_GT(candidates["idm"]["state_error"].get<double>(), 0.0);
  // Each one-action candidate's distance from the policy's mean action; the recorded sequence
  // switches action, so it has none on D2, and one on D1, where it holds one action.
  EXPECT_TRUE(candidates["recorded"]["policy_distance"].is_null()) << candidates["recorded"].dump();
  for (const char* name : {"idm", "average", "best", "hold", "random"}) {
    ASSERT_TRUE(candidates[name]["policy_distance"].is_number()) << name;
    EXPECT_GT(candidates[name]["policy_distance"].get<double>(), 0.0) << name;
    EXPECT_LE(candidates[name]["policy_distance"].get<double>(), 2.0) << name;  // actions lie in [-1, 1]
  }
  for (const char* name : {"recorded", "idm", "random"}) {
    ASSERT_TRUE(report["d1"][name]["policy_distance"].is_number()) << name;
  }
  // The searched constant starts from the average and keeps only improvements.
  EXPECT_LE(candidates["best"]["state_error"].get<double>(), candidates["average"]["state_error"].get<double>());
  EXPECT_GT(candidates["random"]["state_error"].get<double>(), candidates["recorded"]["state_error"].get<double>());
  // The IDM from D1 to D2. Per sample, the distance between idm's and best's reached states is at
  // most the sum of their errors against the recorded end state and at least their difference (the
  // triangle inequality, in one scale), and so are the means.
  ASSERT_TRUE(report["transfer"].is_object()) << report.dump(2);
  const auto& transfer = report["transfer"]["idm"];
  const double idm_error = candidates["idm"]["state_error"].get<double>();
  const double best_error = candidates["best"]["state_error"].get<double>();
  const double from_best = transfer["d2_state_from_best"].get<double>();
  EXPECT_LE(from_best, idm_error + best_error + 1e-12);
  EXPECT_GE(from_best, std::abs(idm_error - best_error) - 1e-12);
  // Measured from best's end state, not the recorded one's (that would give idm's own error back).
  EXPECT_GT(std::abs(from_best - idm_error), 1e-9);
  // On D1 in D2's scale, not the d1 view's own (the two views' samples spread differently).
  EXPECT_GT(std::abs(transfer["d1_state_error"].get<double>() - report["d1"]["idm"]["state_error"].get<double>()), 1e-9);
  for (const char* field : {"d1_state_error", "d2_state_from_best", "d1_action_error", "d2_action_from_best",
                            "held_state_error", "held_action_error"}) {
    ASSERT_TRUE(transfer[field].is_number()) << field;
    EXPECT_GT(transfer[field].get<double>(), 0.0) << field;
    EXPECT_TRUE(std::isfinite(transfer[field].get<double>())) << field;
  }
  // An action is in [-1, 1]: two of them are at most 2 apart.
  EXPECT_LE(transfer["d1_action_error"].get<double>(), 2.0);
  EXPECT_LE(transfer["d2_action_from_best"].get<double>(), 2.0);
  const auto text = run_skipframe("probe --run " + dir + " --samples 64");
  ASSERT_EQ(text.exit_status, 0) << text.err;
  EXPECT_NE(text.out.find("idm from D1 to D2 (states in D2's scale): on D1 "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("idm on held windows"), std::string::npos) << text.out;
  // Without best there is no floor to measure D2 against.
  const auto no_best = run_skipframe("probe --run " + dir + " --samples 64 --no-best --json");
  ASSERT_EQ(no_best.exit_status, 0) << no_best.err;
  EXPECT_TRUE(nlohmann::json::parse(no_best.out)["transfer"].is_null()) << no_best.out;

  // report --transfer reads the probe file kept in the run directory: one seed, its own numbers.
  std::ofstream(dir + "/probe-64.json") << result.out;
  const auto transferred = run_skipframe("report " + dir + " --transfer probe-64.json --markdown");
  ASSERT_EQ(transferred.exit_status, 0) << transferred.err;
  const auto cell = [](const nlohmann::json& value) { return fmt::format("{:.3g}", value.get<double>()); };
  const auto ratio = [&](const char* over, const char* under) {
    return fmt::format("{:.2f}×", transfer[over].get<double>() / transfer[under].get<double>());
  };
  // The states row, then the actions row, cell by cell.
  const auto rows = testing::markdown_rows(transferred.out, "cartpole-swingup");
  ASSERT_EQ(rows.size(), 2u) << transferred.out;
  const std::vector<std::string> states = {"cartpole-swingup", "sac_idm", "idm", "1", cell(transfer["d1_state_error"]),
                                           cell(transfer["held_state_error"]), cell(transfer["d2_state_from_best"]),
                                           ratio("held_state_error", "d1_state_error"),
                                           ratio("d2_state_from_best", "d1_state_error"),
                                           ratio("d2_state_from_best", "held_state_error")};
  for (std::size_t c = 0; c < states.size(); ++c) EXPECT_EQ(rows[0].at(c), states[c]) << c << transferred.out;
  EXPECT_EQ(rows[1].at(4), cell(transfer["d1_action_error"])) << transferred.out;
  EXPECT_EQ(rows[1].at(6), cell(transfer["d2_action_from_best"])) << transferred.out;
  // One checkpoint a file: no env steps to pick; and a file no run has is named.
  EXPECT_EQ(run_skipframe("report " + dir + " --transfer probe-64.json --at 600").exit_status, 2);
  const auto missing = run_skipframe("report " + dir + " --transfer probe-1024.json");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("--transfer probe-1024.json: no run here has it"), std::string::npos) << missing.err;

  // report --probe --probe-file reads the probe file kept in the run: without --at, at its env step.
  const auto from_file = run_skipframe("report " + dir + " --probe --probe-file probe-64.json --probe-error "
                                       "policy_distance,state_error --markdown");
  ASSERT_EQ(from_file.exit_status, 0) << from_file.err;
  const auto headers = testing::markdown_rows(from_file.out, "task");
  const auto file_rows = testing::markdown_rows(from_file.out, "cartpole-swingup");
  ASSERT_EQ(headers.size(), 2u) << from_file.out;  // D2's table and the d1 view's
  ASSERT_EQ(file_rows.size(), 2u) << from_file.out;
  const auto file_cell = [&](std::size_t table, const std::string& header) {
    const auto at = std::find(headers[table].begin(), headers[table].end(), header);
    EXPECT_NE(at, headers[table].end()) << header << "\n" << from_file.out;
    return at == headers[table].end() ? std::string() : file_rows[table].at(at - headers[table].begin());
  };
  const auto seed_cell = [](const nlohmann::json& value) { return fmt::format("{:.3g} ± 0 (1)", value.get<double>()); };
  EXPECT_EQ(file_rows[0].at(2), "600") << from_file.out;
  EXPECT_EQ(file_cell(0, "hold (policy)"), seed_cell(candidates["hold"]["policy_distance"]));
  EXPECT_EQ(file_cell(0, "average (policy)"), seed_cell(candidates["average"]["policy_distance"]));
  EXPECT_EQ(file_cell(0, "recorded (policy)"), "-");
  EXPECT_EQ(file_cell(0, "idm (state)"), seed_cell(candidates["idm"]["state_error"]));
  EXPECT_EQ(file_cell(1, "recorded (policy)"), seed_cell(report["d1"]["recorded"]["policy_distance"]));
  EXPECT_NE(from_file.out.find("each seed's probe in its probe-64.json"), std::string::npos) << from_file.out;
  // The trainer logs no policy distance; a file no run has, a path and a copied file are refused.
  const auto not_logged = run_skipframe("report " + dir + " --probe --probe-error policy_distance");
  EXPECT_EQ(not_logged.exit_status, 2);
  EXPECT_NE(not_logged.err.find("--probe-file FILE"), std::string::npos) << not_logged.err;
  const auto no_file = run_skipframe("report " + dir + " --probe --probe-file probe-1024.json");
  EXPECT_EQ(no_file.exit_status, 2);
  EXPECT_NE(no_file.err.find("--probe-file probe-1024.json: no run here has it"), std::string::npos) << no_file.err;
  const auto with_folder = run_skipframe("report " + dir + " --probe --probe-file " + dir + "/probe-64.json");
  EXPECT_EQ(with_folder.exit_status, 2);
  EXPECT_NE(with_folder.err.find("allowed: a file name (no folder)"), std::string::npos) << with_folder.err;
  {
    nlohmann::json copied = report;
    copied["seed"] = 5;
    std::ofstream(dir + "/probe-copied.json") << copied.dump();
  }
  const auto copied = run_skipframe("report " + dir + " --probe --probe-file probe-copied.json");
  EXPECT_EQ(copied.exit_status, 2);
  EXPECT_NE(copied.err.find("seed = 5, but it lies in a run of seed 2"), std::string::npos) << copied.err;
  EXPECT_EQ(run_skipframe("report " + dir + " --probe-file probe-64.json").exit_status, 2) << "needs --probe";
  // One checkpoint a file: its own env step, no other.
  EXPECT_EQ(run_skipframe("report " + dir + " --probe --probe-file probe-64.json --at 600").exit_status, 2);

  // report --probe: the trainer's probe at its final evaluation (env step 600), one seed; a step
  // the run has not reached has no value.
  const auto probes = run_skipframe("report " + dir + " --probe --at 600,700");
  ASSERT_EQ(probes.exit_status, 0) << probes.err;
  // The D2 table, then the d1 view's.
  const auto d1_at = probes.out.find("On D1 windows");
  ASSERT_NE(d1_at, std::string::npos) << probes.out;
  const auto line_of = [](const std::string& text, const std::string& step) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (line.find("sac_idm") != std::string::npos && line.find(" " + step + " ") != std::string::npos) return line;
    }
    return std::string();
  };
  const std::string at_600 = line_of(probes.out.substr(0, d1_at), "600");
  const std::string at_700 = line_of(probes.out.substr(0, d1_at), "700");
  ASSERT_FALSE(at_600.empty()) << probes.out;
  ASSERT_FALSE(at_700.empty()) << probes.out;
  EXPECT_EQ(std::count(at_600.begin(), at_600.end(), '('), 6) << at_600;  // every candidate, "(1)" seed
  EXPECT_EQ(at_700.find('('), std::string::npos) << at_700;
  // On D1: recorded (exactly 0: the window's own action), idm and random.
  const std::string d1_600 = line_of(probes.out.substr(d1_at), "600");
  EXPECT_EQ(std::count(d1_600.begin(), d1_600.end(), '('), 3) << d1_600;
  EXPECT_NE(d1_600.find(" 0 ± 0 (1) "), std::string::npos) << d1_600;
  EXPECT_NE(probes.out.substr(d1_at).find("recorded  "), std::string::npos) << probes.out;

  // --probe-error picks the errors: a column per candidate and error, in both tables.
  const auto errors = run_skipframe("report " + dir + " --probe --at 600 --probe-error position_error,reward_error");
  ASSERT_EQ(errors.exit_status, 0) << errors.err;
  for (const char* header : {"idm (position)", "idm (reward)", "random (reward)", "best (reward)"}) {
    EXPECT_NE(errors.out.find(header), std::string::npos) << header << "\n" << errors.out;
  }
  EXPECT_EQ(errors.out.find("(state)"), std::string::npos) << errors.out;
  EXPECT_NE(errors.out.find("On D1 windows"), std::string::npos) << errors.out;
  const auto bad_error = run_skipframe("report " + dir + " --probe --probe-error reward");
  EXPECT_EQ(bad_error.exit_status, 2);
  EXPECT_NE(bad_error.err.find("--probe-error reward: not a measure the probe gives; allowed: state_error, "
                               "position_error, velocity_error, reward_error, pixel_error, policy_distance (did you mean "
                               "'reward_error'?)"),
            std::string::npos)
      << bad_error.err;
  EXPECT_EQ(run_skipframe("report " + dir + " --probe-error reward_error").exit_status, 2) << "needs --probe";

  // plot --probe: the trend as a figure; a state run has no pixel errors to draw.
  const std::string png = fresh_temp_dir("probe_plot") + "/probe.png";
  const auto plotted = run_skipframe("plot " + dir + " --probe state_error --out " + png);
  ASSERT_EQ(plotted.exit_status, 0) << plotted.err;
  EXPECT_TRUE(std::filesystem::exists(png));
  // average, idm, best, hold and random on D2; idm (D1) and random (D1).
  EXPECT_NE(plotted.out.find("with 7 candidate curves in all"), std::string::npos) << plotted.out;
  for (const char* kind : {"position_error", "velocity_error", "reward_error"}) {
    const auto other = run_skipframe("plot " + dir + " --probe " + kind + " --out " + png);
    EXPECT_EQ(other.exit_status, 0) << kind << ": " << other.err;
    EXPECT_NE(other.out.find("with 7 candidate curves in all"), std::string::npos) << other.out;
  }
  const auto bad_kind = run_skipframe("plot " + dir + " --probe state --out " + png);
  EXPECT_EQ(bad_kind.exit_status, 2);
  EXPECT_NE(bad_kind.err.find("--probe state: not a measure the probe gives"), std::string::npos) << bad_kind.err;
  const auto no_policy = run_skipframe("plot " + dir + " --probe policy_distance --out " + png);
  EXPECT_EQ(no_policy.exit_status, 2);
  EXPECT_NE(no_policy.err.find("the trainer logs no policy distance"), std::string::npos) << no_policy.err;
  const auto no_pixels = run_skipframe("plot " + dir + " --probe pixel_error --out " + png);
  EXPECT_EQ(no_pixels.exit_status, 2);
  EXPECT_NE(no_pixels.err.find("pixel_error"), std::string::npos) << no_pixels.err;

  // The plain table names every candidate.
  const auto table = run_skipframe("probe --run " + dir + " --samples 16");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  for (const char* name : {"recorded", "idm", "average", "best", "hold", "random"}) {
    EXPECT_NE(table.out.find(name), std::string::npos) << name;
  }
  EXPECT_NE(table.out.find("from policy"), std::string::npos) << table.out;
  // The recorded sequence switches action: no policy distance in its row ("-" after pixel_error's).
  std::istringstream lines(table.out);
  bool recorded_row = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("recorded ", 0) != 0) continue;
    recorded_row = true;
    std::istringstream words(line);
    std::vector<std::string> cells;
    for (std::string word; words >> word && cells.size() < 5;) cells.push_back(word);
    ASSERT_EQ(cells.size(), 5u) << line;
    EXPECT_EQ(cells[4], "-") << line;  // candidate, state_error, median, pixel_error, from policy
  }
  EXPECT_TRUE(recorded_row) << table.out;
}

TEST(ProbeCommand, SacRunNeedsItsSkippedFramesStored) {
  const std::string plain = train_short_run("sac", "sac");
  const auto refused = run_skipframe("probe --run " + plain + " --json");
  EXPECT_EQ(refused.exit_status, 2);
  EXPECT_NE(refused.err.find("buffer.skipped_frames = store"), std::string::npos) << refused.err;

  const std::string stored = train_short_run("sac_stored", "sac", "--set buffer.skipped_frames=store");
  const auto result = run_skipframe("probe --run " + stored + " --samples 32 --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_TRUE(report["candidates"]["idm"].is_null());  // plain SAC carries no IDM
  EXPECT_TRUE(report["candidates"]["average"].is_object());

  // --no-best: no search, and the same draws give every other candidate the same numbers.
  const auto quick = run_skipframe("probe --run " + stored + " --samples 32 --no-best --json");
  ASSERT_EQ(quick.exit_status, 0) << quick.err;
  const auto without = nlohmann::json::parse(quick.out);
  EXPECT_TRUE(report["candidates"]["best"].is_object());
  EXPECT_TRUE(without["candidates"]["best"].is_null());
  for (const char* name : {"recorded", "average", "hold", "random"}) {
    EXPECT_EQ(without["candidates"][name]["state_error"], report["candidates"][name]["state_error"]) << name;
  }
  const auto table = run_skipframe("probe --run " + stored + " --samples 8 --no-best");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  EXPECT_NE(table.out.find("(--no-best)"), std::string::npos) << table.out;
}

// --as-of-env-step (and --every-evaluation, for each logged step): the checkpoint's store and the
// trainer's seed give back train.csv's probe row at an earlier evaluation exactly (cartpole's
// K = 8, so evaluations at 304 and the final 600; the IDM only at the checkpoint's own step,
// since it has trained on after 304).
TEST(ProbeCommand, AsOfEnvStepReproducesTheTrainersProbeRow) {
  const std::string dir = train_short_run("as_of", "sac_idm", "--set run.eval_every=304 --set run.probe_samples=24");
  const auto earlier = run_skipframe("probe --run " + dir + " --as-of-env-step 304 --json");
  ASSERT_EQ(earlier.exit_status, 0) << earlier.err;
  const auto report = nlohmann::json::parse(earlier.out);
  EXPECT_EQ(report["as_of_env_step"], 304);
  EXPECT_EQ(report["env_steps"], 304);
  EXPECT_EQ(report["samples"], 24);
  const auto& logged = report["logged_state_error"];
  for (const char* name : {"recorded", "average", "best", "hold", "random"}) {
    ASSERT_TRUE(logged.contains(name)) << name << " " << report.dump();
    expect_replays_the_logged_mean(report, name);
    const auto& worst = report["candidates"][name]["worst"];
    EXPECT_GE(worst["state_error"].get<double>(), report["candidates"][name]["median_state_error"].get<double>());
    EXPECT_LE(worst["env_step"].get<std::int64_t>(), 300) << name;  // from what D2 held at 300
  }
  EXPECT_TRUE(logged.contains("idm"));
  EXPECT_TRUE(report["candidates"]["idm"].is_null());  // the checkpoint's IDM is the one of step 600
  // And its policy too: no policy distance at an earlier step, one at the checkpoint's.
  EXPECT_TRUE(report["candidates"]["hold"]["policy_distance"].is_null()) << report["candidates"]["hold"].dump();
  EXPECT_TRUE(report["d1"]["recorded"]["policy_distance"].is_null());

  const auto last = run_skipframe("probe --run " + dir + " --as-of-env-step 600 --json");
  ASSERT_EQ(last.exit_status, 0) << last.err;
  const auto final_report = nlohmann::json::parse(last.out);
  const double idm = final_report["logged_state_error"]["idm"].get<double>();
  EXPECT_NEAR(final_report["candidates"]["idm"]["state_error"].get<double>(), idm, 1e-9 * idm);
  EXPECT_TRUE(final_report["candidates"]["hold"]["policy_distance"].is_number());

  // The plain table sets the logged value beside the replayed one.
  const auto table = run_skipframe("probe --run " + dir + " --as-of-env-step 304");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  EXPECT_NE(table.out.find("train.csv"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("not this step's IDM"), std::string::npos) << table.out;

  // --every-evaluation: both evaluations at once, each row the one --as-of-env-step gives.
  const auto every = run_skipframe("probe --run " + dir + " --every-evaluation --json");
  ASSERT_EQ(every.exit_status, 0) << every.err;
  const auto evaluations = nlohmann::json::parse(every.out)["evaluations"];
  ASSERT_EQ(evaluations.size(), 2u) << every.out;
  EXPECT_EQ(evaluations[0]["as_of_env_step"], 304);
  EXPECT_EQ(evaluations[1]["as_of_env_step"], 600);
  EXPECT_EQ(evaluations[0]["candidates"], report["candidates"]);
  EXPECT_EQ(evaluations[1]["candidates"], final_report["candidates"]);
  EXPECT_EQ(evaluations[0]["logged_state_error"], report["logged_state_error"]);
  const auto every_table = run_skipframe("probe --run " + dir + " --every-evaluation");
  ASSERT_EQ(every_table.exit_status, 0) << every_table.err;
  std::istringstream every_lines(every_table.out);
  std::string every_line;
  int step_rows = 0;
  while (std::getline(every_lines, every_line)) {
    const auto first = every_line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    if (every_line.compare(first, 4, "304 ") == 0 || every_line.compare(first, 4, "600 ") == 0) {
      ++step_rows;
      // One "replayed / logged" cell per candidate.
      EXPECT_EQ(std::count(every_line.begin(), every_line.end(), '/'), static_cast<long>(probe_candidate_names().size()))
          << every_line;
    }
  }
  EXPECT_EQ(step_rows, 2) << every_table.out;
  const auto every_with_step = run_skipframe("probe --run " + dir + " --every-evaluation --as-of-env-step 304");
  EXPECT_EQ(every_with_step.exit_status, 2);
  EXPECT_NE(every_with_step.err.find("--every-evaluation"), std::string::npos) << every_with_step.err;

  // A step without a probe names the steps that have one; the option fixes samples and seed.
  const auto unprobed = run_skipframe("probe --run " + dir + " --as-of-env-step 450");
  EXPECT_EQ(unprobed.exit_status, 2);
  EXPECT_NE(unprobed.err.find("304, 600"), std::string::npos) << unprobed.err;
  const auto past = run_skipframe("probe --run " + dir + " --as-of-env-step 700");
  EXPECT_EQ(past.exit_status, 2);
  EXPECT_NE(past.err.find("env step 600"), std::string::npos) << past.err;
  const auto with_seed = run_skipframe("probe --run " + dir + " --as-of-env-step 304 --seed 4");
  EXPECT_EQ(with_seed.exit_status, 2);
  EXPECT_NE(with_seed.err.find("--seed"), std::string::npos) << with_seed.err;

  // Once D2 has been full, what it held earlier may have left it: refused rather than misreported.
  const std::string small = train_short_run("as_of_full", "sac_avg",
                                            "--set run.eval_every=304 --set buffer.d2_capacity=64 --set run.probe_samples=8");
  const auto full = run_skipframe("probe --run " + small + " --as-of-env-step 304");
  EXPECT_EQ(full.exit_status, 2);
  EXPECT_NE(full.err.find("D2 is full"), std::string::npos) << full.err;
  const auto every_full = run_skipframe("probe --run " + small + " --every-evaluation");
  EXPECT_EQ(every_full.exit_status, 2);
  EXPECT_NE(every_full.err.find("--every-evaluation (env step 304)"), std::string::npos) << every_full.err;
  EXPECT_NE(every_full.err.find("D2 is full"), std::string::npos) << every_full.err;
}

// A run trained without the best search logged no best; --as-of-env-step follows the run's setting
// rather than spending most of its time on a number train.csv cannot be compared with.
TEST(ProbeCommand, AsOfEnvStepFollowsTheRunsProbeBestSetting) {
  const std::string dir =
      train_short_run("as_of_no_best", "sac_avg", "--set run.probe_best=false --set run.probe_samples=16");
  const auto again = run_skipframe("probe --run " + dir + " --as-of-env-step 600 --json");
  ASSERT_EQ(again.exit_status, 0) << again.err;
  const auto report = nlohmann::json::parse(again.out);
  EXPECT_TRUE(report["candidates"]["best"].is_null()) << report.dump();
  EXPECT_FALSE(report["logged_state_error"].contains("best")) << report.dump();
  for (const char* name : {"recorded", "average", "hold", "random"}) expect_replays_the_logged_mean(report, name);
  const auto table = run_skipframe("probe --run " + dir + " --as-of-env-step 600");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  EXPECT_NE(table.out.find("(run.probe_best = false)"), std::string::npos) << table.out;
  // The run's own checkpoint, probed afresh, still searches best unless told not to.
  const auto fresh = run_skipframe("probe --run " + dir + " --samples 8 --json");
  ASSERT_EQ(fresh.exit_status, 0) << fresh.err;
  EXPECT_TRUE(nlohmann::json::parse(fresh.out)["candidates"]["best"].is_object());
}

// A run that logs with run.probe_scale = "d2" is probed again the same way by default; --scale
// scores the same draws the other way, and the table then names train.csv's scale.
TEST(ProbeCommand, ScaleFollowsTheRunUnlessGiven) {
  const std::string dir = train_short_run("scale_d2", "sac_avg",
                                          "--set run.probe_scale=d2 --set run.probe_best=false --set run.probe_samples=16");
  const auto again = run_skipframe("probe --run " + dir + " --as-of-env-step 600 --json");
  ASSERT_EQ(again.exit_status, 0) << again.err;
  const auto report = nlohmann::json::parse(again.out);
  EXPECT_EQ(report["scale"], "d2");
  EXPECT_EQ(report["logged_scale"], "d2");
  for (const char* name : {"recorded", "average", "hold", "random"}) expect_replays_the_logged_mean(report, name);

  const auto other = run_skipframe("probe --run " + dir + " --as-of-env-step 600 --scale samples --json");
  ASSERT_EQ(other.exit_status, 0) << other.err;
  const auto by_samples = nlohmann::json::parse(other.out);
  EXPECT_EQ(by_samples["scale"], "samples");
  EXPECT_EQ(by_samples["logged_scale"], "d2");
  // The same draws, scored the other way.
  EXPECT_EQ(by_samples["samples"], report["samples"]);
  EXPECT_EQ(by_samples["candidates"]["recorded"]["state_error"].get<double>(), 0.0);
  EXPECT_NE(by_samples["candidates"]["random"]["state_error"].get<double>(),
            report["candidates"]["random"]["state_error"].get<double>());
  const auto table = run_skipframe("probe --run " + dir + " --as-of-env-step 600 --scale samples");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  EXPECT_NE(table.out.find("train.csv (d2)"), std::string::npos) << table.out;

  // report --probe names the scale; seeds of one group logged two ways are not averaged together,
  // and groups that differ in it get a scale column.
  const std::string by_samples_run =
      train_short_run("scale_samples", "sac_avg", "--set run.probe_best=false --set run.probe_samples=16");
  const auto mixed = run_skipframe("report " + dir + " " + by_samples_run + " --probe --at 600");
  EXPECT_EQ(mixed.exit_status, 2) << mixed.out;
  EXPECT_NE(mixed.err.find("different scales"), std::string::npos) << mixed.err;
  EXPECT_NE(mixed.err.find(by_samples_run), std::string::npos) << mixed.err;
  const auto mixed_plot = run_skipframe("plot " + dir + " " + by_samples_run + " --probe state_error --out " +
                                        fresh_temp_dir("probe_scale_plot") + "/probe.png");
  EXPECT_EQ(mixed_plot.exit_status, 2) << mixed_plot.out;
  EXPECT_NE(mixed_plot.err.find("different scales"), std::string::npos) << mixed_plot.err;
  const auto alone = run_skipframe("report " + dir + " --probe --at 600");
  ASSERT_EQ(alone.exit_status, 0) << alone.err;
  EXPECT_NE(alone.out.find("run.probe_scale = d2"), std::string::npos) << alone.out;
  const std::string other_method = train_short_run(
      "scale_sac", "sac", "--set run.probe_best=false --set run.probe_samples=16 --set buffer.skipped_frames=store");
  const auto two_groups = run_skipframe("report " + dir + " " + other_method + " --probe --at 600");
  ASSERT_EQ(two_groups.exit_status, 0) << two_groups.err;
  std::istringstream lines(two_groups.out);
  std::string line, header, sac_row, sac_avg_row;
  while (std::getline(lines, line)) {
    if (header.empty() && line.find("env step") != std::string::npos) header = line;
    if (line.find(" sac_avg ") != std::string::npos) sac_avg_row = line;
    else if (line.find(" sac ") != std::string::npos) sac_row = line;
  }
  EXPECT_NE(header.find("scale"), std::string::npos) << two_groups.out;
  EXPECT_NE(sac_avg_row.find(" d2 "), std::string::npos) << two_groups.out;
  EXPECT_NE(sac_row.find(" samples "), std::string::npos) << two_groups.out;

  const auto bad = run_skipframe("probe --run " + dir + " --scale median");
  EXPECT_EQ(bad.exit_status, 2) << bad.out;
  EXPECT_NE(bad.err.find("--scale"), std::string::npos) << bad.err;
  const auto bad_setting = run_skipframe("train --task cartpole-swingup --method sac --obs states --env-steps 10 --out " +
                                         fresh_temp_dir("probe_bad_scale") + "/run --set run.probe_scale=median");
  EXPECT_EQ(bad_setting.exit_status, 2);
  EXPECT_NE(bad_setting.err.find("run.probe_scale"), std::string::npos) << bad_setting.err;
  EXPECT_NE(bad_setting.err.find("median"), std::string::npos) << bad_setting.err;
  EXPECT_NE(bad_setting.err.find("d2"), std::string::npos) << bad_setting.err;
}

// Rewrites a run's checkpointed replay store as a binary that kept no episode model values with the
// simulator states wrote it (buffers/replay_store_file.cpp's format): physics_state_dim `dropped`
// smaller, and every state without its last `dropped` values. The manifest then lists the new file.
void drop_episode_model_from_store(const std::string& run, int dropped) {
  const std::filesystem::path file = std::filesystem::path(run) / "checkpoint" / "replay.bin";
  const std::string bytes = testing::slurp(file);
  std::size_t at = 0;
  const auto read_int = [&](std::size_t size) {
    std::int64_t value = 0;
    std::memcpy(&value, bytes.data() + at, size);  // little-endian, as the store writes
    at += size;
    return value;
  };
  const std::int64_t tag_bytes = read_int(8);
  at += tag_bytes;  // the tag
  ASSERT_EQ(read_int(4), 3);   // format version
  ASSERT_EQ(read_int(4), 14);  // options
  const std::size_t dim_at = at + 8 * 12;  // physics_state_dim, the 13th option
  at = dim_at;
  const std::int64_t dim = read_int(8);
  ASSERT_GT(dim, dropped);
  at = dim_at + 16;                  // past it and stored_labels
  at += 8 + 1 + 8 + 8 + 4 + 8;       // env steps, the open episode's cursor
  const std::int64_t rewards = read_int(4);
  at += 8 * rewards;                 // its awaiting window's rewards
  for (std::int64_t record : {40, 40, 4}) {  // D1 and D2 (transitions), the actions (floats)
    read_int(8);                     // the first id
    const std::int64_t entries = read_int(8);
    at += record * entries;
  }
  const std::size_t ring_at = at;
  const std::int64_t begin = read_int(8), count = read_int(8);
  ASSERT_EQ(begin % dim, 0);
  ASSERT_EQ(count % dim, 0);
  const std::int64_t kept = dim - dropped;
  std::string out = bytes.substr(0, dim_at);
  const auto write_int = [&out](std::int64_t value) { out.append(reinterpret_cast<const char*>(&value), 8); };
  write_int(kept);
  out += bytes.substr(dim_at + 8, ring_at - dim_at - 8);
  write_int(begin / dim * kept);
  write_int(count / dim * kept);
  for (std::int64_t state = 0; state < count / dim; ++state) out += bytes.substr(at + 8 * state * dim, 8 * kept);
  out += bytes.substr(at + 8 * count);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << out;
  testing::relist_checkpoint_file(run, "replay.bin");
}

// A reacher-easy run saved before its target was kept with the simulator states: the probe
// completes each state with the target its frame's observation reveals (to float32 precision), so
// it gives the numbers of the run as saved today: the state errors exactly (the target, with
// contacts off, moves nothing), the rewards and the held windows (the IDM's input there is an
// observation the probe computes, which holds the target) to rounding. Resuming it is refused.
TEST(ProbeCommand, ReacherRunWithoutItsTargetsIsCompletedFromItsObservations) {
  const std::string dir = train_short_run("reacher_older", "sac_avg_aux", "", "reacher-easy");
  const auto today = run_skipframe("probe --run " + dir + " --samples 32 --json");
  ASSERT_EQ(today.exit_status, 0) << today.err;
  ASSERT_NO_FATAL_FAILURE(drop_episode_model_from_store(dir, 3));  // the target's size, x and y
  const auto older = run_skipframe("probe --run " + dir + " --samples 32 --json");
  ASSERT_EQ(older.exit_status, 0) << older.err;
  EXPECT_NE(older.err.find("without the 3 model values"), std::string::npos) << older.err;
  EXPECT_NE(older.err.find("its frame's observation reveals"), std::string::npos) << older.err;
  const auto now_report = nlohmann::json::parse(today.out);
  const auto old_report = nlohmann::json::parse(older.out);
  const auto near = [](const nlohmann::json& got, const nlohmann::json& expected) {
    return std::abs(got.get<double>() - expected.get<double>()) <= 1e-6 + 1e-3 * std::abs(expected.get<double>());
  };
  int compared = 0;
  for (const char* view : {"candidates", "d1"}) {
    for (const auto& [name, expected] : now_report[view].items()) {
      if (expected.is_null()) continue;
      const auto& got = old_report[view][name];
      // The IDM reads the stored observations here, not the completed states.
      for (const char* field : {"state_error", "median_state_error", "position_error", "velocity_error"}) {
        EXPECT_EQ(got[field], expected[field]) << view << " " << name << " " << field;
      }
      ASSERT_TRUE(got["reward_error"].is_number()) << view << " " << name;
      EXPECT_TRUE(near(got["reward_error"], expected["reward_error"])) << view << " " << name;
      ++compared;
    }
  }
  EXPECT_GE(compared, 8);  // recorded, idm, average, best, hold, random; recorded, idm, random on D1
  EXPECT_EQ(old_report["candidates"]["recorded"]["state_error"].get<double>(), 0.0);
  for (const char* field : {"d1_state_error", "d2_state_from_best", "d1_action_error", "d2_action_from_best"}) {
    EXPECT_EQ(old_report["transfer"]["idm"][field], now_report["transfer"]["idm"][field]) << field;
  }
  for (const char* field : {"held_state_error", "held_action_error"}) {
    ASSERT_TRUE(old_report["transfer"]["idm"][field].is_number()) << field;
    EXPECT_TRUE(near(old_report["transfer"]["idm"][field], now_report["transfer"]["idm"][field])) << field;
  }
  std::filesystem::remove(std::filesystem::path(dir) / "summary.json");  // else there is nothing to resume
  const auto resumed = run_skipframe("train --resume " + dir);
  EXPECT_EQ(resumed.exit_status, 2);
  EXPECT_NE(resumed.err.find("physics_state_dim"), std::string::npos) << resumed.err;
}

TEST(ProbeCommand, BadInputIsRefusedNamingIt) {
  const auto missing = run_skipframe("probe --run /nonexistent/run");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/run"), std::string::npos);
  const std::string empty = fresh_temp_dir("probe_empty");
  const auto no_checkpoint = run_skipframe("probe --run " + empty);
  EXPECT_EQ(no_checkpoint.exit_status, 2);
  EXPECT_NE(no_checkpoint.err.find("no checkpoint"), std::string::npos) << no_checkpoint.err;
  const std::string dir = train_short_run("bad_samples", "sac_avg");
  const auto bad = run_skipframe("probe --run " + dir + " --samples 0");
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.err.find("--samples"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace skipframe
