#pragma once
// The observation an agent acts on: the last F decision frames (or state vectors), oldest first,
// with the episode's first frame repeated before the episode start — the same rule the replay
// buffers use for stored states, so acting and training see identical layouts.
#include <cstdint>
#include <deque>
#include <vector>

#include "buffers/transition_batch.h"
#include "envs/env.h"

namespace skipframe {

class ObservationStacker {
 public:
  ObservationStacker(const EnvSpec& spec, int frame_stack);

  void reset(const TimeStep& first);  // fills the stack with F copies of the first frame
  void push(const TimeStep& decision_frame);
  const Observation& observation() const { return observation_; }
  int frame_stack() const { return frame_stack_; }

 private:
  void rebuild();

  ObservationKind kind_;
  int frame_stack_;
  std::size_t frame_size_;  // bytes per pixel frame, or values per state vector
  std::deque<std::vector<std::uint8_t>> pixel_frames_;
  std::deque<std::vector<float>> state_frames_;
  Observation observation_;
};

}  // namespace skipframe
