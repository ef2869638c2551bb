#pragma once
// ReplayStore: one FrameStore and the two replay buffers of the method as index views over it,
// D1 (canonical transitions) and D2 (skipped-frame transitions). docs/replay_store.md states the
// semantics ("Exact semantics") and the memory arithmetic ("Where the bytes go").
//
// Indices. Within an episode, env step e = 0 is the reset frame o_0 and r_e is the reward of the
// step that led to o_e. The agent decides at t = 0, K, 2K, ... and repeats a_t for K env steps.
//   stack(u)     = (o_{u-(F-1)K}, ..., o_{u-K}, o_u), oldest first; an index below 0 reads o_0
//   D1 at t      : obs stack(t), action a_t, reward r_{t+1} + ... + r_{t+K}, next_obs stack(t+K)
//   D2 at u = t+l: l = 1..K-1: obs stack(u), reward r_{u+1} + ... + r_{u+K}, next_obs stack(u+K),
//                  and the two actions of its window: a_t with weight (K-l)/K, a_{t+K} with l/K
//   not_done is 1 in both (DMC episodes end by time limit only: infinite bootstrap).
// When. D1 at t is added with the agent step that starts at t. D2 at t+l needs a_{t+K} and
// o_{t+K+l}, so the window [t, t+K] is added with the agent step that starts at t+K: nothing
// reaches D2 before an episode's second decision, and no D2 transition crosses an episode.
// The end of an episode. The final agent step may be cut short by the time limit (T = t + n with
// n < K, e.g. 250 steps at K = 8): D1 at t is still added, with the n rewards r_{t+1..T} and a
// next_obs whose newest frame is o_T in place of o_{t+K}, i.e. (o_{t-(F-2)K}, ..., o_t, o_T): the
// frames the agent would have stacked, as in the reference code's FrameStack. Of the window before
// it, only D2 at l <= n exist (the others would need frames past T); the final window has no
// second action, so it never yields D2 (nor does it when n = K).
// Decision frames only (ReplayOptions::store_skipped_frames = false). Only o_0, o_K, o_2K, ... and
// o_T are stored; D1 is as above; D2 is absent. K = 1 has no skipped frames: D2 is absent too.
//
// Physics. With ReplayOptions::physics_state_dim > 0 each stored frame also keeps the env step's
// simulator state (TimeStep::physics, float64), dropped together with the frame.
// Memory. Each frame is stored once, encoded by the FrameStore; a transition is a 40-byte record
// (frame id, episode offset, action id, reward, weight) whose stacks are computed when sampled.
// D1 and D2 are FIFO rings of their own capacities: the oldest transition leaves first, and a
// frame or action is dropped once no transition left in either ring, nor any transition the open
// episode can still produce, refers to it.
//
// Sampling is uniform with replacement within one view, from a caller-owned std::mt19937_64 (the
// same generator state gives the same batch), into a TransitionBatch whose arrays are sized on
// first use and then reused: a call allocates nothing. A ReplayStore is not thread-safe: even
// sampling uses its codec's contexts.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "buffers/fifo_ring.h"
#include "buffers/frame_store.h"
#include "buffers/replay_options.h"
#include "buffers/transition_batch.h"
#include "envs/action_repeat.h"
#include "envs/env.h"

namespace skipframe {

enum class ReplayView {
  D1,  // canonical transitions at decision steps
  D2,  // skipped-frame transitions between them
};
const char* to_string(ReplayView view);

struct ReplayMemory {
  std::int64_t frames = 0;                 // frames held
  std::int64_t physics_bytes = 0;          // the physics states kept with them (allocated)
  std::int64_t frame_payload_bytes = 0;    // their encodings (anchors and raw frames in full)
  std::int64_t frame_allocated_bytes = 0;  // the frame store's blocks and index
  std::int64_t index_bytes = 0;            // D1, D2 and the actions
  std::int64_t total_bytes() const { return frame_allocated_bytes + index_bytes + physics_bytes; }
};

class ReplayStore {
 public:
  explicit ReplayStore(const ReplayOptions& options);  // validates (UsageError)

  // ---- Feeding, by the trainer, in env order ----
  // Starts an episode with its reset frame o_0 (pixels or state, per the options). An episode
  // still open is abandoned: the transitions it could still have produced are never added.
  void begin_episode(const TimeStep& first);
  // One agent step of the open episode: its action and its K frames with their rewards (fewer
  // frames only when the time limit ends the episode inside the repeat; `last` closes it). In
  // decision-only mode just the final frame needs pixels. Adds D1 at the step's start and the D2
  // window before it.
  void add_agent_step(const AgentStep& step);
  bool episode_open() const { return episode_.open; }

  // ---- The views ----
  bool has_d2() const { return options_.has_d2(); }
  std::int64_t d1_size() const { return static_cast<std::int64_t>(d1_.size()); }
  std::int64_t d2_size() const { return static_cast<std::int64_t>(d2_.size()); }
  std::int64_t d1_capacity() const { return options_.d1_capacity; }
  std::int64_t d2_capacity() const { return options_.resolved_d2_capacity(); }

  // A uniform batch of `batch_size` transitions from D1 or D2 (1 <= batch_size <= its size, else
  // a UsageError). D1 batches: actions a_t; the window arrays empty. D2 batches:
  // window_first_actions a_t, window_second_actions a_{t+K}, window_first_weights (K-l)/K, and
  // actions NaN until a relabeler writes the pseudo-actions, so that a missing relabel step
  // cannot go unnoticed.
  void sample_d1(int batch_size, std::mt19937_64& generator, TransitionBatch& batch);
  void sample_d2(int batch_size, std::mt19937_64& generator, TransitionBatch& batch);
  void sample(ReplayView view, int batch_size, std::mt19937_64& generator, TransitionBatch& batch);
  // The transitions at `positions` of a view (0 = the oldest held), in that order, laid out as
  // sample() lays them out: for inspection, tests and debugging tools.
  void gather(ReplayView view, const std::vector<std::int64_t>& positions, TransitionBatch& batch);
  // Sizes `batch` as sampling does on first use, e.g. to wrap its arrays as tensors beforehand.
  void prepare_batch(TransitionBatch& batch, int batch_size, ReplayView view) const;

  // ---- Physics states (ReplayOptions::physics_state_dim > 0) ----
  // Frame ids of a transition's newest obs frame o_u and of next_obs's newest frame (o_{u+K} in
  // D2), and the simulator state stored with a frame: physics_state_dim values, or nullptr when
  // the store keeps none. For the pseudo-action probe, which restores o_u and steps to o_{u+K}.
  std::pair<std::int64_t, std::int64_t> newest_frame_ids(ReplayView view, std::int64_t position) const;
  const double* physics_state(std::int64_t frame_id) const;
  bool has_physics() const { return options_.physics_state_dim > 0; }

  // ---- Stored labels (ReplayOptions::stored_labels) ----
  // One label per D2 transition, written once, in order, after its window closes; D2 batches carry
  // it in TransitionBatch::stored_labels (NaN while unwritten). D2 transitions are addressed here by
  // global id: one per transition ever added, the oldest held is d2_begin_id().
  bool has_stored_labels() const { return options_.stored_labels && has_d2(); }
  std::int64_t d2_end_id() const { return d2_.end_id(); }
  // The first D2 transition without its label: [next_unlabelled(), d2_end_id()) await one.
  std::int64_t next_unlabelled() const { return std::max(labelled_end_, d2_.begin_id()); }
  // What labelling a D2 transition needs: the frames of o_u and o_{u+K} (physics_state() of each),
  // its window's two actions and the first's weight (K - l) / K.
  struct SkippedWindow {
    std::int64_t start_frame = 0, end_frame = 0;
    std::vector<double> first_action, second_action;
    double first_weight = 1.0;
  };
  SkippedWindow skipped_window(std::int64_t d2_id) const;
  // Writes the label of next_unlabelled() (std::logic_error for any other id or size).
  void set_stored_label(std::int64_t d2_id, const std::vector<double>& label);

  // ---- Accounting ----
  std::int64_t env_steps_added() const { return env_steps_; }
  // Env steps from the oldest transition held (in either view) to the newest env step added.
  std::int64_t held_env_steps() const;
  ReplayMemory memory() const;
  const ReplayOptions& options() const { return options_; }

  // ---- Checkpoints ----
  // Everything: frames as encoded, both views, actions, counters, the open episode. Streamed to
  // a temporary file and renamed over `path`. load() requires a store built with the same
  // options (a UsageError names the first that differs); if it fails, the store is left empty.
  void save(const std::filesystem::path& path) const;
  void load(const std::filesystem::path& path);
  // Completes one stored simulator state that lacks its last values: `state` holds the saved ones,
  // to which it appends the rest; `observation` is that frame's state observation (empty in a
  // pixel store).
  using PhysicsCompletion = std::function<void(const std::vector<double>& observation, std::vector<double>& state)>;
  // As load(), but also takes a file whose physics states lack their last `missing` values: one
  // saved by a binary that did not yet keep the task's episode model values with the simulator state
  // (EnvSpec::episode_model_dim). Each of its states is completed by `complete`. True when one was.
  bool load_completing_physics(const std::filesystem::path& path, int missing, const PhysicsCompletion& complete);
  void clear();

 private:
  // One transition of either view; its frames are found from the newest obs frame, how far into
  // its episode that frame is (the clamp), and the frame stack spacing.
  struct Transition {
    std::int64_t obs_frame = 0;   // frame id of o_u
    std::int64_t env_step = 0;    // global env step of o_u
    std::int64_t action = 0;      // action id of a_t (D2: the window's first; the second is + 1)
    std::int32_t frames_into_episode = 0;  // frame ids from the episode's o_0 to o_u
    std::int32_t next_frame_offset = 0;    // frame ids from o_u to next_obs's newest frame
    float reward = 0.0f;
    float first_action_weight = 1.0f;  // D1: 1; D2: (K - l) / K
  };

  // Where the open episode stands: at decision t, before its agent step is added.
  struct EpisodeCursor {
    bool open = false;
    std::int64_t decision_frame = 0;  // frame id of o_t
    std::int64_t decision_env_step = 0;
    std::int32_t decision_frames_into_episode = 0;
    std::int64_t window_action = -1;  // id of a_{t-K}, whose D2 window awaits a_t; -1 at t = 0
  };

  std::int64_t append_frame(const TimeStep& time_step, bool starts_episode);  // frame and physics
  std::int64_t append_frame_data(const TimeStep& time_step, bool starts_episode);
  std::int64_t push_action(const std::vector<double>& action);
  void push(FifoRing<Transition>& view, std::int64_t capacity, const Transition& transition);
  // Frame ids of a transition: ids[0..F-1] its obs stack oldest first, ids[F] next_obs's newest.
  void frame_ids(const Transition& transition, std::int64_t* ids) const;
  std::int64_t oldest_frame(std::int64_t frame, std::int32_t frames_into_episode) const;
  void release_unneeded();
  bool load_file(const std::filesystem::path& path, int missing, const PhysicsCompletion* complete);
  void check_loaded_references(const std::string& file) const;
  const FifoRing<Transition>& ring(ReplayView view) const;  // UsageError when D2 is absent
  // `d2_id`: the transition's global D2 id (its stored label), -1 for D1.
  void fill_row(const Transition& transition, std::int64_t d2_id, int row, TransitionBatch& batch);
  void prefetch_frames(const Transition& transition) const;

  ReplayOptions options_;
  int spacing_;  // frame ids between stacked frames: K, or 1 with decision frames only
  FrameStore frames_;
  FifoRing<Transition> d1_;
  FifoRing<Transition> d2_;
  FifoRing<double> physics_;  // frame id f occupies [f * physics_state_dim, (f + 1) * physics_state_dim)
  FifoRing<float> actions_;  // action id a occupies elements [a * action_dim, (a + 1) * action_dim)
  FifoRing<float> labels_;   // stored labels: D2 id d occupies [d * action_dim, (d + 1) * action_dim)
  std::int64_t labelled_end_ = 0;  // D2 ids below it have their stored label
  EpisodeCursor episode_;
  std::vector<double> window_rewards_;   // r_{t-K+1..t}: the first half of the awaiting D2 window
  std::vector<std::uint8_t> state_frame_;  // scratch: a state vector as float32 bytes
  std::int64_t env_steps_ = 0;
};

}  // namespace skipframe
