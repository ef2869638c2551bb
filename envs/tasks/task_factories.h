#pragma once
// One factory per task, each defined in envs/tasks/<task>.cpp.
#include <memory>

#include "envs/task.h"

namespace skipframe {

std::unique_ptr<Task> make_cheetah_run();
std::unique_ptr<Task> make_cartpole_swingup();
std::unique_ptr<Task> make_ball_in_cup_catch();
std::unique_ptr<Task> make_reacher_easy();
std::unique_ptr<Task> make_hopper_hop();
std::unique_ptr<Task> make_walker_walk();
std::unique_ptr<Task> make_finger_spin();
std::unique_ptr<Task> make_reach_duplo();

}  // namespace skipframe
