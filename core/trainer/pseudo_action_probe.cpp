#include "core/trainer/pseudo_action_probe.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <utility>

#include "agents/inverse_dynamics_agent.h"
#include "buffers/uniform_index.h"
#include "core/errors.h"

namespace skipframe {
namespace {

// A coordinate whose recorded end state never varies over the samples still counts, in units of
// this floor, rather than dividing by zero.
constexpr double kMinimumScale = 1e-6;

// One candidate's K actions for one sample.
using ActionSequence = std::vector<std::vector<double>>;

std::vector<double> row_of(const std::vector<float>& values, int row, int width) {
  return std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(row) * width,
                             values.begin() + static_cast<std::ptrdiff_t>(row + 1) * width);
}

ActionSequence held(const std::vector<double>& action, int k) { return ActionSequence(k, action); }

// Names of the compared coordinates, qpos then qvel: "qpos <joint>", with "[i]" for the i-th of a
// joint's several coordinates (a free joint's 7 positions and 6 velocities).
std::vector<std::string> coordinate_names(const mjModel& model) {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(model.nq + model.nv));
  for (const bool velocity : {false, true}) {
    const int total = velocity ? model.nv : model.nq;
    for (int j = 0; j < model.njnt; ++j) {
      const int begin = velocity ? model.jnt_dofadr[j] : model.jnt_qposadr[j];
      int end = total;
      for (int other = 0; other < model.njnt; ++other) {
        const int address = velocity ? model.jnt_dofadr[other] : model.jnt_qposadr[other];
        if (address > begin) end = std::min(end, address);
      }
      const char* joint = mj_id2name(&model, mjOBJ_JOINT, j);
      const std::string name = fmt::format("{} {}", velocity ? "qvel" : "qpos", joint ? joint : fmt::format("joint{}", j));
      for (int i = begin; i < end; ++i) names.push_back(end - begin > 1 ? fmt::format("{}[{}]", name, i - begin) : name);
    }
  }
  return names;
}

double median_of(std::vector<double> values) {
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle), values.end());
  if (values.size() % 2 == 1) return values[middle];
  const double upper = values[middle];
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle)));
}

// Golden-section steps per coordinate and sweeps over the coordinates: the bracket shrinks to
// 0.618^20 (1e-4) of the action range per coordinate.
constexpr int kSearchSteps = 20;
constexpr int kSearchSweeps = 2;

// The constant action with the lowest `cost`, searched from `start` one coordinate at a time
// (golden section within the bounds); a point replaces the best only when it is better, so the
// result is never worse than `start`. A local search, not a proof of optimality.
template <typename Cost>
std::vector<double> best_constant_action(const std::vector<double>& start, const std::vector<double>& low,
                                         const std::vector<double>& high, const Cost& cost) {
  constexpr double kInverseGolden = 0.6180339887498949;
  std::vector<double> best = start;
  double best_cost = cost(best);
  std::vector<double> trial = best;
  const auto cost_at = [&](std::size_t d, double value) {
    trial = best;
    trial[d] = value;
    const double c = cost(trial);
    if (c < best_cost) {
      best_cost = c;
      best = trial;
    }
    return c;
  };
  for (int sweep = 0; sweep < kSearchSweeps; ++sweep) {
    for (std::size_t d = 0; d < best.size(); ++d) {
      double lo = low[d], hi = high[d];
      double x1 = hi - kInverseGolden * (hi - lo), x2 = lo + kInverseGolden * (hi - lo);
      double f1 = cost_at(d, x1), f2 = cost_at(d, x2);
      for (int step = 0; step < kSearchSteps; ++step) {
        if (f1 < f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - kInverseGolden * (hi - lo);
          f1 = cost_at(d, x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + kInverseGolden * (hi - lo);
          f2 = cost_at(d, x2);
        }
      }
    }
  }
  return best;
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

const std::vector<std::string>& probe_candidate_names() {
  static const std::vector<std::string> names = {"recorded", "idm", "average", "best", "hold", "random"};
  return names;
}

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

ProbeResult probe_pseudo_actions(ReplayStore& store, DmcEnv& env, Agent& agent, const ProbeOptions& options) {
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
  std::mt19937_64 generator(options.seed);
  std::vector<std::int64_t> positions(n);
  for (std::int64_t& position : positions) {
    position = static_cast<std::int64_t>(uniform_index(generator, static_cast<std::size_t>(population)));
  }
  TransitionBatch batch;
  store.gather(ReplayView::D2, positions, batch);

  auto* inverse_dynamics = dynamic_cast<InverseDynamicsAgent*>(&agent);
  const bool has_idm =
      options.include_idm && inverse_dynamics != nullptr && inverse_dynamics->has_inverse_dynamics();
  if (has_idm) inverse_dynamics->infer_pseudo_actions(batch);

  std::vector<std::string> names;
  for (const std::string& name : probe_candidate_names()) {
    if (name == "idm" && !has_idm) continue;
    if (name == "best" && !options.include_best) continue;
    names.push_back(name);
  }

  // Coordinates compared: qpos and qvel, which follow the time at index 0.
  const int first = 1;
  const int coordinates = spec.physics_qpos_dim + spec.physics_qvel_dim;
  const std::vector<std::string> coordinate_name = coordinate_names(*env.physics().model());
  if (static_cast<int>(coordinate_name.size()) != coordinates) {
    usage_error("cannot probe: the env's model has {} qpos and qvel coordinates, its spec {}", coordinate_name.size(),
                coordinates);
  }
  std::vector<std::vector<double>> targets(n);  // recorded end states, [n][coordinates]
  std::vector<std::pair<std::int64_t, std::int64_t>> frames(n);  // frame ids of o_u and o_{u+K}
  // Per candidate: each sample's state error, the worst sample, and the sum of the pixel errors.
  std::vector<std::vector<double>> state_errors(names.size(), std::vector<double>(n));
  std::vector<WorstSample> worst(names.size());
  std::vector<double> pixel_totals(names.size(), 0.0);

  const std::size_t frame_bytes = spec.frame_bytes();
  std::vector<std::uint8_t> frame(pixels ? frame_bytes : 0);
  std::vector<double> start(static_cast<std::size_t>(replay.physics_state_dim));
  std::vector<double> reached;
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  // The recorded end states first: their spread scales each coordinate, and the search for the
  // best constant action minimises the same normalised error the table reports.
  for (int i = 0; i < n; ++i) {
    frames[i] = store.newest_frame_ids(ReplayView::D2, positions[i]);
    const double* end_state = store.physics_state(frames[i].second);
    targets[i].assign(end_state + first, end_state + first + coordinates);
  }
  // Each coordinate's spread over the recorded end states of the samples, or of every D2
  // transition drawn from.
  std::vector<const double*> spread_states;
  if (options.scale == ProbeScale::D2) {
    spread_states.reserve(static_cast<std::size_t>(population));
    for (std::int64_t j = 0; j < population; ++j) {
      spread_states.push_back(store.physics_state(store.newest_frame_ids(ReplayView::D2, j).second) + first);
    }
  } else {
    for (const std::vector<double>& target : targets) spread_states.push_back(target.data());
  }
  const double count = static_cast<double>(spread_states.size());
  std::vector<double> scale(coordinates, 0.0);
  for (int d = 0; d < coordinates; ++d) {
    double mean = 0.0;
    for (const double* state : spread_states) mean += state[d];
    mean /= count;
    double variance = 0.0;
    for (const double* state : spread_states) variance += (state[d] - mean) * (state[d] - mean);
    scale[d] = std::max(std::sqrt(variance / count), kMinimumScale);
  }

  for (int i = 0; i < n; ++i) {
    const double* start_state = store.physics_state(frames[i].first);
    start.assign(start_state, start_state + replay.physics_state_dim);
    const auto roll_out = [&](const ActionSequence& sequence) {
      env.restore_physics(start);
      for (const std::vector<double>& action : sequence) env.step_physics(action);
      env.physics().flat_state(reached);
    };
    // Sum over coordinates of ((reached - recorded) / scale)^2 for the state reached last.
    const auto squared_error = [&] {
      double squared = 0.0;
      for (int d = 0; d < coordinates; ++d) {
        const double normalised = (reached[first + d] - targets[i][d]) / scale[d];
        squared += normalised * normalised;
      }
      return squared;
    };
    const auto held_cost = [&](const std::vector<double>& action) {
      roll_out(held(action, k));
      return squared_error();
    };

    const std::vector<double> first_action = row_of(batch.window_first_actions, i, a);
    const std::vector<double> second_action = row_of(batch.window_second_actions, i, a);
    const double weight = batch.window_first_weights[i];
    // The window's first action drove K - l of the K steps: weight = (K - l) / K.
    const int first_steps = static_cast<int>(std::lround(weight * k));
    std::vector<double> average(a), random(a);
    for (int d = 0; d < a; ++d) {
      average[d] = weight * first_action[d] + (1.0 - weight) * second_action[d];
      random[d] = spec.action_low[d] + unit(generator) * (spec.action_high[d] - spec.action_low[d]);
    }

    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string& name = names[c];
      ActionSequence sequence;
      if (name == "recorded") {
        sequence = held(first_action, first_steps);
        sequence.insert(sequence.end(), k - first_steps, second_action);
      } else if (name == "idm") {
        sequence = held(row_of(batch.actions, i, a), k);
      } else if (name == "average") {
        sequence = held(average, k);
      } else if (name == "best") {
        sequence = held(best_constant_action(average, spec.action_low, spec.action_high, held_cost), k);
      } else if (name == "hold") {
        sequence = held(first_action, k);
      } else {
        sequence = held(random, k);
      }
      roll_out(sequence);
      const double error = std::sqrt(squared_error() / coordinates);
      state_errors[c][i] = error;
      if (i == 0 || error > worst[c].state_error) {
        int largest = 0;
        for (int d = 1; d < coordinates; ++d) {
          if (std::abs(reached[first + d] - targets[i][d]) / scale[d] >
              std::abs(reached[first + largest] - targets[i][largest]) / scale[largest]) {
            largest = d;
          }
        }
        worst[c] = {error,  positions[i], batch.env_steps[i], k - first_steps, coordinate_name[largest],
                    reached[first + largest] - targets[i][largest], scale[largest]};
      }

      if (i < rendered) {
        env.render_into(frame.data());
        // The stored o_{u+K} is next_obs's newest frame.
        const std::uint8_t* stored = batch.next_obs_pixels.data() +
                                     static_cast<std::size_t>(i) * batch.channels * batch.height * batch.width +
                                     (replay.frame_stack - 1) * frame_bytes;
        std::uint64_t absolute = 0;
        for (std::size_t b = 0; b < frame_bytes; ++b) absolute += std::abs(int(frame[b]) - int(stored[b]));
        pixel_totals[c] += static_cast<double>(absolute) / (255.0 * static_cast<double>(frame_bytes));
      }
    }
  }

  ProbeResult result;
  result.samples = n;
  result.scale = options.scale;
  result.pixel_samples = rendered;
  result.action_repeat = k;
  result.env_steps = store.env_steps_added();
  for (std::size_t c = 0; c < names.size(); ++c) {
    CandidateError error;
    double total = 0.0;
    for (const double value : state_errors[c]) total += value;
    error.state_error = total / n;
    error.median_state_error = median_of(state_errors[c]);
    error.worst = worst[c];
    if (rendered > 0) error.pixel_error = pixel_totals[c] / rendered;
    result.candidates[names[c]] = error;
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
  nlohmann::json candidates = nlohmann::json::object();
  for (const std::string& name : probe_candidate_names()) {
    const auto found = result.candidates.find(name);
    if (found == result.candidates.end()) {
      candidates[name] = nullptr;
      continue;
    }
    nlohmann::json entry;
    entry["state_error"] = found->second.state_error;
    entry["median_state_error"] = found->second.median_state_error;
    const WorstSample& worst = found->second.worst;
    entry["worst"] = {{"state_error", worst.state_error}, {"d2_position", worst.d2_position},
                      {"env_step", worst.env_step},       {"offset", worst.offset},
                      {"coordinate", worst.coordinate},   {"deviation", worst.deviation},
                      {"scale", worst.scale}};
    entry["pixel_error"] = found->second.pixel_error ? nlohmann::json(*found->second.pixel_error) : nlohmann::json();
    candidates[name] = entry;
  }
  json["candidates"] = candidates;
  return json;
}

}  // namespace skipframe
