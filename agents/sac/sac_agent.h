#pragma once
// SacAgent: pixel (or state) SAC as in the reference code (tunglm2203/lsf_idm SacRadLSFAgent,
// itself RAD/CURL-style SAC), optionally carrying the IDM of the paper on its critic encoder.
//
// One full update(batch, i) on a D1 batch, in the reference's order:
//   1. augment obs and next_obs (independent draws): inputs();
//   2. with an IDM: one IDM step on this batch (MSE to the taken actions; the IDM's optimizer and
//      a second Adam over the critic encoder, as the reference's decoder/encoder optimizers);
//   3. critic step: y = r + not_done * discount * (min Q'(s', a') - alpha log pi(a'|s')), a' ~ pi(s'),
//      Q' the target critic; loss MSE(Q1, y) + MSE(Q2, y), one Adam over critic + encoder;
//   4. if i % actor_update_freq == 0: actor step on the detached trunk features, then alpha step;
//   5. if i % critic_target_update_freq == 0: EMA of Q1/Q2 (critic_tau) and encoder (encoder_tau).
// update_critic(batch) is step 3 alone. docs/agents.md lists every deviation from the reference.
//
// The steps are building blocks a variant reuses: a subclass overrides critic_step() to change
// how the critic learns (DrQ averages its target and loss over augmentations, agents/drq/) and
// keeps everything else; td_target(), regress_critic(), actor_step(), temperature_step(),
// update_targets() and the state listing visit_state() (one symmetric save/load) are its parts.
#include <ATen/core/Generator.h>
#include <torch/optim/adam.h>

#include <memory>
#include <string>
#include <vector>

#include "agents/api/agent.h"
#include "agents/api/agent_context.h"
#include "agents/api/agent_registry.h"
#include "agents/api/inverse_dynamics_agent.h"
#include "agents/nn/actor.h"
#include "agents/nn/critic.h"
#include "agents/nn/inverse_dynamics_model.h"
#include "agents/nn/module_state.h"
#include "agents/sac/sac_config.h"

namespace skipframe {

class Augmentation;
class MetricsCollector;

class SacAgent : public Agent, public InverseDynamicsAgent {
 public:
  SacAgent(const AgentContext& context, const SacConfig& config);
  ~SacAgent() override;

  // ---- Agent ----
  std::vector<double> act(const Observation& observation, ActMode mode) override;
  Metrics update(const TransitionBatch& batch, std::int64_t update_index) override;
  Metrics update_critic(const TransitionBatch& batch) override;
  std::vector<std::string> metric_names() const override;
  std::vector<std::string> critic_metric_names() const override;
  void save(const std::string& path) const override;
  void load(const std::string& path) override;

  // ---- InverseDynamicsAgent ----
  bool has_inverse_dynamics() const override { return idm_ != nullptr; }
  int idm_steps_per_update() const override { return config_.idm_updates; }
  Metrics fit_inverse_dynamics(const TransitionBatch& canonical) override;
  void infer_pseudo_actions(TransitionBatch& batch) override;
  Metrics update_critic_with_inferred_actions(TransitionBatch& skipped) override;

  // ---- torch-level access: tests, benchmarks, strategies that share the representation ----
  const SacConfig& config() const { return config_; }
  const AgentContext& context() const { return context_; }
  const torch::Device& device() const { return device_; }
  Critic& critic() { return *critic_; }
  Critic& critic_target() { return *critic_target_; }
  Actor& actor() { return *actor_; }
  InverseDynamicsModel* inverse_dynamics() { return idm_.get(); }
  Encoder& encoder() { return *critic_->encoder; }  // the critic encoder (shared representation)
  Augmentation* augmentation() { return augmentation_.get(); }  // null for state observations
  const torch::Tensor& log_alpha() const { return log_alpha_; }
  double alpha() const;
  double target_entropy() const { return target_entropy_; }
  std::int64_t full_updates() const { return full_updates_; }
  std::int64_t critic_updates() const { return critic_updates_; }
  std::int64_t idm_updates() const { return idm_updates_; }

  // The network input for a batch's obs or next_obs under the evaluation transform (center crop).
  torch::Tensor evaluation_input(const TransitionBatch& batch, bool next) const;
  // The TD target of a critic step for network inputs next_obs [B, ...], without gradient, with
  // a' drawn from the actor with `noise` ([B, |A|] standard normal).
  torch::Tensor td_target(const torch::Tensor& next_obs, const torch::Tensor& reward, const torch::Tensor& not_done,
                          const torch::Tensor& noise);

 protected:
  // One batch as network inputs: obs and next_obs under one draw of the transform.
  struct Inputs {
    torch::Tensor obs_pair;  // [2B, ...]: obs rows then next_obs rows
    torch::Tensor obs, next_obs;
    torch::Tensor action, reward, not_done;  // [B, |A|], [B, 1], [B, 1]
  };
  enum class Transform { Augment, Evaluation };

  // Another draw of the batch's inputs (each Augment call draws fresh windows).
  Inputs inputs(const TransitionBatch& batch, Transform transform, bool with_actions);
  // Standard normal policy noise [rows, |A|] from the update generator.
  torch::Tensor noise(std::int64_t rows);

  // The critic's part of an update on `batch`, whose first draw of inputs is `in` (update() has
  // drawn it; it also serves the actor step): one TD target and one regression. A variant that
  // learns the critic otherwise overrides this alone.
  virtual void critic_step(const TransitionBatch& batch, const Inputs& in, MetricsCollector& metrics);
  // Whether critic_step() is SAC's own, so that the IDM's fused paths (which compute SAC's
  // target inline) may stand in for it; false in a subclass that overrides critic_step().
  virtual bool critic_step_is_sac() const { return true; }
  // One Adam step of MSE(Q1, target) + MSE(Q2, target) on the critic (and its encoder); records
  // the critic metrics and counts the update.
  void regress_critic(const torch::Tensor& features, const torch::Tensor& action, const torch::Tensor& target,
                      MetricsCollector& metrics);
  // Backward and step of an already computed critic loss (a variant's own objective).
  void step_critic(const torch::Tensor& loss);
  // The actor's step on the detached trunk features; returns the sampled actions' log-probabilities,
  // which the temperature step after it reads.
  torch::Tensor actor_step(const torch::Tensor& obs, MetricsCollector& metrics);
  void temperature_step(const torch::Tensor& log_prob, MetricsCollector& metrics);
  void update_targets();
  void count_critic_update() { ++critic_updates_; }

  // Lists every piece of state under its checkpoint key, for save and load alike; a variant that
  // adds state calls this first and then visits its own.
  virtual void visit_state(ModuleStateVisitor& visitor);

  // The agent's metric names beyond SAC's (a variant's own diagnostics).
  virtual std::vector<std::string> extra_metric_names() const { return {}; }

  Critic& online_critic() { return *critic_; }

 private:
  torch::Tensor observation_pair(const TransitionBatch& batch, Transform transform);
  torch::Tensor td_target_from(const torch::Tensor& next_trunk_features, const torch::Tensor& next_obs,
                               const torch::Tensor& reward, const torch::Tensor& not_done, const torch::Tensor& noise);
  void idm_step(const Inputs& in, MetricsCollector& metrics);
  void shared_idm_critic_step(const Inputs& in, bool joint, MetricsCollector& metrics);
  torch::Tensor pseudo_actions(const TransitionBatch& skipped);
  void write_actions(const torch::Tensor& actions, TransitionBatch& batch) const;
  void check_batch(const TransitionBatch& batch, bool needs_actions) const;
  torch::Tensor layout_tensor() const;

  AgentContext context_;
  SacConfig config_;
  torch::Device device_;
  int input_size_ = 0;  // network input height/width (pixels)
  std::unique_ptr<Augmentation> augmentation_;

  std::shared_ptr<Critic> critic_, critic_target_;
  std::shared_ptr<Actor> actor_;
  std::shared_ptr<InverseDynamicsModel> idm_;
  torch::Tensor log_alpha_;  // float64 0-dim, as the reference's torch.tensor(np.log(...))
  double target_entropy_ = 0.0;

  std::unique_ptr<torch::optim::Adam> actor_optimizer_, critic_optimizer_, alpha_optimizer_;
  std::unique_ptr<torch::optim::Adam> encoder_optimizer_, idm_optimizer_;  // with an IDM only
  std::vector<torch::Tensor> actor_parameters_, encoder_and_idm_parameters_;

  at::Generator update_generator_;  // policy noise of the updates
  at::Generator act_generator_;     // policy noise of act(), so acting does not shift the updates

  std::int64_t full_updates_ = 0, critic_updates_ = 0, idm_updates_ = 0;
};

// SAC's config for a build request: its settings and the IDM the relabeler needs.
SacConfig sac_config_for(const AgentBuildOptions& options);

}  // namespace skipframe
