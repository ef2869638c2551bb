#pragma once
// Physics, rendering and agent-step throughput of one task at one render setting, behind `skipframe
// bench env` and `bench costs`.
#include <nlohmann/json.hpp>
#include <string>

#include "envs/osmesa_renderer.h"

namespace skipframe {

// `frames` renders of `size` x `size` frames of states reached by random actions (render time
// alone), physics alone over max(20 x frames, 2000) control steps, and agent steps at the task's
// default action repeat with every frame rendered. Keys: render_quality, physics_steps_per_s,
// control_steps_per_s, render_frames_per_s, agent_steps_per_s, action_repeat.
nlohmann::ordered_json measure_env_throughput(const std::string& task, int frames, int size, RenderQuality quality);

}  // namespace skipframe
