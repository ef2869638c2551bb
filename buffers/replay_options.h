#pragma once
// ReplayOptions: what a ReplayStore holds and how. Every field is a setting a preset can name.
#include <cstdint>
#include <optional>
#include <string>

#include "buffers/frame_codec.h"
#include "envs/env.h"

namespace skipframe {

// The paper's buffer sizes (reference code: replay_buffer_capacity 100000 agent steps).
constexpr std::int64_t kDefaultD1Capacity = 100000;
// D2's default is (K - 1) * kDefaultD2CapacityPerSkippedFrame: one agent step's worth of skipped
// transitions for each of D1's default agent steps. It does not follow d1_capacity, so that the
// two capacities are set independently.
constexpr std::int64_t kDefaultD2CapacityPerSkippedFrame = 100000;
// The most frames one state may stack (validate() enforces it; sampling sizes its scratch by it).
constexpr int kMaxFrameStack = 64;

struct ReplayOptions {
  ObservationKind observation_kind = ObservationKind::Pixels;
  int frame_height = 100;  // pixels: a frame is uint8 [3, frame_height, frame_width]
  int frame_width = 100;
  int state_dim = 0;       // states: a frame is a float32 vector of state_dim
  int action_dim = 1;
  int action_repeat = 1;   // K: env steps per agent step
  int frame_stack = 3;     // F: frames per state, K env steps apart (the paper: 3 for pixels, 1 for states)

  std::int64_t d1_capacity = kDefaultD1Capacity;  // canonical transitions (agent steps)
  std::optional<std::int64_t> d2_capacity;        // skipped-frame transitions; unset: (K-1) * 100000

  // false: only decision frames (and an episode's final frame) are stored and D2 is absent, so a
  // method that never reads D2 does not pay K times the frames. The trainer may then render only
  // the decision frames (FrameRendering::LastOnly).
  bool store_skipped_frames = true;

  // Values of the simulator state kept with every stored frame (EnvSpec::physics_state_dim), for
  // the pseudo-action probe; 0 keeps none.
  int physics_state_dim = 0;

  // One label per D2 transition, written when its window closes (ReplayStore::set_stored_label)
  // and handed out with it in D2 batches: what a relabeler computes once rather than per sample
  // (the oracle's).
  bool stored_labels = false;

  FrameCompression compression = FrameCompression::None;  // pixels only
  // With compression: every frame is encoded against its group's raw anchor frame; a group is
  // this many stored frames of one episode (FrameStore). 0 encodes each frame on its own.
  int reference_interval = 100;

  // Whether D2 exists: K > 1 and skipped frames stored.
  bool has_d2() const { return action_repeat > 1 && store_skipped_frames; }
  std::int64_t resolved_d2_capacity() const;  // 0 when D2 is absent
  // Bytes of one stored frame, raw.
  std::size_t frame_bytes() const;
  // Channels of one stacked observation in a batch: F * 3 (pixels) or F * state_dim (states).
  int stacked_channels() const;
};

// Throws a UsageError naming the first bad field and what it allows.
void validate(const ReplayOptions& options);

// Options for an env's observations and actions; the capacities and storage stay at their defaults.
ReplayOptions replay_options_for(const EnvSpec& spec, int action_repeat);

// Frames the store holds when both views are full, given the episode length in env steps: the
// episodes the longer view spans (D1: one transition per agent step; D2: K - 1 per window, one
// window fewer than agent steps per episode), each with its reset frame, plus the stacks' history.
std::int64_t estimated_live_frames(const ReplayOptions& options, int episode_steps);

// Refuses, with a UsageError, a store whose raw frames plus `headroom_bytes` (what the rest of the
// process and machine need) exceed `available_bytes` (compression none; available < 0: unknown,
// not checked). Compressed sizes are not known in advance and are not checked.
void check_raw_frames_fit(const ReplayOptions& options, int episode_steps, std::int64_t available_bytes,
                          std::int64_t headroom_bytes = 0);

}  // namespace skipframe
