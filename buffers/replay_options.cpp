#include "buffers/replay_options.h"

#include <algorithm>
#include <string>

#include "core/util/errors.h"

namespace skipframe {
namespace {

// Sanity bounds that catch a misplaced digit, far beyond anything a workstation can hold.
constexpr std::int64_t kMaxCapacity = 1'000'000'000;
constexpr int kMaxActionRepeat = 1000;
constexpr int kMaxImageSide = 4096;

}  // namespace

std::int64_t ReplayOptions::resolved_d2_capacity() const {
  if (!has_d2()) return 0;
  return d2_capacity.value_or(static_cast<std::int64_t>(action_repeat - 1) * kDefaultD2CapacityPerSkippedFrame);
}

std::size_t ReplayOptions::frame_bytes() const {
  if (observation_kind == ObservationKind::Pixels) return std::size_t{3} * frame_height * frame_width;
  return sizeof(float) * static_cast<std::size_t>(state_dim);
}

int ReplayOptions::stacked_channels() const {
  return frame_stack * (observation_kind == ObservationKind::Pixels ? 3 : state_dim);
}

void validate(const ReplayOptions& options) {
  if (options.action_repeat < 1 || options.action_repeat > kMaxActionRepeat) {
    usage_error("action_repeat = {} is out of range: it must be in 1..{}", options.action_repeat, kMaxActionRepeat);
  }
  if (options.frame_stack < 1 || options.frame_stack > kMaxFrameStack) {
    usage_error("frame_stack = {} is out of range: it must be in 1..{}", options.frame_stack, kMaxFrameStack);
  }
  if (options.physics_state_dim < 0 || options.physics_state_dim > 100000) {
    usage_error("physics_state_dim = {} is out of range: it must be in 0..100000 (0: keep no physics states)",
                options.physics_state_dim);
  }
  if (options.action_dim < 1) usage_error("action_dim = {} is out of range: it must be >= 1", options.action_dim);
  if (options.d1_capacity < 1 || options.d1_capacity > kMaxCapacity) {
    usage_error("d1_capacity = {} is out of range: it must be in 1..{} transitions", options.d1_capacity, kMaxCapacity);
  }
  if (options.has_d2()) {
    const std::int64_t d2 = options.resolved_d2_capacity();
    if (d2 < 1 || d2 > kMaxCapacity) {
      usage_error("d2_capacity = {} is out of range: it must be in 1..{} transitions (with action_repeat = {} and "
                  "skipped frames stored; store decision frames only to go without D2)",
                  d2, kMaxCapacity, options.action_repeat);
    }
  }
  if (options.observation_kind == ObservationKind::Pixels) {
    if (options.frame_height < 1 || options.frame_height > kMaxImageSide || options.frame_width < 1 ||
        options.frame_width > kMaxImageSide) {
      usage_error("frame size {}x{} is out of range: height and width must be in 1..{}", options.frame_height,
                  options.frame_width, kMaxImageSide);
    }
  } else {
    if (options.state_dim < 1) usage_error("state_dim = {} is out of range: it must be >= 1", options.state_dim);
    if (options.compression != FrameCompression::None) {
      usage_error("compression = {} applies to pixel frames only: state vectors are stored raw, use compression = none",
                  to_string(options.compression));
    }
  }
  if (options.reference_interval < 0) {
    usage_error("reference_interval = {} is out of range: it must be >= 0 (0: encode every frame on its own)",
                options.reference_interval);
  }
}

ReplayOptions replay_options_for(const EnvSpec& spec, int action_repeat) {
  ReplayOptions options;
  options.observation_kind = spec.observation_kind;
  options.frame_height = spec.image_height;
  options.frame_width = spec.image_width;
  options.state_dim = spec.state_dim;
  options.action_dim = spec.action_dim;
  options.action_repeat = action_repeat;
  options.frame_stack = spec.observation_kind == ObservationKind::Pixels ? 3 : 1;
  return options;
}

std::int64_t estimated_live_frames(const ReplayOptions& options, int episode_steps) {
  const std::int64_t k = options.action_repeat;
  const std::int64_t episode = std::max(1, episode_steps);
  const std::int64_t steps_per_episode = (episode + k - 1) / k;
  if (!options.has_d2()) {
    // One stored frame per agent step (decision frames only, or K = 1), plus each episode's reset
    // frame and the oldest stack's history.
    return options.d1_capacity + options.d1_capacity / steps_per_episode + 1 + options.frame_stack;
  }
  // D1 holds one transition per agent step; D2 K - 1 per window, and an episode has one window
  // fewer than agent steps (the final one has no second action).
  const double d1_episodes = static_cast<double>(options.d1_capacity) / static_cast<double>(steps_per_episode);
  const double d2_episodes = static_cast<double>(options.resolved_d2_capacity()) /
                             static_cast<double>((k - 1) * std::max<std::int64_t>(1, steps_per_episode - 1));
  const double episodes = std::max(d1_episodes, d2_episodes);
  return static_cast<std::int64_t>(episodes * static_cast<double>(episode + 1)) + 1 + (options.frame_stack + 1) * k;
}

void check_raw_frames_fit(const ReplayOptions& options, int episode_steps, std::int64_t available_bytes,
                          std::int64_t headroom_bytes) {
  if (options.compression != FrameCompression::None || available_bytes < 0) return;
  const double gib = static_cast<double>(std::int64_t{1} << 30);
  const double needed = static_cast<double>(estimated_live_frames(options, episode_steps)) * options.frame_bytes();
  if (needed + static_cast<double>(headroom_bytes) > static_cast<double>(available_bytes)) {
    usage_error("the replay store would hold {:.1f} GiB of raw frames{} but only {:.1f} GiB of memory is available: "
                "set compression = zstd or lz4, or lower d1_capacity / d2_capacity",
                needed / gib,
                headroom_bytes > 0 ? fmt::format(" (plus {:.1f} GiB headroom)", headroom_bytes / gib) : std::string(),
                static_cast<double>(available_bytes) / gib);
  }
}

}  // namespace skipframe
