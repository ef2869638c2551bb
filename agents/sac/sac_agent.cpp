#include "agents/sac/sac_agent.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/autograd.h>
#include <torch/serialize.h>

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "agents/nn/conv_trunk.h"
#include "agents/nn/fused_adam.h"
#include "agents/nn/metrics_collector.h"
#include "agents/nn/module_state.h"
#include "agents/nn/mlp_trunk.h"
#include "agents/sac/sac_losses.h"
#include "agents/nn/soft_update.h"
#include "agents/nn/tanh_gaussian.h"
#include "agents/nn/torch_device.h"
#include "agents/nn/weight_init.h"
#include "augment/augmentation.h"
#include "augment/augmentation_registry.h"
#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/phase_profile.h"
#include "core/util/process_memory.h"

namespace skipframe {

namespace {

constexpr std::int64_t kCheckpointFormat = 1;

// Distinct streams from one seed (init, update noise, act noise, augmentation).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

torch::optim::AdamOptions adam(double lr, double beta1) {
  return torch::optim::AdamOptions(lr).betas(std::make_tuple(beta1, 0.999));
}

// A CPU float tensor over a batch array without a copy (the batch outlives the update), moved to
// the device when that is not the CPU.
torch::Tensor wrap(const std::vector<float>& data, std::vector<std::int64_t> shape, const torch::Device& device) {
  torch::Tensor t = torch::from_blob(const_cast<float*>(data.data()), shape, torch::kFloat);
  return device.is_cpu() ? t : t.to(device);
}

void require_size(const char* what, std::size_t actual, std::size_t expected) {
  if (actual != expected) {
    throw std::invalid_argument(fmt::format("TransitionBatch.{} has {} values, expected {}", what, actual, expected));
  }
}

std::string int_list_text(const torch::Tensor& t) {
  std::vector<std::int64_t> values(t.numel());
  for (std::int64_t i = 0; i < t.numel(); ++i) values[i] = t[i].item<std::int64_t>();
  return fmt::format("{}", fmt::join(values, ", "));
}

}  // namespace

SacAgent::SacAgent(const AgentContext& context, const SacConfig& config)
    : context_(context), config_(config), device_(resolve_device(context.device)) {
  validate(config_);
  if (context_.action_dim < 1) usage_error("agent: action_dim = {} (expected >= 1)", context_.action_dim);
  {
    // The MLPs' weights dominate at large widths: the critic's two Q heads and their targets, the
    // actor; each with a gradient and two Adam moments. Refused before allocating, by name.
    const double h = config_.hidden_dim, f = config_.feature_dim, a = context_.action_dim;
    const double q_head = (f + a) * h + h * h + h;
    const double parameters = 4 * q_head + f * h + h * h + 2 * a * h;
    const double bytes = parameters * sizeof(float) * 4;
    const std::int64_t available = available_memory_bytes();
    if (available > 0 && bytes > static_cast<double>(available)) {
      usage_error("agent.hidden_dim = {} needs about {:.1f} GB for the networks and their optimizer state; this "
                  "machine has {:.1f} GB available",
                  config_.hidden_dim, bytes / 1e9, available / 1e9);
    }
  }
  if (context_.channels < 1) usage_error("agent: observation channels = {} (expected >= 1)", context_.channels);

  at::Generator init_generator = at::make_generator<at::CPUGeneratorImpl>(stream_seed(context_.seed, 0));
  update_generator_ = at::make_generator<at::CPUGeneratorImpl>(stream_seed(context_.seed, 1));
  act_generator_ = at::make_generator<at::CPUGeneratorImpl>(stream_seed(context_.seed, 2));

  std::shared_ptr<EncoderTrunk> trunk;
  if (context_.kind == ObservationKind::Pixels) {
    AugmentationOptions options;
    options.output_size = config_.image_size;
    options.seed = stream_seed(context_.seed, 3);
    options.settings = context_.augmentation_settings;
    augmentation_ = make_augmentation(context_.augmentation, options);
    augmentation_->set_channels_last(config_.channels_last);
    input_size_ = augmentation_->output_size(context_.height);
    if (context_.height < input_size_ || context_.width < input_size_) {
      usage_error("agent: frames of {}x{} are smaller than the network input {} (agent setting 'image_size')",
                  context_.height, context_.width, input_size_);
    }
    trunk = std::make_shared<ConvTrunk>(context_.channels, input_size_, config_.conv_layers, config_.conv_filters,
                                        config_.channels_last);
  } else {
    trunk = std::make_shared<MlpTrunk>(context_.channels, config_.state_trunk_layers, config_.state_trunk_dim);
  }
  const int a = context_.action_dim;
  auto encoder = std::make_shared<Encoder>(trunk, config_.feature_dim, config_.encoder_tanh);
  critic_ = std::make_shared<Critic>(encoder, config_.feature_dim, a, config_.hidden_dim);
  critic_target_ = std::make_shared<Critic>(encoder->make_twin(), config_.feature_dim, a, config_.hidden_dim);
  actor_ = std::make_shared<Actor>(trunk->output_dim(), config_.feature_dim, config_.encoder_tanh, config_.hidden_dim, a,
                                   config_.actor_log_std_min, config_.actor_log_std_max);
  reference_init(*critic_, init_generator);
  reference_init(*actor_, init_generator);
  hard_update(*critic_target_, *critic_);
  for (auto& p : critic_target_->parameters()) p.set_requires_grad(false);
  if (config_.inverse_dynamics) {
    idm_ = std::make_shared<InverseDynamicsModel>(config_.feature_dim, a, config_.idm_hidden_dim,
                                                  config_.idm_hidden_layers);
    reference_init(*idm_, init_generator);
  }

  critic_->to(device_);
  critic_target_->to(device_);
  actor_->to(device_);
  if (idm_) idm_->to(device_);
  log_alpha_ = torch::full({}, std::log(config_.init_temperature), torch::TensorOptions(torch::kDouble).device(device_))
                   .requires_grad_(true);
  target_entropy_ = config_.target_entropy ? *config_.target_entropy : -static_cast<double>(a);

  // The actor's optimizer covers its head and MLP; the shared trunk it reads (detached) belongs
  // to the critic. The reference's actor optimizer also lists the tied convs, but they only ever
  // get zero gradients there, so Adam never moves them.
  actor_parameters_ = actor_->parameters();
  actor_optimizer_ = std::make_unique<FusedAdam>(actor_parameters_, adam(config_.actor_lr, config_.actor_beta));
  critic_optimizer_ =
      std::make_unique<FusedAdam>(critic_->parameters(), adam(config_.critic_lr, config_.critic_beta));
  alpha_optimizer_ =
      std::make_unique<FusedAdam>(std::vector<torch::Tensor>{log_alpha_}, adam(config_.alpha_lr, config_.alpha_beta));
  if (idm_) {
    // Default Adam betas for both, as the reference's encoder_optimizer and decoder_optimizer.
    encoder_optimizer_ =
        std::make_unique<FusedAdam>(critic_->encoder->parameters(), torch::optim::AdamOptions(config_.encoder_lr));
    idm_optimizer_ = std::make_unique<FusedAdam>(idm_->parameters(), torch::optim::AdamOptions(config_.idm_lr));
    encoder_and_idm_parameters_ = critic_->encoder->parameters();
    for (const auto& p : idm_->parameters()) encoder_and_idm_parameters_.push_back(p);
  }
}

SacAgent::~SacAgent() = default;

double SacAgent::alpha() const { return std::exp(log_alpha_.item<double>()); }

// ---------------------------------------------------------------------------------------------
// Batches to tensors

void SacAgent::check_batch(const TransitionBatch& batch, bool needs_actions) const {
  if (batch.kind != context_.kind) {
    throw std::invalid_argument(fmt::format("batch holds {} but the agent was built for {}", to_string(batch.kind),
                                            to_string(context_.kind)));
  }
  const std::size_t b = static_cast<std::size_t>(batch.batch_size);
  if (batch.batch_size < 1) throw std::invalid_argument("empty TransitionBatch");
  if (batch.channels != context_.channels || batch.action_dim != context_.action_dim ||
      (batch.kind == ObservationKind::Pixels && (batch.height != context_.height || batch.width != context_.width))) {
    throw std::invalid_argument(fmt::format(
        "batch layout (channels {}, {}x{}, action_dim {}) differs from the agent's (channels {}, {}x{}, action_dim {})",
        batch.channels, batch.height, batch.width, batch.action_dim, context_.channels, context_.height, context_.width,
        context_.action_dim));
  }
  if (batch.kind == ObservationKind::Pixels) {
    const std::size_t n = b * batch.channels * batch.height * batch.width;
    require_size("obs_pixels", batch.obs_pixels.size(), n);
    require_size("next_obs_pixels", batch.next_obs_pixels.size(), n);
  } else {
    require_size("obs_states", batch.obs_states.size(), b * batch.channels);
    require_size("next_obs_states", batch.next_obs_states.size(), b * batch.channels);
  }
  if (needs_actions) require_size("actions", batch.actions.size(), b * batch.action_dim);
  require_size("rewards", batch.rewards.size(), b);
  require_size("not_done", batch.not_done.size(), b);
}

torch::Tensor SacAgent::observation_pair(const TransitionBatch& batch, Transform transform) {
  const int b = batch.batch_size;
  if (batch.kind == ObservationKind::Pixels) {
    if (transform == Transform::Augment) {
      return augmentation_->augment_pair(batch.obs_pixels.data(), batch.next_obs_pixels.data(), b, batch.channels,
                                         batch.height, batch.width, device_);
    }
    return augmentation_->evaluate_pair(batch.obs_pixels.data(), batch.next_obs_pixels.data(), b, batch.channels,
                                        batch.height, batch.width, device_);
  }
  const torch::Tensor obs = torch::from_blob(const_cast<float*>(batch.obs_states.data()), {b, batch.channels}, torch::kFloat);
  const torch::Tensor next =
      torch::from_blob(const_cast<float*>(batch.next_obs_states.data()), {b, batch.channels}, torch::kFloat);
  return torch::cat({obs, next}, 0).to(device_);
}

SacAgent::Inputs SacAgent::inputs(const TransitionBatch& batch, Transform transform, bool with_actions) {
  const std::int64_t b = batch.batch_size;
  Inputs in;
  in.obs_pair = observation_pair(batch, transform);
  in.obs = in.obs_pair.narrow(0, 0, b);
  in.next_obs = in.obs_pair.narrow(0, b, b);
  if (with_actions) in.action = wrap(batch.actions, {b, batch.action_dim}, device_);
  in.reward = wrap(batch.rewards, {b, 1}, device_);
  in.not_done = wrap(batch.not_done, {b, 1}, device_);
  return in;
}

torch::Tensor SacAgent::evaluation_input(const TransitionBatch& batch, bool next) const {
  check_batch(batch, false);
  const int b = batch.batch_size;
  if (batch.kind == ObservationKind::Pixels) {
    return augmentation_->evaluate(next ? batch.next_obs_pixels.data() : batch.obs_pixels.data(), b, batch.channels,
                                   batch.height, batch.width, device_);
  }
  const std::vector<float>& states = next ? batch.next_obs_states : batch.obs_states;
  return torch::from_blob(const_cast<float*>(states.data()), {b, batch.channels}, torch::kFloat).clone().to(device_);
}

torch::Tensor SacAgent::noise(std::int64_t rows) {
  // Drawn on the CPU generator so that a seed fixes it on every device ([B, |A|] is tiny).
  torch::Tensor eps = at::randn({rows, context_.action_dim}, update_generator_, torch::kFloat);
  return device_.is_cpu() ? eps : eps.to(device_);
}

// ---------------------------------------------------------------------------------------------
// Update pieces

torch::Tensor SacAgent::td_target_from(const torch::Tensor& next_trunk_features, const torch::Tensor& next_obs,
                                       const torch::Tensor& reward, const torch::Tensor& not_done,
                                       const torch::Tensor& eps) {
  torch::NoGradGuard no_grad;
  const auto [mu, log_std] = actor_->forward(next_trunk_features);
  const SquashedSample next = squashed_gaussian_sample(mu, log_std, eps);
  const torch::Tensor target_features = critic_target_->encoder->forward(next_obs);
  const auto [q1, q2] = critic_target_->q(target_features, next.action);
  return soft_td_target(reward, not_done, q1, q2, next.log_prob, log_alpha_.exp(), config_.discount);
}

torch::Tensor SacAgent::td_target(const torch::Tensor& next_obs, const torch::Tensor& reward,
                                  const torch::Tensor& not_done, const torch::Tensor& eps) {
  torch::NoGradGuard no_grad;
  return td_target_from(critic_->encoder->trunk->forward(next_obs), next_obs, reward, not_done, eps);
}

void SacAgent::step_critic(const torch::Tensor& loss) {
  critic_optimizer_->zero_grad();
  loss.backward();
  critic_optimizer_->step();
}

void SacAgent::regress_critic(const torch::Tensor& features, const torch::Tensor& action, const torch::Tensor& target,
                              MetricsCollector& metrics) {
  const auto [q1, q2] = critic_->q(features, action);
  const torch::Tensor loss = critic_loss(q1, q2, target);
  step_critic(loss);
  ++critic_updates_;
  metrics.add("critic_loss", loss);
  metrics.add("critic_q1", q1.mean());
  metrics.add("critic_target_q", target.mean());
}

void SacAgent::critic_step(const TransitionBatch&, const Inputs& in, MetricsCollector& metrics) {
  const torch::Tensor target = td_target(in.next_obs, in.reward, in.not_done, noise(in.reward.size(0)));
  regress_critic(critic_->encoder->forward(in.obs), in.action, target, metrics);
}

void SacAgent::idm_step(const Inputs& in, MetricsCollector& metrics) {
  const ScopedPhase phase("idm_fit");
  // One encoder forward of [obs; next_obs]: both halves get the IDM's gradient.
  const std::int64_t b = in.obs.size(0);
  const torch::Tensor z = critic_->encoder->forward(in.obs_pair);
  const torch::Tensor loss = torch::mse_loss(idm_->forward(z.narrow(0, 0, b), z.narrow(0, b, b)), in.action);
  encoder_optimizer_->zero_grad();
  idm_optimizer_->zero_grad();
  loss.backward();
  encoder_optimizer_->step();
  idm_optimizer_->step();
  ++idm_updates_;
  metrics.add("idm_loss", loss);
}

void SacAgent::shared_idm_critic_step(const Inputs& in, bool joint, MetricsCollector& metrics) {
  // Separate forwards of obs and next_obs (a batched one would send the critic's backward through
  // the next_obs half too). The online next_obs trunk features also feed the TD target's a'.
  const torch::Tensor next_trunk = critic_->encoder->trunk->forward(in.next_obs);
  const torch::Tensor next_z = critic_->encoder->head->forward(next_trunk);
  const torch::Tensor z = critic_->encoder->forward(in.obs);
  const torch::Tensor target =
      td_target_from(next_trunk.detach(), in.next_obs, in.reward, in.not_done, noise(in.reward.size(0)));
  const torch::Tensor idm_loss = torch::mse_loss(idm_->forward(z, next_z), in.action);
  const auto [q1, q2] = critic_->q(z, in.action);
  const torch::Tensor loss = critic_loss(q1, q2, target);
  if (joint) {
    critic_optimizer_->zero_grad();
    idm_optimizer_->zero_grad();
    (loss + idm_loss).backward();
    critic_optimizer_->step();
    idm_optimizer_->step();
  } else {
    // Each optimizer sees only its own loss's gradient, as in the reference.
    const std::vector<torch::Tensor> idm_grads =
        torch::autograd::grad({idm_loss}, encoder_and_idm_parameters_, {}, /*retain_graph=*/true);
    critic_optimizer_->zero_grad();
    loss.backward();
    critic_optimizer_->step();
    for (std::size_t i = 0; i < idm_grads.size(); ++i) encoder_and_idm_parameters_[i].mutable_grad() = idm_grads[i];
    encoder_optimizer_->step();
    idm_optimizer_->step();
  }
  ++critic_updates_;
  ++idm_updates_;
  metrics.add("idm_loss", idm_loss);
  metrics.add("critic_loss", loss);
  metrics.add("critic_q1", q1.mean());
  metrics.add("critic_target_q", target.mean());
}

torch::Tensor SacAgent::actor_step(const torch::Tensor& obs, MetricsCollector& metrics) {
  const ScopedPhase phase("actor");
  // One trunk forward serves the actor's and the critic's heads: the reference runs the tied convs
  // twice on the same input with the same weights. Both are detached there; the critic's head
  // gets no gradient we keep, so it runs without one.
  torch::Tensor trunk_features, critic_features;
  {
    torch::NoGradGuard no_grad;
    trunk_features = critic_->encoder->trunk->forward(obs);
    critic_features = critic_->encoder->head->forward(trunk_features);
  }
  const auto [mu, log_std] = actor_->forward(trunk_features);
  const SquashedSample sample = squashed_gaussian_sample(mu, log_std, noise(obs.size(0)));
  const auto [q1, q2] = critic_->q(critic_features, sample.action);
  const torch::Tensor alpha = log_alpha_.exp();
  const torch::Tensor loss = actor_loss(alpha, sample.log_prob, q1, q2);
  // Gradients for the actor's parameters only: the Q networks' weight gradients are not computed.
  const std::vector<torch::Tensor> grads = torch::autograd::grad({loss}, actor_parameters_);
  for (std::size_t i = 0; i < grads.size(); ++i) actor_parameters_[i].mutable_grad() = grads[i];
  actor_optimizer_->step();
  metrics.add("actor_loss", loss);
  metrics.add("alpha", alpha);
  metrics.add("actor_entropy", -sample.log_prob.mean());
  return sample.log_prob;
}

void SacAgent::temperature_step(const torch::Tensor& log_prob, MetricsCollector& metrics) {
  const ScopedPhase phase("actor");
  const torch::Tensor alpha_loss = temperature_loss(log_alpha_, log_prob, target_entropy_);
  alpha_optimizer_->zero_grad();
  alpha_loss.backward();
  alpha_optimizer_->step();
  metrics.add("alpha_loss", alpha_loss);
  metrics.add("target_entropy", target_entropy_);
}

void SacAgent::update_targets() {
  soft_update(*critic_target_->q1, *critic_->q1, config_.critic_tau);
  soft_update(*critic_target_->q2, *critic_->q2, config_.critic_tau);
  soft_update(*critic_target_->encoder, *critic_->encoder, config_.encoder_tau);
}

// ---------------------------------------------------------------------------------------------
// Agent

Metrics SacAgent::update(const TransitionBatch& batch, std::int64_t update_index) {
  check_batch(batch, true);
  MetricsCollector metrics(update_index % config_.metrics_interval == 0);
  const Inputs in = inputs(batch, Transform::Augment, true);
  if (!idm_) {
    critic_step(batch, in, metrics);
  } else if (config_.idm_update == "sequential" || !critic_step_is_sac()) {
    // A variant's own critic step runs after the IDM step: the shared and joint passes below
    // compute SAC's target inline and would stand in for it (a variant refuses those modes).
    idm_step(in, metrics);
    critic_step(batch, in, metrics);
  } else {
    shared_idm_critic_step(in, config_.idm_update == "joint", metrics);
  }
  if (update_index % config_.actor_update_freq == 0) temperature_step(actor_step(in.obs, metrics), metrics);
  if (update_index % config_.critic_target_update_freq == 0) update_targets();
  ++full_updates_;
  metrics.add("batch_reward", in.reward.mean());
  return metrics.finish();
}

Metrics SacAgent::update_critic(const TransitionBatch& batch) {
  check_batch(batch, true);
  MetricsCollector metrics(critic_updates_ % config_.metrics_interval == 0);
  critic_step(batch, inputs(batch, Transform::Augment, true), metrics);
  return metrics.finish();
}

std::vector<double> SacAgent::act(const Observation& observation, ActMode mode) {
  torch::NoGradGuard no_grad;
  torch::Tensor x;
  if (context_.kind == ObservationKind::Pixels) {
    require_size("act: observation pixels", observation.pixels.size(),
                 static_cast<std::size_t>(context_.channels) * context_.height * context_.width);
    x = augmentation_->evaluate(observation.pixels.data(), 1, context_.channels, context_.height, context_.width, device_);
  } else {
    require_size("act: observation states", observation.states.size(), static_cast<std::size_t>(context_.channels));
    x = torch::from_blob(const_cast<float*>(observation.states.data()), {1, context_.channels}, torch::kFloat).to(device_);
  }
  const auto [mu, log_std] = actor_->forward(critic_->encoder->trunk->forward(x));
  torch::Tensor action;
  if (mode == ActMode::Mean) {
    action = torch::tanh(mu);
  } else {
    torch::Tensor eps = at::randn({1, context_.action_dim}, act_generator_, torch::kFloat).to(device_);
    action = torch::tanh(mu + eps * log_std.exp());
  }
  const torch::Tensor host = action.to(torch::kCPU, torch::kDouble).contiguous();
  return std::vector<double>(host.data_ptr<double>(), host.data_ptr<double>() + host.numel());
}

// ---------------------------------------------------------------------------------------------
// InverseDynamicsAgent

Metrics SacAgent::fit_inverse_dynamics(const TransitionBatch& canonical) {
  if (!idm_) throw std::logic_error("fit_inverse_dynamics: this agent has no inverse dynamics model");
  check_batch(canonical, true);
  MetricsCollector metrics(idm_updates_ % config_.metrics_interval == 0);
  idm_step(inputs(canonical, Transform::Augment, true), metrics);
  return metrics.finish();
}

torch::Tensor SacAgent::pseudo_actions(const TransitionBatch& skipped) {
  const ScopedPhase phase("relabel");
  torch::NoGradGuard no_grad;
  const std::int64_t b = skipped.batch_size;
  const torch::Tensor z = critic_->encoder->forward(observation_pair(skipped, Transform::Evaluation));
  return idm_->forward(z.narrow(0, 0, b), z.narrow(0, b, b));
}

void SacAgent::write_actions(const torch::Tensor& actions, TransitionBatch& batch) const {
  const torch::Tensor host = actions.detach().to(torch::kCPU, torch::kFloat).contiguous();
  batch.actions.assign(host.data_ptr<float>(), host.data_ptr<float>() + host.numel());
}

void SacAgent::infer_pseudo_actions(TransitionBatch& batch) {
  if (!idm_) throw std::logic_error("infer_pseudo_actions: this agent has no inverse dynamics model");
  check_batch(batch, false);
  write_actions(pseudo_actions(batch), batch);
}

Metrics SacAgent::update_critic_with_inferred_actions(TransitionBatch& skipped) {
  if (!idm_) throw std::logic_error("update_critic_with_inferred_actions: this agent has no inverse dynamics model");
  check_batch(skipped, false);
  const bool deterministic = context_.kind == ObservationKind::States || augmentation_->is_deterministic();
  if (!deterministic || !critic_step_is_sac()) {
    // Random crops: inference needs its own center-cropped forward.
    infer_pseudo_actions(skipped);
    return update_critic(skipped);
  }
  // The training input is the evaluation input, so (all with the same online weights, as in the
  // reference): the no-grad next_obs trunk forward gives both the IDM's z' and the TD target's a',
  // and the critic's obs forward with gradient gives the IDM's z (detached).
  MetricsCollector metrics(critic_updates_ % config_.metrics_interval == 0);
  const Inputs in = inputs(skipped, Transform::Augment, false);
  torch::Tensor next_trunk, next_z;
  {
    torch::NoGradGuard no_grad;
    next_trunk = critic_->encoder->trunk->forward(in.next_obs);
    next_z = critic_->encoder->head->forward(next_trunk);
  }
  const torch::Tensor target = td_target_from(next_trunk, in.next_obs, in.reward, in.not_done, noise(skipped.batch_size));
  const torch::Tensor z = critic_->encoder->forward(in.obs);
  torch::Tensor actions;
  {
    const ScopedPhase phase("relabel");
    torch::NoGradGuard no_grad;
    actions = idm_->forward(z.detach(), next_z);  // pseudo-actions carry no gradient
  }
  regress_critic(z, actions, target, metrics);
  // Only a metrics update reads the labels back (the relabeler's distance to the window average):
  // the copy to the host is skipped on the others.
  if (metrics.active()) write_actions(actions, skipped);
  return metrics.finish();
}

// ---------------------------------------------------------------------------------------------
// Checkpoints

torch::Tensor SacAgent::layout_tensor() const {
  return torch::tensor({static_cast<std::int64_t>(context_.kind), static_cast<std::int64_t>(context_.channels),
                        static_cast<std::int64_t>(context_.height), static_cast<std::int64_t>(context_.width),
                        static_cast<std::int64_t>(context_.action_dim), static_cast<std::int64_t>(input_size_),
                        static_cast<std::int64_t>(idm_ != nullptr)},
                       torch::kInt64);
}

void SacAgent::visit_state(ModuleStateVisitor& state) {
  state.module("actor", *actor_);
  state.module("critic", *critic_);
  state.module("critic_target", *critic_target_);
  state.tensor("log_alpha", log_alpha_);
  state.optimizer("actor_optimizer", *actor_optimizer_);
  state.optimizer("critic_optimizer", *critic_optimizer_);
  state.optimizer("alpha_optimizer", *alpha_optimizer_);
  if (idm_) {
    state.module("idm", *idm_);
    state.optimizer("encoder_optimizer", *encoder_optimizer_);
    state.optimizer("idm_optimizer", *idm_optimizer_);
  }
  state.integers("counters", {&full_updates_, &critic_updates_, &idm_updates_});
  state.generator("update_generator", update_generator_);
  state.generator("act_generator", act_generator_);
  if (augmentation_) {
    state.text(
        "augmentation_generator", [this] { return augmentation_->rng_state(); },
        [this](const std::string& text) { augmentation_->set_rng_state(text); });
  }
}

void SacAgent::save(const std::string& path) const {
  ModuleStateWriter writer;
  writer.archive().write("format", torch::tensor({kCheckpointFormat}, torch::kInt64));
  writer.archive().write("layout", layout_tensor());
  // Visiting is shared with load(); the writer only reads what it is shown.
  const_cast<SacAgent*>(this)->visit_state(writer);
  // Serialised in memory, then written by the checked path: LibTorch's own file writer throws
  // from a destructor when the disk fills, which ends the process instead of reporting it.
  std::ostringstream bytes;
  try {
    writer.archive().save_to(bytes);
  } catch (const c10::Error& e) {
    usage_error("cannot serialise the agent for '{}': {}", path, e.what_without_backtrace());
  }
  write_file_atomically(path, bytes.str());
}

void SacAgent::load(const std::string& path) {
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path, device_);
  } catch (const c10::Error& e) {
    usage_error("cannot read agent checkpoint '{}': {}", path, e.what_without_backtrace());
  }
  torch::Tensor format, layout;
  try {
    archive.read("format", format);
    archive.read("layout", layout);
  } catch (const c10::Error& e) {
    usage_error("agent checkpoint '{}' is not one this agent wrote: {}", path, e.what_without_backtrace());
  }
  if (format.numel() != 1 || format.item<std::int64_t>() != kCheckpointFormat) {
    usage_error("agent checkpoint '{}' has format {}, this build reads {}", path,
                format.numel() == 1 ? format.item<std::int64_t>() : -1, kCheckpointFormat);
  }
  layout = layout.to(torch::kCPU);
  const torch::Tensor expected = layout_tensor();
  if (!layout.sizes().equals(expected.sizes()) || !torch::equal(layout, expected)) {
    usage_error("agent checkpoint '{}' was written for another observation/action layout or method: (kind, channels, "
                "height, width, action_dim, network input, has IDM) = ({}) there, ({}) here",
                path, int_list_text(layout), int_list_text(expected));
  }
  try {
    ModuleStateReader reader(archive);
    visit_state(reader);
  } catch (const c10::Error& e) {
    usage_error("agent checkpoint '{}' does not match this agent: {}", path, e.what_without_backtrace());
  } catch (const std::runtime_error& e) {
    usage_error("agent checkpoint '{}' does not match this agent: {}", path, e.what());
  }
}

std::vector<std::string> SacAgent::metric_names() const {
  std::vector<std::string> names = {"critic_loss", "critic_target_q", "actor_loss", "alpha_loss", "alpha",
                                    "actor_entropy"};
  if (idm_) names.push_back("idm_loss");
  for (const char* name : {"critic_q1", "target_entropy", "batch_reward"}) names.push_back(name);
  for (const std::string& name : extra_metric_names()) names.push_back(name);
  return names;
}

std::vector<std::string> SacAgent::critic_metric_names() const {
  return {"critic_loss", "critic_target_q", "critic_q1"};
}

SacConfig sac_config_for(const AgentBuildOptions& options) {
  SacConfig config = sac_settings().from_map(options.settings);
  config.inverse_dynamics = options.relabeler_needs.inverse_dynamics;
  return config;
}

static const AgentRegistration registration{
    "sac", [] { return sac_settings().describe(); },
    [](const AgentContext& context, const AgentBuildOptions& options) {
      return std::make_unique<SacAgent>(context, sac_config_for(options));
    },
    1.0, 10};

}  // namespace skipframe
