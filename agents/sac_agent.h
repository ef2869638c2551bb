#pragma once
// SacAgent: pixel (or state) SAC as in the reference code (tunglm2203/lsf_idm SacRadLSFAgent,
// itself RAD/CURL-style SAC), optionally carrying the IDM of the paper on its critic encoder.
//
// One full update(batch, i) on a D1 batch, in the reference's order:
//   1. augment obs and next_obs (independent draws);
//   2. with an IDM: one IDM step on this batch (MSE to the taken actions; the IDM's optimizer and
//      a second Adam over the critic encoder, as the reference's decoder/encoder optimizers);
//   3. critic step: y = r + not_done * discount * (min Q'(s', a') - alpha log pi(a'|s')), a' ~ pi(s'),
//      Q' the target critic; loss MSE(Q1, y) + MSE(Q2, y), one Adam over critic + encoder;
//   4. if i % actor_update_freq == 0: actor step on the detached trunk features, then alpha step;
//   5. if i % critic_target_update_freq == 0: EMA of Q1/Q2 (critic_tau) and encoder (encoder_tau).
// update_critic(batch) is step 3 alone. docs/agents.md lists every deviation from the reference.
#include <ATen/core/Generator.h>
#include <torch/optim/adam.h>

#include <memory>
#include <string>
#include <vector>

#include "agents/actor.h"
#include "agents/agent.h"
#include "agents/agent_context.h"
#include "agents/critic.h"
#include "agents/inverse_dynamics_agent.h"
#include "agents/inverse_dynamics_model.h"
#include "agents/sac_config.h"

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
  void save(const std::string& path) const override;
  void load(const std::string& path) override;

  // ---- InverseDynamicsAgent ----
  bool has_inverse_dynamics() const override { return idm_ != nullptr; }
  Metrics fit_inverse_dynamics(const TransitionBatch& canonical) override;
  void infer_pseudo_actions(TransitionBatch& skipped) override;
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

 private:
  struct Inputs {
    torch::Tensor obs_pair;  // [2B, ...]: obs rows then next_obs rows
    torch::Tensor obs, next_obs;
    torch::Tensor action, reward, not_done;  // [B, |A|], [B, 1], [B, 1]
  };
  enum class Transform { Augment, Evaluation };

  Inputs inputs(const TransitionBatch& batch, Transform transform, bool with_actions);
  torch::Tensor observation_pair(const TransitionBatch& batch, Transform transform);
  torch::Tensor noise(std::int64_t rows);

  torch::Tensor td_target_from(const torch::Tensor& next_trunk_features, const torch::Tensor& next_obs,
                               const torch::Tensor& reward, const torch::Tensor& not_done, const torch::Tensor& noise);
  void critic_step(const Inputs& in, MetricsCollector& metrics);
  void regress_critic(const torch::Tensor& features, const torch::Tensor& action, const torch::Tensor& target,
                      MetricsCollector& metrics);
  void idm_step(const Inputs& in, MetricsCollector& metrics);
  void shared_idm_critic_step(const Inputs& in, bool joint, MetricsCollector& metrics);
  void actor_and_alpha_step(const torch::Tensor& obs, MetricsCollector& metrics);
  void update_targets();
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

}  // namespace skipframe
