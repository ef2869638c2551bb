// ReplayStore::save / load / clear: the checkpoint format.
//
//   header     tag, format version, the options (each checked against this store's on load)
//   counters   env steps added, the open episode's cursor and its awaiting window's rewards
//   D1, D2     first id, count, then the 40-byte transition records
//   actions    first id, count, then the float32 values
//   physics    first id, count, then the float64 simulator states kept with the frames
//   frames     the FrameStore's own section: live frames as encoded, with their references
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "buffers/replay_store.h"
#include "core/util/binary_file.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

constexpr char kTag[] = "skipframe replay store";
constexpr std::uint32_t kFormatVersion = 3;  // 2: physics states; 3: stored labels
constexpr std::uint32_t kOldestReadable = 2;

template <typename T>
void write_ring(BinaryFileWriter& out, const FifoRing<T>& ring) {
  out.write_value(ring.begin_id());
  out.write_value<std::int64_t>(static_cast<std::int64_t>(ring.size()));
  for (std::size_t i = 0; i < ring.size(); ++i) out.write_value(ring[i]);
}

template <typename T>
void read_ring(BinaryFileReader& in, FifoRing<T>& ring, std::int64_t max_count, const char* what) {
  const auto begin_id = in.read_value<std::int64_t>();
  const auto count = in.read_value<std::int64_t>();
  const auto fits = static_cast<std::int64_t>(std::min<std::uint64_t>(in.remaining() / sizeof(T), max_count));
  if (begin_id < 0 || count < 0 || count > fits) {
    usage_error("{} is corrupt: {} holds {} entries where at most {} fit", in.path().string(), what, count, fits);
  }
  ring.reset(begin_id);
  ring.reserve(static_cast<std::size_t>(count));
  for (std::int64_t i = 0; i < count; ++i) ring.push_back(in.read_value<T>());
}

// The options that decide the layout, in a fixed order, with their names for the mismatch message.
struct SavedOption {
  const char* name;
  std::int64_t value;
};

std::vector<SavedOption> layout_options(const ReplayOptions& options, std::uint32_t version) {
  std::vector<SavedOption> saved = {{"observation_kind", static_cast<std::int64_t>(options.observation_kind)},
          {"frame_height", options.frame_height},
          {"frame_width", options.frame_width},
          {"state_dim", options.state_dim},
          {"action_dim", options.action_dim},
          {"action_repeat", options.action_repeat},
          {"frame_stack", options.frame_stack},
          {"d1_capacity", options.d1_capacity},
          {"d2_capacity", options.resolved_d2_capacity()},
          {"store_skipped_frames", options.store_skipped_frames ? 1 : 0},
          {"compression", static_cast<std::int64_t>(options.compression)},
          {"reference_interval", options.reference_interval},
          {"physics_state_dim", options.physics_state_dim}};
  if (version >= 3) saved.push_back({"stored_labels", options.stored_labels ? 1 : 0});
  return saved;
}

}  // namespace

void ReplayStore::save(const std::filesystem::path& path) const {
  BinaryFileWriter out(path);
  out.write_string(kTag);
  out.write_value(kFormatVersion);
  const std::vector<SavedOption> saved = layout_options(options_, kFormatVersion);
  out.write_value<std::uint32_t>(static_cast<std::uint32_t>(saved.size()));
  for (const SavedOption& option : saved) out.write_value(option.value);

  out.write_value(env_steps_);
  out.write_value<std::uint8_t>(episode_.open ? 1 : 0);
  out.write_value(episode_.decision_frame);
  out.write_value(episode_.decision_env_step);
  out.write_value(episode_.decision_frames_into_episode);
  out.write_value(episode_.window_action);
  out.write_value<std::uint32_t>(static_cast<std::uint32_t>(window_rewards_.size()));
  for (double reward : window_rewards_) out.write_value(reward);

  write_ring(out, d1_);
  write_ring(out, d2_);
  write_ring(out, actions_);
  write_ring(out, physics_);
  if (has_stored_labels()) {
    write_ring(out, labels_);
    out.write_value(labelled_end_);
  }
  frames_.save(out);
  out.commit();
}

void ReplayStore::load(const std::filesystem::path& path) { load_file(path, 0, nullptr); }

bool ReplayStore::load_completing_physics(const std::filesystem::path& path, int missing,
                                          const PhysicsCompletion& complete) {
  return load_file(path, missing, &complete);
}

bool ReplayStore::load_file(const std::filesystem::path& path, int missing, const PhysicsCompletion* complete) {
  try {
    BinaryFileReader in(path);
    const std::string file = path.string();
    if (in.read_string(64) != kTag) usage_error("{} is not a skipframe replay store", file);
    const auto version = in.read_value<std::uint32_t>();
    if (version < kOldestReadable || version > kFormatVersion) {
      usage_error("{} is replay store format {}; this build reads formats {} to {}", file, version, kOldestReadable,
                  kFormatVersion);
    }
    if (version < 3 && options_.stored_labels) usage_error("{} is replay store format {}, which keeps no stored labels", file, version);
    const std::vector<SavedOption> expected = layout_options(options_, version);
    if (in.read_value<std::uint32_t>() != expected.size()) usage_error("{} is corrupt: unexpected option count", file);
    const std::int64_t dim = options_.physics_state_dim;
    std::int64_t saved_dim = dim;  // the file's physics state size
    for (const SavedOption& option : expected) {
      const auto value = in.read_value<std::int64_t>();
      const bool completable = std::string(option.name) == "physics_state_dim" && complete != nullptr &&
                               missing > 0 && value > 0 && value + missing == dim;
      if (completable) {
        saved_dim = value;
      } else if (value != option.value) {
        // The one a binary can change under a run: a task that began to keep its episode's model
        // values with the simulator state (Task::episode_model).
        const std::string why = std::string(option.name) == "physics_state_dim"
                                    ? ": the binary that saved it laid the task's simulator state out otherwise; "
                                      "resume or probe it with that binary"
                                    : ": load it into a store with the same options";
        usage_error("{} was saved with {} = {}; this store has {} = {}{}", file, option.name, value, option.name,
                    option.value, why);
      }
    }

    env_steps_ = in.read_value<std::int64_t>();
    episode_.open = in.read_value<std::uint8_t>() != 0;
    episode_.decision_frame = in.read_value<std::int64_t>();
    episode_.decision_env_step = in.read_value<std::int64_t>();
    episode_.decision_frames_into_episode = in.read_value<std::int32_t>();
    episode_.window_action = in.read_value<std::int64_t>();
    const auto window_size = in.read_value<std::uint32_t>();
    if (window_size > static_cast<std::uint32_t>(options_.action_repeat)) {
      usage_error("{} is corrupt: window rewards", file);
    }
    window_rewards_.resize(window_size);
    for (double& reward : window_rewards_) reward = in.read_value<double>();

    read_ring(in, d1_, options_.d1_capacity, "D1");
    read_ring(in, d2_, d2_capacity(), "D2");
    read_ring(in, actions_, std::numeric_limits<std::int32_t>::max(), "the actions");
    // Whole actions only: an action's floats are addressed from its id times action_dim.
    if (actions_.begin_id() % options_.action_dim != 0 || actions_.size() % options_.action_dim != 0) {
      usage_error("{} is corrupt: its actions are not whole {}-float records", file, options_.action_dim);
    }
    FifoRing<double> saved_physics;  // an older layout's, completed below
    if (saved_dim != dim) saved_physics.set_record_size(static_cast<std::size_t>(saved_dim));
    read_ring(in, saved_dim != dim ? saved_physics : physics_, std::numeric_limits<std::int64_t>::max() / 2,
              "the physics states");
    if (has_stored_labels()) {
      read_ring(in, labels_, d2_capacity() * options_.action_dim, "the stored labels");
      labelled_end_ = in.read_value<std::int64_t>();
      if (labels_.begin_id() != d2_.begin_id() * options_.action_dim ||
          labels_.end_id() != d2_.end_id() * options_.action_dim || labelled_end_ < 0 || labelled_end_ > d2_.end_id()) {
        usage_error("{} is corrupt: its stored labels do not match its D2 transitions", file);
      }
    }
    frames_.load(in);
    const FifoRing<double>& saved = saved_dim != dim ? saved_physics : physics_;
    if (saved_dim > 0 && (saved.begin_id() != frames_.begin_id() * saved_dim ||
                          saved.end_id() != frames_.end_id() * saved_dim)) {
      usage_error("{} is corrupt: its physics states do not match its frames", file);
    }
    if (saved_dim != dim) {
      physics_.reset(frames_.begin_id() * dim);
      physics_.reserve(static_cast<std::size_t>((frames_.end_id() - frames_.begin_id()) * dim));
      const bool states = options_.observation_kind == ObservationKind::States;
      std::vector<float> frame(states ? options_.state_dim : 0);  // a state frame's float32 values, as gather reads them
      std::vector<double> observation, state;
      for (std::int64_t f = frames_.begin_id(); f < frames_.end_id(); ++f) {
        const std::size_t first = static_cast<std::size_t>((f - frames_.begin_id()) * saved_dim);
        state.assign(&saved[first], &saved[first] + saved_dim);  // a record never wraps (FifoRing)
        observation.clear();
        if (states) {
          frames_.read(f, reinterpret_cast<std::uint8_t*>(frame.data()));
          observation.assign(frame.begin(), frame.end());
        }
        (*complete)(observation, state);
        if (static_cast<std::int64_t>(state.size()) != dim) {
          throw std::logic_error(fmt::format("ReplayStore: a completed physics state of {} values; {} expected",
                                             state.size(), dim));
        }
        for (double value : state) physics_.push_back(value);
      }
    }
    check_loaded_references(file);
    return saved_dim != dim;
  } catch (...) {
    clear();
    throw;
  }
}

// Every record a sample could index is checked against what the file holds: each transition's
// frames, actions and offsets, and the open episode's cursor. No byte of a file can then make a
// later sample read outside the store (the checkpoint's hashes refuse a damaged file before this;
// these checks hold for any file handed to load()).
void ReplayStore::check_loaded_references(const std::string& file) const {
  std::int64_t ids[kMaxFrameStack + 1];
  const std::int64_t actions_begin = actions_.begin_id() / options_.action_dim;
  const std::int64_t actions_end = actions_.end_id() / options_.action_dim;
  const int k = options_.action_repeat;
  for (const FifoRing<Transition>* view : {&d1_, &d2_}) {
    const bool skipped = view == &d2_;
    const int second_action = skipped ? 1 : 0;
    for (std::size_t i = 0; i < view->size(); ++i) {
      const Transition& t = (*view)[i];
      const bool offsets_valid = t.frames_into_episode >= 0 && t.next_frame_offset >= 1 &&
                                 t.next_frame_offset <= std::max(k, 1) && t.env_step >= 0 &&
                                 t.first_action_weight > 0.0f && t.first_action_weight <= 1.0f &&
                                 std::isfinite(t.reward);
      if (!offsets_valid) {
        usage_error("{} is corrupt: {} transition {} has impossible offsets, weight or reward", file, to_string(skipped ? ReplayView::D2 : ReplayView::D1), i);
      }
      frame_ids(t, ids);
      for (int j = 0; j <= options_.frame_stack; ++j) {
        if (ids[j] < frames_.begin_id() || ids[j] >= frames_.end_id()) {
          usage_error("{} is corrupt: {} transition {} refers to frame {}, which the file does not hold ([{}, {}))", file,
                      to_string(skipped ? ReplayView::D2 : ReplayView::D1), i, ids[j], frames_.begin_id(), frames_.end_id());
        }
      }
      if (t.action < actions_begin || t.action >= actions_end - second_action) {  // no overflow near INT64_MAX
        usage_error("{} is corrupt: {} transition {} refers to an action the file does not hold", file,
                    to_string(skipped ? ReplayView::D2 : ReplayView::D1), i);
      }
    }
  }
  if (episode_.open) {
    if (episode_.decision_frame < frames_.begin_id() || episode_.decision_frame >= frames_.end_id() ||
        episode_.decision_frames_into_episode < 0 || oldest_frame(episode_.decision_frame, episode_.decision_frames_into_episode) < frames_.begin_id() ||
        (episode_.window_action >= 0 && (episode_.window_action < actions_begin || episode_.window_action >= actions_end))) {
      usage_error("{} is corrupt: its open episode refers to frames or actions the file does not hold", file);
    }
  }
}

void ReplayStore::clear() {
  d1_.reset(0);
  d2_.reset(0);
  actions_.reset(0);
  physics_.reset(0);
  labels_.reset(0);
  labelled_end_ = 0;
  episode_ = EpisodeCursor{};
  window_rewards_.clear();
  env_steps_ = 0;
  frames_.clear();
}

}  // namespace skipframe
