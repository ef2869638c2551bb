#include "core/trainer/pseudo_action_probe.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <utility>

#include "agents/api/relabeler_registry.h"
#include "buffers/uniform_index.h"
#include "buffers/window_average.h"
#include "core/util/errors.h"
#include "core/util/process_memory.h"
#include "envs/constant_action_search.h"

namespace skipframe {
namespace {

// A coordinate whose recorded end state never varies over the samples still counts, in units of
// this floor, rather than dividing by zero.
constexpr double kMinimumScale = 1e-6;

// One candidate's actions for one sample, one per control step.
using ActionSequence = std::vector<std::vector<double>>;

std::vector<double> row_of(const std::vector<float>& values, int row, int width) {
  return std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(row) * width,
                             values.begin() + static_cast<std::ptrdiff_t>(row + 1) * width);
}

ActionSequence held(const std::vector<double>& action, int k) { return ActionSequence(k, action); }

double median_of(std::vector<double> values) {
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle), values.end());
  if (values.size() % 2 == 1) return values[middle];
  const double upper = values[middle];
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle)));
}

// A relabeler probed under its probe name, bound to the run's agent and attached to the store.
struct LabelSource {
  std::string name;
  std::unique_ptr<Relabeler> relabeler;
};

// Every registered relabeler that can label this store's transitions for this agent, one per
// probe name; those whose needs the agent or the store cannot meet are left out.
std::vector<LabelSource> label_sources(ReplayStore& store, PhysicsReplay& env, Agent& agent, const ProbeOptions& options,
                                       bool canonical) {
  std::vector<LabelSource> sources;
  for (const std::string& relabeler_name : relabeler_names()) {
    std::unique_ptr<Relabeler> relabeler = make_relabeler(relabeler_name);
    const std::string name = relabeler->probe_name();
    if (name.empty() || (canonical && !relabeler->labels_canonical_batches())) continue;
    if (std::any_of(sources.begin(), sources.end(), [&](const LabelSource& s) { return s.name == name; })) continue;
    const RelabelerNeeds needs = relabeler->needs();
    if (needs.inverse_dynamics && !options.include_trained_labels) continue;
    if (needs.physics_states && !store.has_physics()) continue;
    if (needs.stored_labels && !store.has_stored_labels()) continue;
    try {
      relabeler->bind(agent, "the run's agent");
    } catch (const UsageError&) {
      continue;  // e.g. idm on an agent without an IDM: there are no such labels to probe
    }
    relabeler->attach(RelabelerResources{&store, &env});
    sources.push_back({name, std::move(relabeler)});
  }
  return sources;
}

// Each coordinate's spread over a set of recorded end states (nq + nv values each).
std::vector<double> coordinate_scales(const std::vector<const double*>& states, int coordinates) {
  const double count = static_cast<double>(states.size());
  std::vector<double> scale(coordinates, 0.0);
  for (int d = 0; d < coordinates; ++d) {
    double mean = 0.0;
    for (const double* state : states) mean += state[d];
    mean /= count;
    double variance = 0.0;
    for (const double* state : states) variance += (state[d] - mean) * (state[d] - mean);
    scale[d] = std::max(std::sqrt(variance / count), kMinimumScale);
  }
  return scale;
}

// Root mean square over the qpos and qvel coordinates of (reached - target) / scale.
double rms_state_error(const std::vector<double>& reached, const double* target, const std::vector<double>& scale, int qpos,
                       int qvel) {
  return std::sqrt(squared_window_error(reached, target, scale.data(), qpos, qvel).total / (qpos + qvel));
}

// Root mean square over action dimensions of x - y.
double rms_action_distance(const std::vector<double>& x, const std::vector<double>& y) {
  double squared = 0.0;
  for (std::size_t d = 0; d < x.size(); ++d) squared += (x[d] - y[d]) * (x[d] - y[d]);
  return std::sqrt(squared / static_cast<double>(x.size()));
}

// The agent's mean action at each sample's start observation (o_u).
std::vector<std::vector<double>> policy_actions(Agent& agent, const TransitionBatch& batch) {
  std::vector<std::vector<double>> actions(static_cast<std::size_t>(batch.batch_size));
  Observation observation;
  observation.kind = batch.kind;
  const std::size_t width = batch.kind == ObservationKind::Pixels
                                ? static_cast<std::size_t>(batch.channels) * batch.height * batch.width
                                : static_cast<std::size_t>(batch.channels);
  for (int i = 0; i < batch.batch_size; ++i) {
    const std::size_t from = static_cast<std::size_t>(i) * width;
    if (batch.kind == ObservationKind::Pixels) {
      observation.pixels.assign(batch.obs_pixels.begin() + from, batch.obs_pixels.begin() + from + width);
    } else {
      observation.states.assign(batch.obs_states.begin() + from, batch.obs_states.begin() + from + width);
    }
    actions[i] = agent.act(observation, ActMode::Mean);
    if (static_cast<int>(actions[i].size()) != batch.action_dim) {
      throw std::logic_error(fmt::format("probe: the agent acts with {} values, the store's actions have {}",
                                         actions[i].size(), batch.action_dim));
    }
  }
  return actions;
}

// Scores the candidates of one view over its samples: each candidate's sequences are replayed
// from the samples' start states and compared with their recorded end states.
class ViewScorer {
 public:
  // `kept`: the candidates whose reached states and actions are kept for the transfer measures
  // (reached_distance, state_error_in, action_distance); empty for none.
  ViewScorer(PhysicsReplay& env, const ReplayStore& store, const TransitionBatch& batch,
             const std::vector<std::pair<std::int64_t, std::int64_t>>& frames, const std::vector<std::int64_t>& positions,
             std::vector<double> scale, std::size_t candidates, int rendered, std::vector<bool> kept = {})
      : env_(env),
        store_(store),
        batch_(batch),
        frames_(frames),
        positions_(positions),
        scale_(std::move(scale)),
        rendered_(rendered),
        coordinate_name_(env.coordinate_names()),
        errors_(candidates, std::vector<double>(frames.size())),
        positions_error_(candidates, 0.0),
        velocities_error_(candidates, 0.0),
        rewards_error_(candidates, 0.0),
        pixel_totals_(candidates, 0.0),
        worst_(candidates),
        kept_(std::move(kept)),
        kept_reached_(candidates),
        kept_action_(candidates),
        policy_totals_(candidates, 0.0),
        policy_held_(candidates, true) {
    kept_.resize(candidates, false);
    for (std::size_t c = 0; c < candidates; ++c) {
      if (!kept_[c]) continue;
      kept_reached_[c].resize(frames.size());
      kept_action_[c].resize(frames.size());
    }
    const EnvSpec& spec = env.spec();
    qpos_ = spec.physics_qpos_dim;
    qvel_ = spec.physics_qvel_dim;
    if (static_cast<int>(coordinate_name_.size()) != qpos_ + qvel_) {
      usage_error("cannot probe: the env's model has {} qpos and qvel coordinates, its spec {}", coordinate_name_.size(),
                  qpos_ + qvel_);
    }
    if (rendered_ > 0) frame_.resize(spec.frame_bytes());
  }

  const double* target(int i) const { return store_.physics_state(frames_[i].second) + 1; }

  // The policy's action at each sample's start (policy_actions): each candidate that holds one
  // action then gets its distance from it.
  void measure_policy_distance(std::vector<std::vector<double>> policy) { policy_ = std::move(policy); }

  // Replays candidate c's sequence for sample i (offset = l, the env steps since its decision).
  void score(std::size_t c, int i, const ActionSequence& sequence, int offset) {
    const double* start_state = store_.physics_state(frames_[i].first);
    start_.assign(start_state, start_state + store_.options().physics_state_dim);
    double reward = 0.0;
    replay_window(env_, start_, sequence, reached_, &reward);
    if (kept_[c] && !sequence.empty()) {
      kept_reached_[c][i] = reached_;
      kept_action_[c][i] = sequence.front();
    }
    if (!policy_.empty()) {
      const bool one_action = std::all_of(sequence.begin(), sequence.end(), [&](const auto& x) { return x == sequence.front(); });
      policy_held_[c] = policy_held_[c] && one_action && !sequence.empty();
      if (policy_held_[c]) policy_totals_[c] += rms_action_distance(sequence.front(), policy_[i]);
    }
    const SquaredWindowError squared = squared_window_error(reached_, target(i), scale_.data(), qpos_, qvel_);
    const double error = std::sqrt(squared.total / (qpos_ + qvel_));
    errors_[c][i] = error;
    positions_error_[c] += qpos_ > 0 ? std::sqrt(squared.position / qpos_) : 0.0;
    velocities_error_[c] += qvel_ > 0 ? std::sqrt(squared.velocity / qvel_) : 0.0;
    rewards_error_[c] += std::abs(reward - static_cast<double>(batch_.rewards[i]));
    if (i == 0 || error > worst_[c].state_error) {
      const double* recorded = target(i);
      int largest = 0;
      for (int d = 1; d < qpos_ + qvel_; ++d) {
        if (std::abs(reached_[1 + d] - recorded[d]) / scale_[d] > std::abs(reached_[1 + largest] - recorded[largest]) / scale_[largest]) {
          largest = d;
        }
      }
      worst_[c] = {error, positions_[i], batch_.env_steps[i], offset, coordinate_name_[largest],
                   reached_[1 + largest] - recorded[largest], scale_[largest]};
    }
    if (i < rendered_) {
      env_.render_into(frame_.data());
      // The stored end frame is next_obs's newest frame.
      const std::size_t frame_bytes = frame_.size();
      const std::uint8_t* stored = batch_.next_obs_pixels.data() +
                                   static_cast<std::size_t>(i) * batch_.channels * batch_.height * batch_.width +
                                   (store_.options().frame_stack - 1) * frame_bytes;
      std::uint64_t absolute = 0;
      for (std::size_t b = 0; b < frame_bytes; ++b) absolute += std::abs(int(frame_[b]) - int(stored[b]));
      pixel_totals_[c] += static_cast<double>(absolute) / (255.0 * static_cast<double>(frame_bytes));
    }
  }

  // The mean over samples of the root mean square over the qpos and qvel coordinates of (the state
  // candidate a reached - the state b reached) / scale.
  double reached_distance(std::size_t a, std::size_t b, const std::vector<double>& scale) const {
    double total = 0.0;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      total += rms_state_error(kept_reached_[a][i], kept_reached_[b][i].data() + 1, scale, qpos_, qvel_);
    }
    return total / static_cast<double>(frames_.size());
  }

  // Candidate c's mean state error with each coordinate in units of `scale` (another view's).
  double state_error_in(std::size_t c, const std::vector<double>& scale) const {
    double total = 0.0;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      total += rms_state_error(kept_reached_[c][i], target(static_cast<int>(i)), scale, qpos_, qvel_);
    }
    return total / static_cast<double>(frames_.size());
  }

  // The mean over samples of the root mean square over action dimensions of (a's first action -
  // b's): of two constant labels, how far apart they are.
  double action_distance(std::size_t a, std::size_t b) const {
    double total = 0.0;
    for (std::size_t i = 0; i < frames_.size(); ++i) total += rms_action_distance(kept_action_[a][i], kept_action_[b][i]);
    return total / static_cast<double>(frames_.size());
  }

  CandidateError result(std::size_t c) const {
    const double n = static_cast<double>(frames_.size());
    CandidateError error;
    double total = 0.0;
    for (const double value : errors_[c]) total += value;
    error.state_error = total / n;
    error.median_state_error = median_of(errors_[c]);
    error.position_error = positions_error_[c] / n;
    error.velocity_error = velocities_error_[c] / n;
    error.reward_error = rewards_error_[c] / n;
    error.worst = worst_[c];
    if (rendered_ > 0) error.pixel_error = pixel_totals_[c] / rendered_;
    if (!policy_.empty() && policy_held_[c]) error.policy_distance = policy_totals_[c] / n;
    return error;
  }

 private:
  PhysicsReplay& env_;
  const ReplayStore& store_;
  const TransitionBatch& batch_;
  const std::vector<std::pair<std::int64_t, std::int64_t>>& frames_;
  const std::vector<std::int64_t>& positions_;
  std::vector<double> scale_;
  int rendered_;
  int qpos_ = 0, qvel_ = 0;
  std::vector<std::string> coordinate_name_;
  std::vector<std::vector<double>> errors_;
  std::vector<double> positions_error_, velocities_error_, rewards_error_, pixel_totals_;
  std::vector<WorstSample> worst_;
  std::vector<bool> kept_;
  std::vector<std::vector<std::vector<double>>> kept_reached_;  // [candidate][sample]: the full state reached
  std::vector<std::vector<std::vector<double>>> kept_action_;   // [candidate][sample]: the sequence's first action
  std::vector<std::vector<double>> policy_;                     // [sample]: the policy's action at o_u; empty: none
  std::vector<double> policy_totals_;
  std::vector<bool> policy_held_;  // [candidate]: every sequence so far held one action
  std::vector<double> start_, reached_;
  std::vector<std::uint8_t> frame_;
};

// The view's samples: positions drawn uniformly from the `population` oldest, their batch, their
// start and end frames, and the coordinates' scales.
struct ViewSamples {
  std::vector<std::int64_t> positions;
  TransitionBatch batch;
  std::vector<std::pair<std::int64_t, std::int64_t>> frames;
  std::vector<double> scale;
};

ViewSamples draw_samples(ReplayStore& store, ReplayView view, std::int64_t population, int n, ProbeScale scale,
                         int coordinates, std::mt19937_64& generator) {
  ViewSamples samples;
  samples.positions.resize(n);
  for (std::int64_t& position : samples.positions) {
    position = static_cast<std::int64_t>(uniform_index(generator, static_cast<std::size_t>(population)));
  }
  store.gather(view, samples.positions, samples.batch);
  samples.frames.resize(n);
  std::vector<const double*> spread;
  for (int i = 0; i < n; ++i) {
    samples.frames[i] = store.newest_frame_ids(view, samples.positions[i]);
    if (scale == ProbeScale::Samples) spread.push_back(store.physics_state(samples.frames[i].second) + 1);
  }
  if (scale == ProbeScale::D2) {
    spread.reserve(static_cast<std::size_t>(population));
    for (std::int64_t j = 0; j < population; ++j) spread.push_back(store.physics_state(store.newest_frame_ids(view, j).second) + 1);
  }
  samples.scale = coordinate_scales(spread, coordinates);
  return samples;
}

std::vector<double> uniform_action(const EnvSpec& spec, std::mt19937_64& generator) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> action(spec.action_dim);
  for (int d = 0; d < spec.action_dim; ++d) action[d] = spec.action_low[d] + unit(generator) * (spec.action_high[d] - spec.action_low[d]);
  return action;
}

std::vector<std::string> labelled(const std::vector<LabelSource>& sources) {
  std::vector<std::string> names;
  for (const LabelSource& source : sources) names.push_back(source.name);
  return names;
}

// The d1 view: D1 windows hold one action for their K steps (fewer at a time limit). Each label's
// D1 half of its transfer (LabelTransfer) goes into `transfer`, its state error in `d2_scale`.
std::map<std::string, CandidateError> probe_d1(ReplayStore& store, PhysicsReplay& env, Agent& agent,
                                               const ProbeOptions& options, std::mt19937_64& generator,
                                               const std::vector<double>& d2_scale,
                                               std::map<std::string, LabelTransfer>* transfer) {
  const EnvSpec& spec = env.spec();
  const int a = store.options().action_dim;
  const int n = options.samples;
  const int coordinates = spec.physics_qpos_dim + spec.physics_qvel_dim;
  const std::int64_t population = options.d1_oldest > 0 ? std::min(options.d1_oldest, store.d1_size()) : store.d1_size();
  ViewSamples samples = draw_samples(store, ReplayView::D1, population, n, options.scale, coordinates, generator);
  std::vector<LabelSource> sources = label_sources(store, env, agent, options, /*canonical=*/true);
  std::vector<std::vector<float>> labels;
  for (LabelSource& source : sources) {
    TransitionBatch copy = samples.batch;
    source.relabeler->label(copy);
    labels.push_back(copy.actions);
  }
  std::vector<std::string> names = {"recorded"};
  for (const std::string& name : labelled(sources)) names.push_back(name);
  names.push_back("random");
  // With a transfer to measure: recorded and the labels (random is the last).
  std::vector<bool> kept(names.size(), transfer != nullptr);
  kept.back() = false;
  ViewScorer scorer(env, store, samples.batch, samples.frames, samples.positions, samples.scale, names.size(), 0, kept);
  if (options.include_policy_distance) scorer.measure_policy_distance(policy_actions(agent, samples.batch));
  for (int i = 0; i < n; ++i) {
    // Frames are stored at every env step: the id difference is the window's steps.
    const int steps = static_cast<int>(samples.frames[i].second - samples.frames[i].first);
    const std::vector<double> action = row_of(samples.batch.actions, i, a);
    const std::vector<double> random = uniform_action(spec, generator);
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::vector<double>& chosen =
          c == 0 ? action : c + 1 == names.size() ? random : row_of(labels[c - 1], i, a);
      scorer.score(c, i, held(chosen, steps), 0);
    }
  }
  std::map<std::string, CandidateError> result;
  for (std::size_t c = 0; c < names.size(); ++c) result[names[c]] = scorer.result(c);
  for (std::size_t c = 1; transfer != nullptr && c + 1 < names.size(); ++c) {  // the labels, between recorded and random
    (*transfer)[names[c]].d1_state_error = scorer.state_error_in(c, d2_scale);
    (*transfer)[names[c]].d1_action_error = scorer.action_distance(c, 0);
  }
  return result;
}

// The held windows (LabelTransfer): each D2 sample's start, its window's first action held for K
// steps. Every label in `transfer` that labels canonical batches labels them (the batch's next
// observation is the held end state's) and gets its held errors.
void probe_held(ReplayStore& store, PhysicsReplay& env, Agent& agent, const ProbeOptions& options,
                const ViewSamples& samples, int k, std::map<std::string, LabelTransfer>& transfer) {
  const EnvSpec& spec = env.spec();
  const int n = static_cast<int>(samples.frames.size());
  const int a = spec.action_dim;
  const int qpos = spec.physics_qpos_dim, qvel = spec.physics_qvel_dim;
  const int width = samples.batch.channels;  // one frame a stack: the observation's length
  // The batch describes the held windows: one action throughout, their own end and rewards.
  TransitionBatch held_batch = samples.batch;
  held_batch.window_second_actions = held_batch.window_first_actions;
  std::fill(held_batch.window_first_weights.begin(), held_batch.window_first_weights.end(), 1.0f);
  held_batch.stored_labels.clear();
  std::vector<std::vector<double>> starts(n), ends(n), rights(n);
  std::vector<double> observation;
  for (int i = 0; i < n; ++i) {
    const double* start = store.physics_state(samples.frames[i].first);
    starts[i].assign(start, start + store.options().physics_state_dim);
    rights[i] = row_of(samples.batch.window_first_actions, i, a);
    double reward = 0.0;
    replay_window(env, starts[i], held(rights[i], k), ends[i], &reward);
    held_batch.rewards[i] = static_cast<float>(reward);
    env.physics_observation(observation);
    if (static_cast<int>(observation.size()) != width) {
      throw std::logic_error(fmt::format("probe: an observation of {} values for a batch of {}", observation.size(), width));
    }
    std::copy(observation.begin(), observation.end(), held_batch.next_obs_states.begin() + static_cast<std::ptrdiff_t>(i) * width);
  }
  std::vector<double> reached;
  for (LabelSource& source : label_sources(store, env, agent, options, /*canonical=*/true)) {
    const auto entry = transfer.find(source.name);
    if (entry == transfer.end()) continue;
    TransitionBatch copy = held_batch;
    source.relabeler->label(copy);
    double state_total = 0.0, action_total = 0.0;
    for (int i = 0; i < n; ++i) {
      const std::vector<double> label = row_of(copy.actions, i, a);
      replay_window(env, starts[i], held(label, k), reached);
      state_total += rms_state_error(reached, ends[i].data() + 1, samples.scale, qpos, qvel);
      action_total += rms_action_distance(label, rights[i]);
    }
    entry->second.held_state_error = state_total / n;
    entry->second.held_action_error = action_total / n;
  }
}

std::vector<std::string> candidate_names(bool canonical) {
  std::vector<std::string> names = {"recorded"};
  for (const std::string& relabeler_name : relabeler_names()) {
    const std::unique_ptr<Relabeler> relabeler = make_relabeler(relabeler_name);
    const std::string name = relabeler->probe_name();
    if (name.empty() || (canonical && !relabeler->labels_canonical_batches())) continue;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  if (!canonical) {
    names.push_back("best");
    names.push_back("hold");
  }
  names.push_back("random");
  return names;
}

nlohmann::json candidates_json(const std::map<std::string, CandidateError>& candidates, const std::vector<std::string>& names) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& name : names) {
    const auto found = candidates.find(name);
    if (found == candidates.end()) {
      out[name] = nullptr;
      continue;
    }
    nlohmann::json entry;
    entry["state_error"] = found->second.state_error;
    entry["median_state_error"] = found->second.median_state_error;
    entry["position_error"] = found->second.position_error;
    entry["velocity_error"] = found->second.velocity_error;
    entry["reward_error"] = found->second.reward_error;
    const WorstSample& worst = found->second.worst;
    entry["worst"] = {{"state_error", worst.state_error}, {"d2_position", worst.d2_position},
                      {"env_step", worst.env_step},       {"offset", worst.offset},
                      {"coordinate", worst.coordinate},   {"deviation", worst.deviation},
                      {"scale", worst.scale}};
    entry["pixel_error"] = found->second.pixel_error ? nlohmann::json(*found->second.pixel_error) : nlohmann::json();
    entry["policy_distance"] =
        found->second.policy_distance ? nlohmann::json(*found->second.policy_distance) : nlohmann::json();
    out[name] = entry;
  }
  return out;
}

}  // namespace

std::uint64_t in_training_probe_seed(int run_seed, std::int64_t env_steps) {
  constexpr std::uint64_t kProbeStream = 3;  // the trainer's streams 1 and 2: off_policy_trainer.cpp
  return (static_cast<std::uint64_t>(run_seed) << 32) ^ (kProbeStream << 56) ^ static_cast<std::uint64_t>(env_steps);
}

std::string probe_scale_name(ProbeScale scale) { return scale == ProbeScale::D2 ? "d2" : "samples"; }

ProbeScale parse_probe_scale(const std::string& text, const std::string& what) {
  if (text == "samples") return ProbeScale::Samples;
  if (text == "d2") return ProbeScale::D2;
  usage_error("{} = \"{}\" is not a probe scale: it must be \"samples\" (the probed samples' spread) or \"d2\" "
              "(the spread over every D2 transition drawn from)",
              what, text);
}

std::vector<std::string> probe_candidate_names() { return candidate_names(false); }

std::vector<std::string> probe_d1_candidate_names() { return candidate_names(true); }

std::string probe_unavailable_reason(const ReplayStore& store) {
  if (!store.has_d2()) {
    return store.options().action_repeat < 2
               ? "action_repeat = 1 skips no frames, so there are no skipped-frame transitions to probe"
               : "the run stored decision frames only (its method never reads D2; buffer.skipped_frames = store keeps "
                 "them)";
  }
  if (!store.has_physics()) return "the run kept no physics states (buffer.physics = false)";
  if (store.d2_size() == 0) return "D2 holds no transitions yet";
  return "";
}

ProbeResult probe_pseudo_actions(ReplayStore& store, PhysicsReplay& env, Agent& agent, const ProbeOptions& options) {
  const std::string reason = probe_unavailable_reason(store);
  if (!reason.empty()) usage_error("cannot probe pseudo-actions: {}", reason);
  if (options.samples < 1) usage_error("probe samples = {} is out of range: it must be >= 1", options.samples);
  if (options.pixel_samples < 0) {
    usage_error("probe pixel samples = {} is out of range: it must be >= 0", options.pixel_samples);
  }
  if (options.d2_oldest < 0 || options.d2_oldest > store.d2_size()) {
    usage_error("probe d2_oldest = {} is out of range: D2 holds {} transitions (0 draws from all of them)",
                options.d2_oldest, store.d2_size());
  }
  {
    // The samples' batch holds two stacks a sample: refused by name before it is allocated.
    const ReplayOptions& layout = store.options();
    const double bytes = static_cast<double>(options.samples) * 2.0 * layout.frame_stack * layout.frame_bytes();
    const std::int64_t available = available_memory_bytes();
    if (available > 0 && bytes > 0.5 * static_cast<double>(available)) {
      usage_error("probe samples = {} needs about {:.1f} GB for its transitions; this machine has {:.1f} GB available",
                  options.samples, bytes / 1e9, available / 1e9);
    }
  }
  const std::int64_t population = options.d2_oldest > 0 ? options.d2_oldest : store.d2_size();
  const EnvSpec& spec = env.spec();
  const ReplayOptions& replay = store.options();
  if (spec.physics_state_dim != replay.physics_state_dim || spec.action_dim != replay.action_dim) {
    usage_error("cannot probe: the env ({}) has {} physics values and {} actions, the store {} and {}", spec.task,
                spec.physics_state_dim, spec.action_dim, replay.physics_state_dim, replay.action_dim);
  }
  const bool pixels = replay.observation_kind == ObservationKind::Pixels;
  if (pixels && (spec.image_height != replay.frame_height || spec.image_width != replay.frame_width)) {
    usage_error("cannot probe: the env renders {}x{}, the store holds {}x{} frames", spec.image_height,
                spec.image_width, replay.frame_height, replay.frame_width);
  }

  const int k = replay.action_repeat;
  const int a = replay.action_dim;
  const int n = options.samples;
  const int rendered = pixels ? std::min(options.pixel_samples, n) : 0;
  const int coordinates = spec.physics_qpos_dim + spec.physics_qvel_dim;
  std::mt19937_64 generator(options.seed);
  ViewSamples samples = draw_samples(store, ReplayView::D2, population, n, options.scale, coordinates, generator);
  const TransitionBatch& batch = samples.batch;

  std::vector<LabelSource> sources = label_sources(store, env, agent, options, /*canonical=*/false);
  std::map<std::string, std::vector<float>> labels;
  for (LabelSource& source : sources) {
    TransitionBatch copy = batch;
    source.relabeler->label(copy);
    labels[source.name] = copy.actions;
  }
  std::vector<std::string> names;
  for (const std::string& name : probe_candidate_names()) {
    if (name == "best" && !options.include_best) continue;
    const bool built_in = name == "recorded" || name == "best" || name == "hold" || name == "random";
    if (!built_in && labels.count(name) == 0) continue;
    names.push_back(name);
  }

  // A label's transfer needs best and the d1 view: keep best's and the d1 view's labels' outcomes.
  const bool transfer_measured =
      options.include_transfer && options.include_best && options.include_d1 && store.d1_size() > 0;
  const std::vector<std::string> d1_names = probe_d1_candidate_names();
  std::vector<bool> kept(names.size(), false);
  for (std::size_t c = 0; c < names.size() && transfer_measured; ++c) {
    const bool d1_label = names[c] != "recorded" && names[c] != "random" &&
                          std::find(d1_names.begin(), d1_names.end(), names[c]) != d1_names.end();
    kept[c] = names[c] == "best" || d1_label;
  }
  ViewScorer scorer(env, store, batch, samples.frames, samples.positions, samples.scale, names.size(), rendered, kept);
  if (options.include_policy_distance) scorer.measure_policy_distance(policy_actions(agent, batch));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const std::vector<double> first_action = row_of(batch.window_first_actions, i, a);
    const std::vector<double> second_action = row_of(batch.window_second_actions, i, a);
    // The window's first action drove K - l of the K steps: weight = (K - l) / K.
    const int first_steps = static_cast<int>(std::lround(batch.window_first_weights[i] * k));
    std::vector<double> average(a), random(a);
    for (int d = 0; d < a; ++d) {
      average[d] = window_average(batch, i, d);
      random[d] = spec.action_low[d] + unit(generator) * (spec.action_high[d] - spec.action_low[d]);
    }
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string& name = names[c];
      ActionSequence sequence;
      if (name == "recorded") {
        sequence = held(first_action, first_steps);
        sequence.insert(sequence.end(), k - first_steps, second_action);
      } else if (name == "best") {
        const std::vector<double> start(store.physics_state(samples.frames[i].first),
                                        store.physics_state(samples.frames[i].first) + replay.physics_state_dim);
        sequence = held(best_constant_action(env, start, scorer.target(i), samples.scale.data(), k, average), k);
      } else if (name == "hold") {
        sequence = held(first_action, k);
      } else if (name == "random") {
        sequence = held(random, k);
      } else {
        sequence = held(row_of(labels.at(name), i, a), k);
      }
      scorer.score(c, i, sequence, k - first_steps);
    }
  }

  ProbeResult result;
  result.samples = n;
  result.scale = options.scale;
  result.pixel_samples = rendered;
  result.action_repeat = k;
  result.env_steps = store.env_steps_added();
  for (std::size_t c = 0; c < names.size(); ++c) result.candidates[names[c]] = scorer.result(c);
  if (options.include_d1 && store.d1_size() > 0) {
    std::map<std::string, LabelTransfer> transfer;
    result.d1_candidates =
        probe_d1(store, env, agent, options, generator, samples.scale, transfer_measured ? &transfer : nullptr);
    // The D2 half needs best, the floor's stand-in, beside the label.
    const auto best = std::find(names.begin(), names.end(), "best");
    for (auto& [name, label] : transfer) {
      const auto found = std::find(names.begin(), names.end(), name);
      if (best == names.end() || found == names.end()) continue;
      const auto c = static_cast<std::size_t>(found - names.begin());
      const auto b = static_cast<std::size_t>(best - names.begin());
      label.d2_state_from_best = scorer.reached_distance(c, b, samples.scale);
      label.d2_action_from_best = scorer.action_distance(c, b);
      result.transfer[name] = label;
    }
    const bool held_measurable = !pixels && replay.frame_stack == 1 && options.episode_model_stored;
    if (held_measurable && !result.transfer.empty()) probe_held(store, env, agent, options, samples, k, result.transfer);
  }
  if (!options.episode_model_stored) {
    for (auto* view : {&result.candidates, &result.d1_candidates}) {
      for (auto& entry : *view) {
        entry.second.reward_error = std::nan("");
        entry.second.pixel_error.reset();  // the frames would draw other model values
      }
    }
  }
  return result;
}

nlohmann::json probe_json(const ProbeResult& result) {
  nlohmann::json json;
  json["samples"] = result.samples;
  json["scale"] = probe_scale_name(result.scale);
  json["pixel_samples"] = result.pixel_samples;
  json["action_repeat"] = result.action_repeat;
  json["env_steps"] = result.env_steps;
  json["candidates"] = candidates_json(result.candidates, probe_candidate_names());
  json["d1"] = result.d1_candidates.empty() ? nlohmann::json() : candidates_json(result.d1_candidates, probe_d1_candidate_names());
  json["transfer"] = nlohmann::json();
  for (const auto& [name, label] : result.transfer) {
    json["transfer"][name] = {{"d1_state_error", label.d1_state_error},
                              {"d2_state_from_best", label.d2_state_from_best},
                              {"d1_action_error", label.d1_action_error},
                              {"d2_action_from_best", label.d2_action_from_best},
                              {"held_state_error", label.held_state_error ? nlohmann::json(*label.held_state_error) : nlohmann::json()},
                              {"held_action_error", label.held_action_error ? nlohmann::json(*label.held_action_error) : nlohmann::json()}};
  }
  return json;
}

}  // namespace skipframe
