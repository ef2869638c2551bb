// `oracle`: each skipped-frame transition is labelled with the best constant action for its window,
// found by replaying the window on the simulator from its stored physics state: the same search and
// the same objective as the pseudo-action probe's `best` candidate (envs/constant_action_search.h),
// started from the window average. An upper bound on what any label could give, which only a
// simulator allows: no method that learns from frames alone could produce these labels.
//
// A label is computed once, when its window closes (on_windows_closed, after the agent step that
// closes it), stored with its transition (ReplayOptions::stored_labels), checkpointed with the
// store and resumed exactly. The objective counts each qpos and qvel coordinate in units of its
// spread over the recorded end states of every D2 transition labelled so far (floored at 1e-6,
// as the probe's): a running Welford estimate, checkpointed with the trainer's state.
#include <cmath>
#include <stdexcept>

#include "agents/api/method_spec.h"
#include "agents/api/relabeler_registry.h"
#include "buffers/replay_store.h"
#include "buffers/window_average.h"
#include "core/util/state_archive.h"
#include "envs/constant_action_search.h"

namespace skipframe {
namespace {

constexpr double kMinimumScale = 1e-6;

class OracleRelabeler : public Relabeler {
 public:
  std::string name() const override { return "oracle"; }
  RelabelerNeeds needs() const override {
    RelabelerNeeds needs;
    needs.skipped_frames = true;
    needs.physics_states = true;
    needs.stored_labels = true;
    return needs;
  }
  void bind(Agent& agent, const std::string&) override { set_agent(agent); }

  void on_windows_closed() override {
    ReplayStore* store = resources().store;
    PhysicsReplay* physics = resources().physics;
    if (store == nullptr || physics == nullptr || !store->has_stored_labels() || !store->has_physics()) {
      throw std::logic_error("relabeler 'oracle' needs a store with stored labels and physics states, and a simulator");
    }
    const EnvSpec& spec = physics->spec();
    const int coordinates = spec.physics_qpos_dim + spec.physics_qvel_dim;
    if (mean_.empty()) {
      mean_.assign(coordinates, 0.0);
      m2_.assign(coordinates, 0.0);
    }
    std::vector<double> start, scale(coordinates), initial(spec.action_dim);
    for (std::int64_t id = store->next_unlabelled(); id < store->d2_end_id(); ++id) {
      const ReplayStore::SkippedWindow window = store->skipped_window(id);
      const double* end_state = store->physics_state(window.end_frame) + 1;  // qpos, qvel follow the time
      ++count_;
      for (int d = 0; d < coordinates; ++d) {
        const double delta = end_state[d] - mean_[d];
        mean_[d] += delta / static_cast<double>(count_);
        m2_[d] += delta * (end_state[d] - mean_[d]);
        scale[d] = std::max(std::sqrt(m2_[d] / static_cast<double>(count_)), kMinimumScale);
      }
      const double* start_state = store->physics_state(window.start_frame);
      start.assign(start_state, start_state + spec.physics_state_dim);
      for (int d = 0; d < spec.action_dim; ++d) {
        initial[d] = window_average(window.first_weight, window.first_action[d], window.second_action[d]);
      }
      store->set_stored_label(id, best_constant_action(*physics, start, end_state, scale.data(),
                                                       store->options().action_repeat, initial));
    }
  }

  void label(TransitionBatch& skipped) override {
    if (skipped.stored_labels.size() != static_cast<std::size_t>(skipped.batch_size) * skipped.action_dim) {
      throw std::logic_error("relabeler 'oracle': the batch carries no stored labels (a D2 batch of a store with "
                             "ReplayOptions::stored_labels)");
    }
    for (const float value : skipped.stored_labels) {
      if (std::isnan(value)) throw std::logic_error("relabeler 'oracle': a D2 transition was sampled before its label was stored");
    }
    skipped.actions = skipped.stored_labels;
  }

  Metrics update_critic_on_skipped(TransitionBatch& skipped) override {
    Metrics metrics = Relabeler::update_critic_on_skipped(skipped);
    if (!metrics.empty()) metrics["pseudo_action_distance"] = mean_distance_to_window_average(skipped);
    return metrics;
  }
  std::vector<std::string> metric_names() const override { return {"pseudo_action_distance"}; }

  void save_state(StateArchiveWriter& archive) const override {
    archive.put_int("relabeler.oracle.count", count_);
    archive.put_doubles("relabeler.oracle.mean", mean_);
    archive.put_doubles("relabeler.oracle.m2", m2_);
  }
  void load_state(const StateArchiveReader& archive) override {
    count_ = archive.get_int("relabeler.oracle.count");
    mean_ = archive.get_doubles("relabeler.oracle.mean");
    m2_ = archive.get_doubles("relabeler.oracle.m2");
    if (count_ < 0 || mean_.size() != m2_.size()) usage_error("{} is corrupt: the oracle's scale", archive.source());
  }

 private:
  std::int64_t count_ = 0;  // end states seen, and their running mean and sum of squared deviations
  std::vector<double> mean_, m2_;
};

const RelabelerRegistration registration{"oracle", [](const RelabelerSettings&) { return std::make_unique<OracleRelabeler>(); }, {}, 50};
const MethodRegistration sac_oracle{{"sac_oracle", "sac", "center_crop", "oracle", 1, "skipped frames labelled by the best constant action, found on the simulator (an upper bound)"}, 50};
const MethodRegistration rad_oracle{{"rad_oracle", "sac", "random_crop", "oracle", 1, "RAD crop, skipped frames with simulator-searched labels (an upper bound)"}, 90};

}  // namespace
}  // namespace skipframe
