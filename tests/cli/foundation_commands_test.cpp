// The foundation's subcommands, run as a user runs them: tasks, env-info, render, bench env, and
// the handling of bad flags and values.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/util/png_image.h"
#include "envs/task_registry.h"
#include "tests/cli/program_runner.h"

namespace skipframe {
namespace {

using testing::run_skipframe;

int count_lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

TEST(TasksCommand, PrintsAHeaderAndOneLinePerTask) {
  const auto result = run_skipframe("tasks");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_EQ(count_lines(result.out), 1 + static_cast<int>(task_names().size()));
  for (const std::string& task : task_names()) EXPECT_NE(result.out.find(task), std::string::npos) << task;
}

TEST(EnvInfoCommand, JsonHasEveryDocumentedKey) {
  const auto result = run_skipframe("env-info --task cartpole-swingup --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const nlohmann::json info = nlohmann::json::parse(result.out);
  for (const char* key : {"task", "obs_dim", "action_dim", "action_low", "action_high", "physics_timestep",
                          "n_sub_steps", "control_timestep", "episode_steps", "default_action_repeat", "camera"}) {
    EXPECT_TRUE(info.contains(key)) << key;
  }
  EXPECT_EQ(info["task"], "cartpole-swingup");
  EXPECT_EQ(info["obs_dim"], 5);
  EXPECT_EQ(info["action_dim"], 1);
  EXPECT_EQ(info["default_action_repeat"], 8);
  EXPECT_EQ(info["episode_steps"], 1000);
  EXPECT_EQ(info["camera"], "fixed");
}

TEST(BadInput, UnknownFlagsAndValuesExitWithStatusTwoAndOneLine) {
  const char* bad_invocations[] = {
      "env-info --task cartpole-swingup --bogus",  // unknown flag
      "env-info --task no-such-task",             // unknown task
      "env-info",                                 // missing required flag
      "render --task cartpole-swingup --steps -3 --out /tmp/skipframe_cli_never",
      "render --task cartpole-swingup --size 0 --out /tmp/skipframe_cli_never",
      "render --task cartpole-swingup --quality ultra --out /tmp/skipframe_cli_never",
      "bench env --task cartpole-swingup --frames 0",
      "no-such-command",
      "",
  };
  for (const char* arguments : bad_invocations) {
    const auto result = run_skipframe(arguments);
    EXPECT_EQ(result.exit_status, 2) << arguments;
    EXPECT_EQ(count_lines(result.err), 1) << arguments << ": " << result.err;
    EXPECT_NE(result.err.find("error"), std::string::npos) << arguments;
  }
  const auto unknown_task = run_skipframe("env-info --task no-such-task");
  EXPECT_NE(unknown_task.err.find("no-such-task"), std::string::npos);
  EXPECT_NE(unknown_task.err.find("cartpole-swingup"), std::string::npos);  // lists what is allowed
  const auto unknown_flag = run_skipframe("env-info --task cartpole-swingup --bogus");
  EXPECT_NE(unknown_flag.err.find("--bogus"), std::string::npos);
}

TEST(HelpFlag, EverySubcommandHasHelp) {
  for (const char* command : {"", "tasks", "env-info", "render", "bench", "bench env"}) {
    const auto result = run_skipframe(std::string(command) + " --help");
    EXPECT_EQ(result.exit_status, 0) << command;
    EXPECT_NE(result.out.find("Usage"), std::string::npos) << command;
  }
}

TEST(RenderCommand, WritesFramesAndAContactSheet) {
  const std::string dir = testing::fresh_temp_dir("render") + "/frames";
  const auto result = run_skipframe("render --task cartpole-swingup --seed 1 --steps 5 --size 40 --out " + dir);
  ASSERT_EQ(result.exit_status, 0) << result.err;
  for (int i = 0; i <= 5; ++i) {
    int width = 0, height = 0;
    const auto pixels = read_png(dir + "/frame_0000" + std::to_string(i) + ".png", &width, &height);
    EXPECT_EQ(width, 40);
    EXPECT_EQ(height, 40);
    EXPECT_EQ(pixels.size(), 40u * 40 * 3);
  }
  int width = 0, height = 0;
  read_png(dir + "/contact_sheet.png", &width, &height);
  EXPECT_GT(width, 40);
  // A non-empty output directory is never overwritten silently.
  const auto again = run_skipframe("render --task cartpole-swingup --steps 1 --out " + dir);
  EXPECT_EQ(again.exit_status, 2);
  EXPECT_NE(again.err.find("already holds files"), std::string::npos);
}

TEST(BenchEnvCommand, JsonReportsEverySettingInOrder) {
  const auto result = run_skipframe("bench env --task cartpole-swingup --frames 16 --render-size 32 --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const nlohmann::ordered_json report = nlohmann::ordered_json::parse(result.out);
  std::vector<std::string> settings;
  for (const auto& [key, value] : report.items()) {
    if (value.is_object()) settings.push_back(key);
  }
  EXPECT_EQ(settings, (std::vector<std::string>{"default", "fast"}));
  for (const std::string& setting : settings) {
    for (const char* key : {"physics_steps_per_s", "render_frames_per_s", "agent_steps_per_s"}) {
      ASSERT_TRUE(report[setting].contains(key)) << setting << " " << key;
      EXPECT_GT(report[setting][key].get<double>(), 0.0);
    }
  }
}

}  // namespace
}  // namespace skipframe
