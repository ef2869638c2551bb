// `skipframe render --task T --seed S --steps N --out DIR`: PNG frames of a random-action rollout
// and one contact sheet, to look at.
#include <fmt/format.h>

#include "core/util/errors.h"
#include "core/util/image_grid.h"
#include "core/util/output_directory.h"
#include "core/util/png_image.h"
#include "envs/dmc_env.h"
#include "envs/random_actions.h"
#include "experiments/cli/commands.h"

namespace skipframe {
namespace {

struct RenderArgs {
  std::string task;
  std::uint32_t seed = 0;
  int steps = 16;
  std::string out;
  int size = 100;
  std::string quality = "default";
  std::string camera;
  bool force = false;
};

void run_render(const RenderArgs& args) {
  if (args.steps < 0 || args.steps > 100000) usage_error("--steps {} is out of range: it must be in 0..100000", args.steps);
  EnvOptions options;
  options.observation_kind = ObservationKind::Pixels;
  options.image_height = options.image_width = args.size;
  options.render_quality = parse_render_quality(args.quality);
  options.camera = args.camera;
  const auto env = make_env(args.task, options);
  prepare_output_directory(args.out, args.force);
  const EnvSpec& spec = env->spec();
  RandomState action_random(args.seed + 1);  // actions from their own stream; the env keeps `seed`
  std::vector<std::vector<std::uint8_t>> frames;
  TimeStep time_step = env->reset(args.seed);
  frames.push_back(time_step.pixels);
  for (int step = 0; step < args.steps; ++step) {
    if (time_step.last()) time_step = env->reset();
    else time_step = env->step(uniform_random_action(spec, action_random));
    frames.push_back(time_step.pixels);
  }
  const std::filesystem::path out = args.out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::vector<std::uint8_t> rgb = planes_to_rgb(frames[i].data(), spec.image_height, spec.image_width);
    write_png(out / fmt::format("frame_{:05d}.png", i), rgb.data(), spec.image_width, spec.image_height);
  }
  // The sheet shows at most 16 frames spread evenly over the rollout.
  std::vector<std::vector<std::uint8_t>> shown;
  const std::size_t count = std::min<std::size_t>(16, frames.size());
  for (std::size_t i = 0; i < count; ++i) {
    shown.push_back(frames[count == 1 ? 0 : i * (frames.size() - 1) / (count - 1)]);
  }
  int sheet_width = 0, sheet_height = 0;
  const std::vector<std::uint8_t> sheet =
      contact_sheet(shown, spec.image_height, spec.image_width, 4, &sheet_width, &sheet_height);
  write_png(out / "contact_sheet.png", sheet.data(), sheet_width, sheet_height);
  fmt::print("wrote {} frames and contact_sheet.png to {}\n", frames.size(), out.string());
}

}  // namespace

void add_render_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("render", "Write PNG frames of a random-action rollout and a contact sheet");
  auto args = std::make_shared<RenderArgs>();
  command->add_option("--task", args->task, "Task name (see `skipframe tasks`)")->required();
  command->add_option("--seed", args->seed, "Episode seed")->capture_default_str();
  command->add_option("--steps", args->steps, "Control steps after the reset frame")->capture_default_str();
  command->add_option("--out", args->out, "Output directory (created; must be empty)")->required();
  command->add_option("--size", args->size, "Frame height and width in pixels")->capture_default_str()
      ->check(CLI::Range(1, 4096));
  command->add_option("--quality", args->quality, "Render quality")->capture_default_str()
      ->check(CLI::IsMember({"default", "fast"}));
  command->add_option("--camera", args->camera, "Camera name (default: the task's camera)");
  command->add_flag("--force", args->force, "Write into an existing, non-empty directory");
  command->callback([args] { run_render(*args); });
}

}  // namespace skipframe
