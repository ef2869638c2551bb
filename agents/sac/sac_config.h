#pragma once
// SacConfig: every hyperparameter of the SAC agent (and of the IDM it may carry), with the
// reference code's values as defaults (tunglm2203/lsf_idm train.py argparse; docs/agents.md lists
// where each comes from). Torch-free, so the config layer can list and check the keys without
// LibTorch. Fill it by key with sac_settings().from_map(...) (unknown keys are refused).
#include <optional>
#include <string>
#include <vector>

#include "core/util/settings_table.h"

namespace skipframe {

struct SacConfig {
  // ---- networks ----
  int hidden_dim = 1024;          // actor and Q MLP width (2 hidden layers each)
  int feature_dim = 50;           // encoder output (FC + LayerNorm)
  int conv_layers = 4;            // 3x3 convolutions, the first with stride 2
  int conv_filters = 32;
  bool encoder_tanh = false;      // tanh after the LayerNorm (SAC-AE/DrQ); the reference has none
  int state_trunk_layers = 1;     // state observations: Linear+ReLU layers before the FC+LayerNorm
  int state_trunk_dim = 256;
  int image_size = 84;            // network input size: what the augmentation crops to
  double actor_log_std_min = -10.0;
  double actor_log_std_max = 2.0;

  // ---- SAC ----
  double discount = 0.99;
  double init_temperature = 0.1;
  std::optional<double> target_entropy;  // unset ("auto"): -|A|
  double actor_lr = 1e-3;
  double actor_beta = 0.9;        // Adam beta1 (beta2 is 0.999 everywhere)
  double critic_lr = 1e-3;        // the critic's optimizer covers its encoder too
  double critic_beta = 0.9;
  double alpha_lr = 1e-4;
  double alpha_beta = 0.5;
  double critic_tau = 0.01;       // target Q networks
  double encoder_tau = 0.05;      // target encoder
  int actor_update_freq = 2;      // actor + temperature every n full updates
  int critic_target_update_freq = 2;

  // ---- inverse dynamics model (built when the relabeler needs one) ----
  double encoder_lr = 1e-3;       // a second Adam over the critic encoder, stepped by the IDM loss
  double idm_lr = 1e-3;           // the IDM head (the reference's decoder_lr)
  int idm_hidden_dim = 256;
  int idm_hidden_layers = 1;      // reference code 1; the paper's text says 2
  std::string idm_update = "sequential";  // how the IDM step shares the update; see docs/agents.md
  int idm_updates = 1;            // IDM steps per agent step: one inside update(), the others on fresh
                                  // D1 batches (the reference's n_inv_updates)

  // ---- implementation ----
  bool channels_last = true;      // NHWC convolutions (oneDNN is ~2x faster on them here)
  int metrics_interval = 1;       // compute metrics on updates whose index is a multiple of this

  // Not a key: set by make_method when the relabeler needs an IDM (idm, idm_aux).
  bool inverse_dynamics = false;
};

// The keys, defaults, allowed values and docs; its from_map refuses unknown keys.
const SettingsTable<SacConfig>& sac_settings();

// Cross-key checks (log-std bounds ordered, ...); throws UsageError naming the keys.
void validate(const SacConfig& config);

}  // namespace skipframe
