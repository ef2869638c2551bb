#include "buffers/replay_store.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "buffers/uniform_index.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

std::string describe_frames(const ReplayOptions& options) {
  if (options.observation_kind == ObservationKind::Pixels) {
    return fmt::format("3x{}x{} pixels", options.frame_height, options.frame_width);
  }
  return fmt::format("{} states", options.state_dim);
}

const ReplayOptions& validated(const ReplayOptions& options) {
  validate(options);
  return options;
}

}  // namespace

const char* to_string(ReplayView view) { return view == ReplayView::D1 ? "D1" : "D2"; }

ReplayStore::ReplayStore(const ReplayOptions& options)
    : options_(validated(options)),
      spacing_(options.store_skipped_frames ? options.action_repeat : 1),
      frames_(options.frame_bytes(), options.compression, options.reference_interval) {
  d1_.reserve(static_cast<std::size_t>(options_.d1_capacity));
  d2_.reserve(static_cast<std::size_t>(options_.resolved_d2_capacity()));
  if (options_.observation_kind == ObservationKind::States) state_frame_.resize(options_.frame_bytes());
  // Fill rows read an action's values, and the probe a physics state, through one pointer.
  actions_.set_record_size(static_cast<std::size_t>(options_.action_dim));
  labels_.set_record_size(static_cast<std::size_t>(options_.action_dim));
  if (options_.physics_state_dim > 0) physics_.set_record_size(static_cast<std::size_t>(options_.physics_state_dim));
}

// ---- Feeding ----

std::int64_t ReplayStore::append_frame(const TimeStep& time_step, bool starts_episode) {
  const std::int64_t frame = append_frame_data(time_step, starts_episode);
  if (options_.physics_state_dim > 0) {
    if (time_step.physics.size() != static_cast<std::size_t>(options_.physics_state_dim)) {
      throw std::invalid_argument(fmt::format("ReplayStore: a frame has {} physics values; this store keeps {}",
                                              time_step.physics.size(), options_.physics_state_dim));
    }
    for (double value : time_step.physics) physics_.push_back(value);
  }
  return frame;
}

std::int64_t ReplayStore::append_frame_data(const TimeStep& time_step, bool starts_episode) {
  if (options_.observation_kind == ObservationKind::Pixels) {
    if (time_step.pixels.size() != options_.frame_bytes()) {
      throw std::invalid_argument(fmt::format("ReplayStore: a frame has {} bytes of pixels; this store holds {} ({})",
                                              time_step.pixels.size(), options_.frame_bytes(),
                                              describe_frames(options_)));
    }
    return frames_.append(time_step.pixels.data(), starts_episode);
  }
  if (time_step.state.size() != static_cast<std::size_t>(options_.state_dim)) {
    throw std::invalid_argument(fmt::format("ReplayStore: a state has {} values; this store holds {}",
                                            time_step.state.size(), describe_frames(options_)));
  }
  // The networks read float32, so storing float32 loses nothing they see.
  for (int i = 0; i < options_.state_dim; ++i) {
    const auto value = static_cast<float>(time_step.state[i]);
    std::memcpy(state_frame_.data() + i * sizeof(float), &value, sizeof(float));
  }
  return frames_.append(state_frame_.data(), starts_episode);
}

std::int64_t ReplayStore::push_action(const std::vector<double>& action) {
  for (double value : action) actions_.push_back(static_cast<float>(value));
  return actions_.end_id() / options_.action_dim - 1;
}

void ReplayStore::push(FifoRing<Transition>& view, std::int64_t capacity, const Transition& transition) {
  const bool labelled = &view == &d2_ && has_stored_labels();
  if (static_cast<std::int64_t>(view.size()) == capacity) {
    view.pop_front();
    if (labelled) labels_.pop_front(static_cast<std::size_t>(options_.action_dim));
  }
  view.push_back(transition);
  if (labelled) {
    for (int d = 0; d < options_.action_dim; ++d) labels_.push_back(std::numeric_limits<float>::quiet_NaN());
  }
}

void ReplayStore::begin_episode(const TimeStep& first) {
  const std::int64_t frame = append_frame(first, true);
  episode_ = EpisodeCursor{};
  episode_.open = true;
  episode_.decision_frame = frame;
  episode_.decision_env_step = env_steps_;
  episode_.decision_frames_into_episode = 0;
  episode_.window_action = -1;
  release_unneeded();  // an abandoned episode's frames
}

void ReplayStore::add_agent_step(const AgentStep& step) {
  if (!episode_.open) {
    throw std::logic_error("ReplayStore::add_agent_step: no open episode (call begin_episode first; an episode's "
                           "last agent step closes it)");
  }
  const int k = options_.action_repeat;
  const int n = static_cast<int>(step.frames.size());
  if (n < 1 || n > k) {
    throw std::invalid_argument(
        fmt::format("ReplayStore::add_agent_step: {} frames in an agent step with action_repeat = {}", n, k));
  }
  if (n < k && !step.last) {
    throw std::invalid_argument(fmt::format("ReplayStore::add_agent_step: {} of {} frames, but only the episode's last "
                                            "agent step may be cut short", n, k));
  }
  if (step.action.size() != static_cast<std::size_t>(options_.action_dim)) {
    throw std::invalid_argument(fmt::format("ReplayStore::add_agent_step: an action of {} values; this store holds {}",
                                            step.action.size(), options_.action_dim));
  }

  if (options_.store_skipped_frames) {
    for (const TimeStep& frame : step.frames) append_frame(frame, false);
  } else {
    append_frame(step.frames.back(), false);
  }
  const std::int64_t action = push_action(step.action);

  double reward = 0.0;
  for (const TimeStep& frame : step.frames) reward += frame.reward;
  Transition canonical;
  canonical.obs_frame = episode_.decision_frame;
  canonical.env_step = episode_.decision_env_step;
  canonical.action = action;
  canonical.frames_into_episode = episode_.decision_frames_into_episode;
  canonical.next_frame_offset = options_.store_skipped_frames ? n : 1;
  canonical.reward = static_cast<float>(reward);
  canonical.first_action_weight = 1.0f;
  push(d1_, options_.d1_capacity, canonical);

  // The window [t - K, t] now has its second action, a_t; D2 at t - K + l needs o_{t+l}: l <= n.
  if (has_d2() && episode_.window_action >= 0) {
    const std::int64_t capacity = d2_capacity();
    for (int l = 1; l <= std::min(k - 1, n); ++l) {
      double window_reward = 0.0;
      for (int i = l; i < k; ++i) window_reward += window_rewards_[i];  // r_{u+1..t}
      for (int i = 0; i < l; ++i) window_reward += step.frames[i].reward;  // r_{t+1..u+K}
      Transition skipped;
      skipped.obs_frame = episode_.decision_frame - k + l;
      skipped.env_step = episode_.decision_env_step - k + l;
      skipped.action = episode_.window_action;
      skipped.frames_into_episode = episode_.decision_frames_into_episode - k + l;
      skipped.next_frame_offset = k;
      skipped.reward = static_cast<float>(window_reward);
      skipped.first_action_weight = static_cast<float>(k - l) / static_cast<float>(k);
      push(d2_, capacity, skipped);
    }
  }

  env_steps_ += n;
  if (step.last) {
    episode_.open = false;
    episode_.window_action = -1;
  } else {
    window_rewards_.resize(k);
    for (int i = 0; i < k; ++i) window_rewards_[i] = step.frames[i].reward;
    episode_.window_action = action;
    episode_.decision_frame += spacing_;
    episode_.decision_env_step += k;
    episode_.decision_frames_into_episode += spacing_;
  }
  release_unneeded();
}

// ---- Index arithmetic ----

std::int64_t ReplayStore::oldest_frame(std::int64_t frame, std::int32_t frames_into_episode) const {
  const std::int64_t history = static_cast<std::int64_t>(options_.frame_stack - 1) * spacing_;
  return frame - std::min<std::int64_t>(history, frames_into_episode);
}

void ReplayStore::frame_ids(const Transition& transition, std::int64_t* ids) const {
  const int stack = options_.frame_stack;
  for (int j = 0; j < stack; ++j) {
    const std::int64_t back = static_cast<std::int64_t>(stack - 1 - j) * spacing_;
    ids[j] = transition.obs_frame - std::min<std::int64_t>(back, transition.frames_into_episode);
  }
  // stack(u + K) is stack(u) shifted by one frame, so next_obs needs just one more id.
  ids[stack] = transition.obs_frame + transition.next_frame_offset;
}

void ReplayStore::release_unneeded() {
  std::int64_t keep_frame = frames_.end_id();
  std::int64_t keep_action = actions_.end_id() / options_.action_dim;
  // Views are FIFO and a transition's oldest frame never decreases with insertion order, so the
  // front of each view needs the oldest frame and action of that view.
  for (const FifoRing<Transition>* view : {&d1_, &d2_}) {
    if (view->empty()) continue;
    const Transition& oldest = view->front();
    keep_frame = std::min(keep_frame, oldest_frame(oldest.obs_frame, oldest.frames_into_episode));
    keep_action = std::min(keep_action, oldest.action);
  }
  if (episode_.open) {
    // What the open episode can still add: D1 at t, and the D2 window [t - K, t].
    keep_frame = std::min(keep_frame, oldest_frame(episode_.decision_frame, episode_.decision_frames_into_episode));
    if (has_d2() && episode_.window_action >= 0) {
      const std::int32_t first_into_episode = episode_.decision_frames_into_episode - options_.action_repeat + 1;
      keep_frame = std::min(keep_frame, oldest_frame(episode_.decision_frame - options_.action_repeat + 1,
                                                     first_into_episode));
      keep_action = std::min(keep_action, episode_.window_action);
    }
  }
  frames_.release_before(keep_frame);
  if (options_.physics_state_dim > 0) {
    const std::int64_t dim = options_.physics_state_dim;
    const std::int64_t physics_begin = physics_.begin_id() / dim;
    if (keep_frame > physics_begin) physics_.pop_front(static_cast<std::size_t>((keep_frame - physics_begin) * dim));
  }
  const std::int64_t actions_begin = actions_.begin_id() / options_.action_dim;
  if (keep_action > actions_begin) {
    actions_.pop_front(static_cast<std::size_t>((keep_action - actions_begin) * options_.action_dim));
  }
}

// ---- Sampling ----

void ReplayStore::prepare_batch(TransitionBatch& batch, int batch_size, ReplayView view) const {
  const bool skipped = view == ReplayView::D2;
  const auto rows = static_cast<std::size_t>(batch_size);
  const auto action_values = rows * options_.action_dim;
  batch.kind = options_.observation_kind;
  batch.batch_size = batch_size;
  batch.action_dim = options_.action_dim;
  batch.channels = options_.stacked_channels();
  const std::size_t observation_values = rows * options_.frame_stack *
                                         (options_.frame_bytes() /
                                          (options_.observation_kind == ObservationKind::Pixels ? 1 : sizeof(float)));
  if (options_.observation_kind == ObservationKind::Pixels) {
    batch.height = options_.frame_height;
    batch.width = options_.frame_width;
    batch.obs_pixels.resize(observation_values);
    batch.next_obs_pixels.resize(observation_values);
    batch.obs_states.clear();
    batch.next_obs_states.clear();
  } else {
    batch.height = 0;
    batch.width = 0;
    batch.obs_states.resize(observation_values);
    batch.next_obs_states.resize(observation_values);
    batch.obs_pixels.clear();
    batch.next_obs_pixels.clear();
  }
  batch.actions.resize(action_values);
  batch.rewards.resize(rows);
  batch.not_done.resize(rows);
  batch.env_steps.resize(rows);
  if (skipped) {
    batch.window_first_actions.resize(action_values);
    batch.window_second_actions.resize(action_values);
    batch.window_first_weights.resize(rows);
  } else {
    batch.window_first_actions.clear();
    batch.window_second_actions.clear();
    batch.window_first_weights.clear();
  }
  if (skipped && has_stored_labels()) batch.stored_labels.resize(action_values);
  else batch.stored_labels.clear();
}

const FifoRing<ReplayStore::Transition>& ReplayStore::ring(ReplayView view) const {
  if (view == ReplayView::D1) return d1_;
  if (!has_d2()) {
    usage_error("D2 is absent: {}, so there are no skipped-frame transitions",
                options_.action_repeat == 1 ? "action_repeat = 1 skips no frames"
                                            : "the store keeps decision frames only (store_skipped_frames = false)");
  }
  return d2_;
}

void ReplayStore::sample(ReplayView view, int batch_size, std::mt19937_64& generator, TransitionBatch& batch) {
  const FifoRing<Transition>& transitions = ring(view);
  if (batch_size < 1) usage_error("batch_size = {} is out of range: it must be >= 1", batch_size);
  if (static_cast<std::size_t>(batch_size) > transitions.size()) {
    usage_error("batch_size = {} is larger than {}, which holds {} transitions: sample once it holds at least a "
                "batch (more seed steps) or lower batch_size",
                batch_size, to_string(view), transitions.size());
  }
  prepare_batch(batch, batch_size, view);
  // One draw per row, in row order; each row's frames are prefetched while the row before is
  // decoded: a random frame and its reference are rarely in cache, and decoding waits on them.
  std::size_t position = uniform_index(generator, transitions.size());
  prefetch_frames(transitions[position]);
  for (int row = 0; row < batch_size; ++row) {
    const std::size_t current = position;
    if (row + 1 < batch_size) {
      position = uniform_index(generator, transitions.size());
      prefetch_frames(transitions[position]);
    }
    fill_row(transitions[current], view == ReplayView::D2 ? d2_.begin_id() + static_cast<std::int64_t>(current) : -1, row,
             batch);
  }
}

void ReplayStore::prefetch_frames(const Transition& transition) const {
  std::int64_t ids[kMaxFrameStack + 1];
  frame_ids(transition, ids);
  for (int j = 0; j <= options_.frame_stack; ++j) {
    if (j == 0 || ids[j] != ids[j - 1]) frames_.prefetch(ids[j]);
  }
}

void ReplayStore::sample_d1(int batch_size, std::mt19937_64& generator, TransitionBatch& batch) {
  sample(ReplayView::D1, batch_size, generator, batch);
}

void ReplayStore::sample_d2(int batch_size, std::mt19937_64& generator, TransitionBatch& batch) {
  sample(ReplayView::D2, batch_size, generator, batch);
}

void ReplayStore::gather(ReplayView view, const std::vector<std::int64_t>& positions, TransitionBatch& batch) {
  const FifoRing<Transition>& transitions = ring(view);
  for (std::int64_t position : positions) {
    if (position < 0 || position >= static_cast<std::int64_t>(transitions.size())) {
      throw std::out_of_range(fmt::format("ReplayStore::gather: position {} of {}, which holds {}", position,
                                          to_string(view), transitions.size()));
    }
  }
  prepare_batch(batch, static_cast<int>(positions.size()), view);
  for (std::size_t row = 0; row < positions.size(); ++row) {
    fill_row(transitions[static_cast<std::size_t>(positions[row])],
             view == ReplayView::D2 ? d2_.begin_id() + positions[row] : -1, static_cast<int>(row), batch);
  }
}

void ReplayStore::fill_row(const Transition& transition, std::int64_t d2_id, int row, TransitionBatch& batch) {
  const bool skipped = d2_id >= 0;
  const bool pixels = options_.observation_kind == ObservationKind::Pixels;
  auto* obs = pixels ? batch.obs_pixels.data() : reinterpret_cast<std::uint8_t*>(batch.obs_states.data());
  auto* next = pixels ? batch.next_obs_pixels.data() : reinterpret_cast<std::uint8_t*>(batch.next_obs_states.data());
  const std::size_t frame_bytes = options_.frame_bytes();
  const int stack = options_.frame_stack;
  const std::size_t row_bytes = frame_bytes * stack;
  const int action_dim = options_.action_dim;
  std::int64_t ids[kMaxFrameStack + 1];
  frame_ids(transition, ids);

  std::uint8_t* obs_row = obs + row * row_bytes;
  std::uint8_t* next_row = next + row * row_bytes;
  for (int j = 0; j < stack; ++j) {
    // A clamped stack repeats o_0: copy rather than decode it again.
    if (j > 0 && ids[j] == ids[j - 1]) {
      std::memcpy(obs_row + j * frame_bytes, obs_row + (j - 1) * frame_bytes, frame_bytes);
    } else {
      frames_.read(ids[j], obs_row + j * frame_bytes);
    }
  }
  // next_obs shares all but its newest frame with obs.
  std::memcpy(next_row, obs_row + frame_bytes, (stack - 1) * frame_bytes);
  frames_.read(ids[stack], next_row + (stack - 1) * frame_bytes);

  const float* first_action = &actions_.at_id(transition.action * action_dim);
  float* action_row = batch.actions.data() + row * action_dim;
  if (skipped) {
    const float* second_action = &actions_.at_id((transition.action + 1) * action_dim);
    for (int d = 0; d < action_dim; ++d) {
      batch.window_first_actions[row * action_dim + d] = first_action[d];
      batch.window_second_actions[row * action_dim + d] = second_action[d];
      action_row[d] = std::numeric_limits<float>::quiet_NaN();
    }
    batch.window_first_weights[row] = transition.first_action_weight;
    if (has_stored_labels()) {
      const float* label = &labels_.at_id(d2_id * action_dim);
      for (int d = 0; d < action_dim; ++d) batch.stored_labels[row * action_dim + d] = label[d];
    }
  } else {
    for (int d = 0; d < action_dim; ++d) action_row[d] = first_action[d];
  }
  batch.rewards[row] = transition.reward;
  batch.not_done[row] = 1.0f;
  batch.env_steps[row] = transition.env_step;
}

// ---- Physics states ----

std::pair<std::int64_t, std::int64_t> ReplayStore::newest_frame_ids(ReplayView view, std::int64_t position) const {
  const FifoRing<Transition>& transitions = ring(view);
  if (position < 0 || position >= static_cast<std::int64_t>(transitions.size())) {
    throw std::out_of_range(fmt::format("ReplayStore::newest_frame_ids: position {} of {}, which holds {}", position,
                                        to_string(view), transitions.size()));
  }
  const Transition& transition = transitions[static_cast<std::size_t>(position)];
  return {transition.obs_frame, transition.obs_frame + transition.next_frame_offset};
}

const double* ReplayStore::physics_state(std::int64_t frame_id) const {
  if (options_.physics_state_dim == 0) return nullptr;
  const std::int64_t dim = options_.physics_state_dim;
  if (frame_id * dim < physics_.begin_id() || (frame_id + 1) * dim > physics_.end_id()) {
    throw std::out_of_range(fmt::format("ReplayStore::physics_state: frame {} is not held", frame_id));
  }
  return &physics_.at_id(frame_id * dim);
}

// ---- Stored labels ----

ReplayStore::SkippedWindow ReplayStore::skipped_window(std::int64_t d2_id) const {
  if (d2_id < d2_.begin_id() || d2_id >= d2_.end_id()) {
    throw std::out_of_range(fmt::format("ReplayStore::skipped_window: D2 id {} is not held ([{}, {}))", d2_id,
                                        d2_.begin_id(), d2_.end_id()));
  }
  const Transition& transition = d2_.at_id(d2_id);
  SkippedWindow window;
  window.start_frame = transition.obs_frame;
  window.end_frame = transition.obs_frame + transition.next_frame_offset;
  const int a = options_.action_dim;
  const float* first = &actions_.at_id(transition.action * a);
  const float* second = &actions_.at_id((transition.action + 1) * a);
  window.first_action.assign(first, first + a);
  window.second_action.assign(second, second + a);
  window.first_weight = transition.first_action_weight;
  return window;
}

void ReplayStore::set_stored_label(std::int64_t d2_id, const std::vector<double>& label) {
  if (!has_stored_labels()) throw std::logic_error("ReplayStore::set_stored_label: this store keeps no labels");
  if (d2_id != next_unlabelled() || d2_id >= d2_.end_id() || label.size() != static_cast<std::size_t>(options_.action_dim)) {
    throw std::logic_error(fmt::format("ReplayStore::set_stored_label: D2 id {} with {} values; the next to label is {} "
                                       "(of {}), with {}",
                                       d2_id, label.size(), next_unlabelled(), d2_.end_id(), options_.action_dim));
  }
  float* out = &labels_.at_id(d2_id * options_.action_dim);
  for (int d = 0; d < options_.action_dim; ++d) out[d] = static_cast<float>(label[d]);
  labelled_end_ = d2_id + 1;
}

// ---- Accounting ----

std::int64_t ReplayStore::held_env_steps() const {
  std::int64_t oldest = env_steps_;
  if (!d1_.empty()) oldest = std::min(oldest, d1_.front().env_step);
  if (!d2_.empty()) oldest = std::min(oldest, d2_.front().env_step);
  return env_steps_ - oldest;
}

ReplayMemory ReplayStore::memory() const {
  ReplayMemory memory;
  memory.frames = frames_.size();
  memory.frame_payload_bytes = frames_.payload_bytes();
  memory.frame_allocated_bytes = frames_.allocated_bytes();
  memory.index_bytes = static_cast<std::int64_t>(d1_.allocated_bytes() + d2_.allocated_bytes() +
                                                 actions_.allocated_bytes() + labels_.allocated_bytes());
  memory.physics_bytes = static_cast<std::int64_t>(physics_.allocated_bytes());
  return memory;
}

}  // namespace skipframe
