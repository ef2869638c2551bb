#pragma once
// PseudoActionProbe: how well a candidate action explains a skipped-frame transition, measured on
// the simulator instead of through returns.
//
// For a D2 transition s_u -> s_{u+K} (u = t + l inside the window [t, t + K]) the env really
// applied a_t for K - l control steps and then a_{t+K} for l. The probe restores the physics
// state stored with o_u, applies one candidate action K times with the task's own step sequence
// (DmcEnv::step_physics) and compares the state it reaches with the one stored with o_{u+K}:
//
//   recorded  the real sequence (a_t x (K - l), a_{t+K} x l): the zero-error check
//   <label>   every registered relabeler's labels, under its probe_name(): average (the window
//             average of prior work), idm (the agent's IDM, when it carries one), oracle (the
//             labels an oracle run stored), and any relabeler added later, with no edit here.
//             A relabeler the run's agent or store cannot serve is left out.
//   best      the constant action that comes closest, searched per sample from the average
//             (envs/constant_action_search.h): how good any one label could be
//   hold      a_t, the action being applied at u
//   random    uniform in the action bounds
//
// Each candidate's error is also split into its qpos part and its qvel part (position_error,
// velocity_error: the same root mean square over those coordinates only), and reward_error is
// |the rewards summed along the replayed window - the recorded sum|. policy_distance is how far a
// constant candidate lies from what the run's policy does there: the root mean square over action
// dimensions of (the candidate's action - the agent's mean action at o_u). The d1 view scores the
// candidates that apply on D1 windows (constant actions, known exactly): recorded (0 by
// construction), the relabelers that label canonical batches (an IDM: its accuracy on its own
// training distribution) and random, so that D1 accuracy and D2 transfer can be told apart.
//
// state_error: per sample, the root mean square over the qpos and qvel coordinates of
// (reached - recorded) / scale, each coordinate's scale being the standard deviation of the
// recorded end states (so every coordinate counts alike, whatever its units) over the probed
// samples (ProbeScale::Samples) or over every D2 transition the probe draws from (ProbeScale::D2:
// a coordinate that moves in few windows, a brick lying still in nearly all, then does not get a
// scale near zero from the 256 drawn ones, which lets one window that moves it swamp the mean);
// averaged over samples, with the median and the worst sample beside the mean, which one
// wild sample can dominate (a contact that goes another way under one candidate). pixel_error (pixel runs, the first pixel_samples samples): the
// mean absolute difference, in [0, 1], between the rendered reached state and the stored frame
// o_{u+K}. The probe draws from its own generator: it never changes what training samples.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agents/api/agent.h"
#include "buffers/replay_store.h"
#include "envs/physics_replay.h"

namespace skipframe {

// Whose recorded end states give each coordinate its scale.
enum class ProbeScale {
  Samples,  // the probed samples' (the default, and what runs log unless run.probe_scale = "d2")
  D2,       // every D2 transition the probe draws from (all held, or the d2_oldest oldest)
};
// "samples" or "d2".
std::string probe_scale_name(ProbeScale scale);
// UsageError naming `what` (a setting or an option), the value and the choices for anything else.
ProbeScale parse_probe_scale(const std::string& text, const std::string& what);

struct ProbeOptions {
  int samples = 256;        // D2 transitions, drawn uniformly with replacement
  int pixel_samples = 32;   // of those (the first ones), how many are rendered for pixel_error
  std::uint64_t seed = 0;   // the probe's own generator
  // Draw only from the d2_oldest oldest D2 transitions held (0: from all of them). While nothing
  // has left the D2 ring, that is exactly what D2 held when it had d2_oldest transitions.
  std::int64_t d2_oldest = 0;
  std::int64_t d1_oldest = 0;  // the same for the d1 view's draws from D1
  // false: no candidate whose labels come from a model that trains on (an IDM): probing an
  // earlier env step from a later checkpoint cannot give that step's labels back.
  bool include_trained_labels = true;
  bool include_d1 = true;  // also the d1 view
  // false: no best candidate. Its search replays each sample 44 x (action dims) + 2 times, the
  // other candidates once each, so it is most of what a probe costs; leaving it out changes no
  // other candidate's numbers (the samples and the random actions are drawn the same).
  bool include_best = true;
  // false: no transfer (LabelTransfer), which keeps reached states and replays the held windows;
  // the other numbers are unchanged. The trainer logs none, so it asks for none.
  bool include_transfer = true;
  // false: no policy_distance (one forward pass of the actor a sample and view).
  bool include_policy_distance = true;
  ProbeScale scale = ProbeScale::Samples;
  // false: the store's simulator states lack the episode's model values (an older binary's
  // layout, completed with other values: EnvSpec::episode_model_in_dynamics is false). The states
  // replay exactly, the rewards, observations and frames do not: every reward_error is NaN, no
  // pixel_error is given, and the held windows (LabelTransfer) are not measured.
  bool episode_model_stored = true;
};

// The sample with the largest state error of a candidate, and the coordinate that contributed most.
struct WorstSample {
  double state_error = 0.0;
  std::int64_t d2_position = 0;  // 0 = the oldest D2 transition held
  std::int64_t env_step = 0;     // global env step of its o_u
  int offset = 0;                // l = u - t, the env steps since the window's decision
  std::string coordinate;        // "qpos <joint>" or "qvel <joint>", "[i]" for a joint's i-th of several
  double deviation = 0.0;        // reached - recorded in that coordinate, in its own units
  double scale = 0.0;            // that coordinate's scale (the recorded end states' spread)
};

struct CandidateError {
  double state_error = 0.0;         // the mean over samples
  double median_state_error = 0.0;  // the median over samples
  double position_error = 0.0;      // the mean over samples of the qpos coordinates' part
  double velocity_error = 0.0;      // and of the qvel coordinates'
  double reward_error = 0.0;        // mean |replayed reward sum - recorded reward sum|
  WorstSample worst;
  std::optional<double> pixel_error;  // absent when nothing was rendered
  // The mean over samples of the RMS over action dimensions of (the candidate's action - the
  // agent's mean action at the sample's start observation); absent for a candidate that is not
  // one action held (D2's recorded) or when not asked for (ProbeOptions::include_policy_distance).
  std::optional<double> policy_distance;
};

// How well a label that also labels D1 (an IDM) transfers from D1 to D2, every state in the D2
// view's scale. On D1 the recorded action is the exact constant label, so the label's error there
// is its distance from the right answer. On D2 no constant label is exact (the window switches
// action inside it), so its error holds a floor; best stands in for the best constant label, and
// the label's distance from best's outcome is the comparable part: to first order its error
// squared is best's squared plus this distance squared, so their difference understates it.
//
// The held windows separate the two things a D1-to-D2 gap can hold: from each D2 sample's start
// state, the window's first action a_t held for K steps. Such a window is constant, as D1's are,
// so its right label is known (a_t); it starts where D2's windows start; and the IDM never trained
// on it. Against the D1 error it shows the IDM's generalisation gap, against the D2 distance the
// cost of the switching action. Measured for state runs with one frame a stack (the label's input
// is then the observation of the held end state alone).
struct LabelTransfer {
  double d1_state_error = 0.0;       // D1: mean RMS of (reached - recorded end state) / D2's scale
  double d2_state_from_best = 0.0;   // D2: mean RMS of (reached - the state best's action reached) / scale
  double d1_action_error = 0.0;      // D1: mean RMS over action dimensions of (label - recorded action)
  double d2_action_from_best = 0.0;  // D2: mean RMS over action dimensions of (label - best's action)
  std::optional<double> held_state_error;   // held: mean RMS of (reached - the held end state) / D2's scale
  std::optional<double> held_action_error;  // held: mean RMS over action dimensions of (label - a_t)
};

struct ProbeResult {
  int samples = 0;
  ProbeScale scale = ProbeScale::Samples;
  int pixel_samples = 0;
  int action_repeat = 0;
  std::int64_t env_steps = 0;  // env steps the store had taken in when probed
  // By candidate name (probe_candidate_names()); only those that applied.
  std::map<std::string, CandidateError> candidates;
  // The d1 view (ProbeOptions::include_d1): recorded, the relabelers that label canonical
  // batches, random; the same samples count, drawn from D1. worst.d2_position is then a D1
  // position and worst.offset 0.
  std::map<std::string, CandidateError> d1_candidates;
  // By label, for each label scored in both views, when best and the d1 view were probed.
  std::map<std::string, LabelTransfer> transfer;
};

// The seed of the trainer's probe at `env_steps` of a run seeded `run_seed`: a stream of its own,
// a function of the two only, so that a resumed run probes what the uninterrupted one did, and a
// later checkpoint can probe again what the trainer probed (skipframe probe --as-of-env-step).
std::uint64_t in_training_probe_seed(int run_seed, std::int64_t env_steps);

// The candidate names, in the order tables list them: recorded, the registered relabelers' probe
// names (registry order), best, hold, random.
std::vector<std::string> probe_candidate_names();
// Those the d1 view can hold: recorded, the relabelers that label canonical batches, random.
std::vector<std::string> probe_d1_candidate_names();

// Why `store` cannot be probed (no D2, no physics states, D2 empty), or an empty string.
std::string probe_unavailable_reason(const ReplayStore& store);

// Probes `store` on `env` (an env of the store's task, with the run's render settings: it is
// stepped and rendered, and an Env needs reset() before it is used as one again). The relabelers
// are bound to `agent` (an IDM's labels are its). UsageError when probe_unavailable_reason() is
// not empty, samples < 1, or d2_oldest is negative or more than D2 holds.
ProbeResult probe_pseudo_actions(ReplayStore& store, PhysicsReplay& env, Agent& agent, const ProbeOptions& options);

// {"samples": N, "scale": "samples" or "d2", "pixel_samples": P, "action_repeat": K, "env_steps": E,
// "candidates": {"recorded": {"state_error": mean, "median_state_error": m, "position_error": p,
// "velocity_error": v, "reward_error": r, "worst": {"state_error", "d2_position", "env_step", "offset",
// "coordinate", "deviation", "scale"}, "pixel_error": y or null, "policy_distance": d or null}, ...,
// "idm": {...} or null},
// "d1": {"recorded": {...}, "idm": {...} or null, "random": {...}} or null,
// "transfer": {"idm": {"d1_state_error", "d2_state_from_best", "d1_action_error", "d2_action_from_best",
// "held_state_error", "held_action_error" (null where not measured)}} or null}; reward_error is null
// where ProbeOptions::episode_model_stored is false.
nlohmann::json probe_json(const ProbeResult& result);

}  // namespace skipframe
