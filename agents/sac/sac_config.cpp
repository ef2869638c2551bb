#include "agents/sac/sac_config.h"

namespace skipframe {

namespace {

bool positive(double v) { return v > 0.0; }
bool unit_interval_open_closed(double v) { return v > 0.0 && v <= 1.0; }
bool beta(double v) { return v >= 0.0 && v < 1.0; }
bool any_finite(double v) { return v == v && v > -1e300 && v < 1e300; }

SettingsTable<SacConfig> build_table() {
  SettingsTable<SacConfig> t("agent setting");
  t.add("hidden_dim", &SacConfig::hidden_dim, 1, 1 << 16, "width of the actor and Q MLPs (two hidden layers)")
      .add("feature_dim", &SacConfig::feature_dim, 1, 1 << 16, "encoder output size (FC + LayerNorm)")
      .add("conv_layers", &SacConfig::conv_layers, 1, 16, "3x3 convolutions in the pixel encoder, the first with stride 2")
      .add("conv_filters", &SacConfig::conv_filters, 1, 1024, "filters per convolution")
      .add("encoder_tanh", &SacConfig::encoder_tanh,
           "tanh after the encoder's LayerNorm (SAC-AE, DrQ); the reference code (output_logits) has none")
      .add("state_trunk_layers", &SacConfig::state_trunk_layers, 0, 8,
           "state observations: Linear+ReLU layers before the encoder's FC + LayerNorm")
      .add("state_trunk_dim", &SacConfig::state_trunk_dim, 1, 1 << 16, "width of those layers")
      .add("image_size", &SacConfig::image_size, 8, 4096, "network input size in pixels: what the augmentation crops to")
      .add("actor_log_std_min", &SacConfig::actor_log_std_min, "a number", any_finite, "lower bound of the actor's log-std")
      .add("actor_log_std_max", &SacConfig::actor_log_std_max, "a number", any_finite, "upper bound of the actor's log-std")
      .add("discount", &SacConfig::discount, "in (0, 1]", unit_interval_open_closed, "discount per agent step")
      .add("init_temperature", &SacConfig::init_temperature, "> 0", positive, "initial entropy temperature alpha")
      .add_custom(
          "target_entropy", "float", "auto or a number",
          [](SacConfig& c, const std::string& text) {
            if (settings_text::unquote(text) == "auto") {
              c.target_entropy.reset();
              return true;
            }
            double v = 0.0;
            if (!settings_text::parse_double(text, &v) || !any_finite(v)) return false;
            c.target_entropy = v;
            return true;
          },
          [](const SacConfig& c) {
            return c.target_entropy ? settings_text::format_double(*c.target_entropy) : std::string("auto");
          },
          "entropy target of the temperature update; auto = -|A|")
      .add("actor_lr", &SacConfig::actor_lr, "> 0", positive, "actor Adam learning rate")
      .add("actor_beta", &SacConfig::actor_beta, "in [0, 1)", beta, "actor Adam beta1")
      .add("critic_lr", &SacConfig::critic_lr, "> 0", positive, "critic Adam learning rate (covers the critic encoder)")
      .add("critic_beta", &SacConfig::critic_beta, "in [0, 1)", beta, "critic Adam beta1")
      .add("alpha_lr", &SacConfig::alpha_lr, "> 0", positive, "temperature Adam learning rate")
      .add("alpha_beta", &SacConfig::alpha_beta, "in [0, 1)", beta, "temperature Adam beta1")
      .add("critic_tau", &SacConfig::critic_tau, "in (0, 1]", unit_interval_open_closed, "EMA rate of the target Q networks")
      .add("encoder_tau", &SacConfig::encoder_tau, "in (0, 1]", unit_interval_open_closed, "EMA rate of the target encoder")
      .add("actor_update_freq", &SacConfig::actor_update_freq, 1, 1 << 20, "actor and temperature update every n full updates")
      .add("critic_target_update_freq", &SacConfig::critic_target_update_freq, 1, 1 << 20,
           "soft target update every n full updates")
      .add("encoder_lr", &SacConfig::encoder_lr, "> 0", positive,
           "learning rate of the IDM loss's own Adam over the critic encoder (reference encoder_lr)")
      .add("idm_lr", &SacConfig::idm_lr, "> 0", positive, "IDM head Adam learning rate (reference decoder_lr)")
      .add("idm_hidden_dim", &SacConfig::idm_hidden_dim, 1, 1 << 16, "IDM hidden width")
      .add("idm_hidden_layers", &SacConfig::idm_hidden_layers, 1, 8,
           "IDM hidden layers (Linear, LayerNorm, ReLU each); the reference code has 1")
      .add("idm_update", &SacConfig::idm_update, {"sequential", "shared_forward", "joint"},
           "sequential: the reference's separate IDM step before the critic step; shared_forward: one encoder "
           "forward serves both losses, separate optimizers; joint: one backward of critic + IDM loss "
           "(docs/agents.md)")
      .add("idm_updates", &SacConfig::idm_updates, 1, 64,
           "IDM steps per agent step: one inside the full update, the others on fresh D1 batches (the "
           "reference's n_inv_updates)")
      .add("channels_last", &SacConfig::channels_last, "NHWC convolutions (faster with oneDNN)")
      .add("metrics_interval", &SacConfig::metrics_interval, 1, 1 << 30,
           "full updates whose index (critic-only and IDM steps: whose count) is a multiple of this return metrics; each costs a device sync");
  return t;
}

}  // namespace

const SettingsTable<SacConfig>& sac_settings() {
  static const SettingsTable<SacConfig> table = build_table();
  return table;
}

void validate(const SacConfig& config) {
  if (!(config.actor_log_std_min < config.actor_log_std_max)) {
    usage_error("agent settings 'actor_log_std_min' = {} and 'actor_log_std_max' = {}: the minimum must be below the maximum",
                config.actor_log_std_min, config.actor_log_std_max);
  }
  const std::vector<std::string> modes = {"sequential", "shared_forward", "joint"};
  bool known = false;
  for (const std::string& m : modes) known = known || m == config.idm_update;
  if (!known) usage_error("agent setting 'idm_update' = '{}' is not allowed: expected one of sequential, shared_forward, joint", config.idm_update);
}

}  // namespace skipframe
