#pragma once
// A sampled mini-batch in pre-allocated, contiguous arrays laid out as the networks read them, so
// the agent layer can wrap each array as a tensor without a copy (torch::from_blob).
//
// Pixel observations are uint8 [B, F*3, H, W]: F stacked frames, oldest first (o_{u-2K}, o_{u-K},
// o_u for F = 3, as the reference code's FrameStack concatenates them), each 3 channel planes.
// State observations are float32 [B, F*state_dim] in the same order.
#include <cstdint>
#include <vector>

#include "envs/env.h"

namespace skipframe {

// One observation as the agent sees it: the same layout as one row of a TransitionBatch.
struct Observation {
  ObservationKind kind = ObservationKind::States;
  std::vector<std::uint8_t> pixels;  // [F*3, H, W]
  std::vector<float> states;         // [F*state_dim]
};

struct TransitionBatch {
  ObservationKind kind = ObservationKind::States;
  int batch_size = 0;
  int action_dim = 0;
  int channels = 0;  // pixels: F*3; states: F*state_dim (the flat observation length)
  int height = 0;    // pixels only
  int width = 0;     // pixels only

  std::vector<std::uint8_t> obs_pixels, next_obs_pixels;  // [B, channels, height, width]
  std::vector<float> obs_states, next_obs_states;         // [B, channels]
  std::vector<float> actions;                             // [B, action_dim]: D1 the action taken;
                                                          // D2 the relabeler's pseudo-action
  std::vector<float> rewards;                             // [B]: sum of the K env-step rewards
  std::vector<float> not_done;                            // [B]: 1 (time-limit episodes only)

  // Skipped-frame (D2) batches: the two actions whose window the transition straddles, with the
  // weight of the first, (K - l) / K; the second's weight is 1 - first. Empty for D1 batches.
  std::vector<float> window_first_actions, window_second_actions;  // [B, action_dim]
  std::vector<float> window_first_weights;                        // [B]
  // D2 batches of a store with stored labels (ReplayOptions::stored_labels): the label written when
  // each transition's window closed, NaN if none was; empty otherwise.
  std::vector<float> stored_labels;                               // [B, action_dim]

  std::vector<std::int64_t> env_steps;  // [B]: global env-step index of each transition's start
};

}  // namespace skipframe
