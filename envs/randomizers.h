#pragma once
// dm_control's suite/utils/randomizers.py: random joint configurations for episode starts.
#include "core/util/random_state.h"
#include "envs/physics.h"

namespace skipframe {

// randomize_limited_and_rotational_joints, with dm_control's draws in joint-id order:
//   limited hinge or slide: uniform(range)          limited ball: random_limited_quaternion
//   unlimited hinge: uniform(-pi, pi)               unlimited ball: normalised randn(4)
//   free: normalised rand(4) into the quaternion    unlimited slide, free position: untouched
// Writes qpos only; the caller's forward pass brings the rest of the state up to date.
void randomize_limited_and_rotational_joints(Physics& physics, RandomState& random);

// A rotation by random_sample() * limit radians about a randn(3) axis (randomizers.py).
void random_limited_quaternion(RandomState& random, double limit, double quaternion[4]);

}  // namespace skipframe
