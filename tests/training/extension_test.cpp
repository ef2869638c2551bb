// The extension user stories, end to end through the real program (skipframe_main, in this
// process so that this file's own registration is linked in):
//   - a relabeler written here, registered with one line, trains through `train`, and shows up in
//     train.csv with its own metric, in `report` and `plot` under its own name, and in `probe`;
//   - the shipped drq and drq_idm agents from states and pixels, and the cutout augmentation, do
//     the same;
//   - a relabeler paired with an agent that cannot serve it fails when the method is built,
//     before any env step, with one line naming both.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "agents/api/relabeler_registry.h"
#include "core/util/csv_table.h"
#include "experiments/cli/program.h"
#include "run_fixtures.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

// ---- the test's own relabeler: the midpoint of the window's two actions, whatever l is ----
class MidpointRelabeler : public Relabeler {
 public:
  std::string name() const override { return "midpoint"; }
  RelabelerNeeds needs() const override {
    RelabelerNeeds needs;
    needs.skipped_frames = true;
    return needs;
  }
  void bind(Agent& agent, const std::string&) override { set_agent(agent); }
  void label(TransitionBatch& skipped) override {
    skipped.actions.resize(skipped.window_first_actions.size());
    for (std::size_t i = 0; i < skipped.actions.size(); ++i) {
      skipped.actions[i] = 0.5f * (skipped.window_first_actions[i] + skipped.window_second_actions[i]);
    }
  }
  Metrics update_critic_on_skipped(TransitionBatch& skipped) override {
    Metrics metrics = Relabeler::update_critic_on_skipped(skipped);
    if (!metrics.empty()) {
      double total = 0.0;
      for (const float a : skipped.actions) total += std::abs(a);
      metrics["midpoint_label_magnitude"] = total / static_cast<double>(skipped.actions.size());
    }
    return metrics;
  }
  std::vector<std::string> metric_names() const override { return {"midpoint_label_magnitude"}; }
};

// The one registration line.
const RelabelerRegistration midpoint{"midpoint", [](const RelabelerSettings&) { return std::make_unique<MidpointRelabeler>(); }};

// The program's exit status and what it printed on stdout.
struct ProgramResult {
  int status = 0;
  std::string out;
};

ProgramResult run_program(const std::vector<std::string>& arguments) {
  std::vector<const char*> argv = {"skipframe"};
  for (const std::string& argument : arguments) argv.push_back(argument.c_str());
  ::testing::internal::CaptureStdout();
  const int status = skipframe_main(static_cast<int>(argv.size()), argv.data());
  return {status, ::testing::internal::GetCapturedStdout()};
}

// A few hundred env steps of cartpole with small networks, one eval episode, and skipped frames
// stored for every method so that `probe` can replay them.
std::vector<std::string> tiny_train(const std::string& method, const std::string& obs, const fs::path& out) {
  std::vector<std::string> args = {"train",      "--task",       "cartpole-swingup", "--method",     method,
                                   "--obs",      obs,            "--seed",           "1",            "--env-steps",
                                   "400",        "--out",        out.string(),       "--threads",    "1",
                                   "--set",      "run.eval_every=200",               "--set",        "run.eval_episodes=1",
                                   "--set",      "run.log_every=100",                "--set",        "train.seed_agent_steps=16",
                                   "--set",      "train.batch_size=8",               "--set",        "buffer.skipped_frames=store",
                                   "--set",      "run.probe_samples=8",              "--set",        "agent.hidden_dim=32",
                                   "--set",      "agent.feature_dim=16",             "--set",        "agent.idm_hidden_dim=32"};
  if (obs == "pixels") {
    for (const char* setting : {"env.render_size=40", "env.render_quality=fast", "agent.image_size=36",
                                "agent.conv_filters=8", "run.probe_pixel_samples=0"}) {
      args.push_back("--set");
      args.push_back(setting);
    }
  }
  return args;
}

class ExtensionStories : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing::fresh_run_dir("extension_stories"));
    for (const auto& [name, args] : runs()) {
      const ProgramResult result = run_program(args);
      ASSERT_EQ(result.status, 0) << name;
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static std::vector<std::pair<std::string, std::vector<std::string>>> runs() {
    std::vector<std::pair<std::string, std::vector<std::string>>> list;
    std::vector<std::string> midpoint = tiny_train("sac_avg", "states", *root_ / "midpoint");
    midpoint.insert(midpoint.end(), {"--set", "method.relabeler=midpoint"});
    list.emplace_back("midpoint", midpoint);
    list.emplace_back("drq_states", tiny_train("drq", "states", *root_ / "drq_states"));
    list.emplace_back("drq_idm_states", tiny_train("drq_idm", "states", *root_ / "drq_idm_states"));
    list.emplace_back("drq_pixels", tiny_train("drq", "pixels", *root_ / "drq_pixels"));
    list.emplace_back("drq_idm_pixels", tiny_train("drq_idm", "pixels", *root_ / "drq_idm_pixels"));
    std::vector<std::string> cutout = tiny_train("sac", "pixels", *root_ / "cutout");
    cutout.insert(cutout.end(), {"--set", "method.augmentation=cutout", "--set", "augment.max_size=12"});
    list.emplace_back("cutout", cutout);
    return list;
  }
  static fs::path* root_;
};
fs::path* ExtensionStories::root_ = nullptr;

std::vector<double> column_values(const CsvTable& table, const std::string& name) {
  std::vector<double> values;
  const std::size_t column = table.column(name);
  for (std::size_t row = 0; row < table.row_count(); ++row) values.push_back(std::stod(table.text(row, column)));
  return values;
}

bool any_finite(const std::vector<double>& values) {
  for (const double v : values) {
    if (std::isfinite(v)) return true;
  }
  return false;
}

// One test, so that the six runs are trained once (ctest starts a process per test).
TEST_F(ExtensionStories, EachRunShowsUpInTrainCsvReportPlotAndProbeUnderItsOwnName) {
  // ---- train csv has each parts own metrics ----
  const CsvTable midpoint = CsvTable::read(*root_ / "midpoint" / "train.csv");
  EXPECT_TRUE(any_finite(column_values(midpoint, "midpoint_label_magnitude")));
  EXPECT_TRUE(any_finite(column_values(midpoint, "extra_critic_loss")));
  EXPECT_FALSE(midpoint.find_column("idm_loss").has_value());  // no IDM: no such column
  for (const char* run : {"drq_idm_states", "drq_idm_pixels"}) {
    const CsvTable train = CsvTable::read(*root_ / run / "train.csv");
    EXPECT_TRUE(any_finite(column_values(train, "idm_loss"))) << run;
    EXPECT_TRUE(any_finite(column_values(train, "pseudo_action_distance"))) << run;
  }
  // [method] records what each run was built from.
  const std::string cutout = testing::slurp(*root_ / "cutout" / "config.toml");
  EXPECT_NE(cutout.find("augmentation = 'cutout'"), std::string::npos) << cutout;
  EXPECT_NE(cutout.find("max_size = 12"), std::string::npos) << cutout;
  // ---- report and plot name each run by its own parts ----
  const ProgramResult report = run_program({"report", root_->string(), "--at", "400"});
  ASSERT_EQ(report.status, 0) << report.out;
  for (const char* label : {"sac_avg[relabeler=midpoint]", "drq", "drq_idm", "sac[augmentation=cutout]"}) {
    EXPECT_NE(report.out.find(label), std::string::npos) << label << "\n" << report.out;
  }
  const fs::path png = *root_ / "curves.png";
  const ProgramResult plot = run_program({"plot", root_->string(), "--out", png.string()});
  ASSERT_EQ(plot.status, 0) << plot.out;
  EXPECT_TRUE(fs::exists(png));
  // ---- probe replays the new relabelers labels ----
  const ProgramResult probe = run_program({"probe", "--run", (*root_ / "midpoint").string(), "--samples", "16", "--no-best", "--json"});
  ASSERT_EQ(probe.status, 0) << probe.out;
  const nlohmann::json json = nlohmann::json::parse(probe.out);
  ASSERT_TRUE(json["candidates"].contains("midpoint")) << probe.out;
  ASSERT_FALSE(json["candidates"]["midpoint"].is_null()) << probe.out;
  EXPECT_GE(json["candidates"]["midpoint"]["state_error"].get<double>(), 0.0);
  // The IDM's labels only where the agent carries one.
  EXPECT_TRUE(json["candidates"]["idm"].is_null());
  const ProgramResult idm = run_program({"probe", "--run", (*root_ / "drq_idm_pixels").string(), "--samples", "8", "--no-best", "--json"});
  ASSERT_EQ(idm.status, 0) << idm.out;
  EXPECT_FALSE(nlohmann::json::parse(idm.out)["candidates"]["idm"].is_null()) << idm.out;
  // The logged probe has the new relabeler's column too.
  const CsvTable train = CsvTable::read(*root_ / "midpoint" / "train.csv");
  EXPECT_TRUE(any_finite(column_values(train, "probe_midpoint_state_error")));
}

TEST(ExtensionPairing, ARelabelerTheAgentCannotServeFailsBeforeAnyEnvStep) {
  const fs::path dir = testing::fresh_run_dir("extension_pairing") / "run";
  // The test agent of tests/training/new_agent_test.cpp carries no IDM.
  const std::vector<std::string> args = {"train", "--task", "cartpole-swingup", "--method", "sac_idm", "--obs", "states",
                                         "--seed", "1", "--env-steps", "400", "--out", dir.string(),
                                         "--set", "method.agent=tiny_actor_critic", "--set", "train.seed_agent_steps=16",
                                         "--set", "train.batch_size=8"};
  ::testing::internal::CaptureStderr();
  const ProgramResult result = run_program(args);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(result.status, 2) << err;
  EXPECT_NE(err.find("relabeler 'idm'"), std::string::npos) << err;
  EXPECT_NE(err.find("agent 'tiny_actor_critic'"), std::string::npos) << err;
  EXPECT_EQ(err.find("eval at env step"), std::string::npos) << err;  // no env step was taken
  EXPECT_FALSE(fs::exists(dir / "train.csv"));
}

}  // namespace
}  // namespace skipframe
