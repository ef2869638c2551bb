#pragma once
// Uniform random actions within a task's bounds: the seed-step policy and the rollouts of
// `render` and `bench env`.
#include <vector>

#include "core/util/random_state.h"
#include "envs/env.h"

namespace skipframe {

std::vector<double> uniform_random_action(const EnvSpec& spec, RandomState& random);

}  // namespace skipframe
