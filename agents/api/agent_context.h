#pragma once
// AgentContext: what an agent is built for, beyond its hyperparameters: the observation layout of
// the batches it will see, the action size, the augmentation, the device and the seed. The trainer
// fills it from the env spec and the buffers' frame stack; make_method fills the rest from the
// method. Torch-free.
#include <cstdint>
#include <map>
#include <string>

#include "envs/env.h"

namespace skipframe {

struct AgentContext {
  ObservationKind kind = ObservationKind::Pixels;
  int channels = 9;     // pixels: F*3 stacked planes; states: F*state_dim
  int height = 100;     // stored (rendered) frame size, pixels only
  int width = 100;
  int action_dim = 1;   // actions live in [-1, 1]^action_dim
  std::string augmentation = "center_crop";  // a name from augmentation_names(); pixels only
  std::map<std::string, std::string> augmentation_settings;  // its [augment] keys, as text
  std::string device = "cpu";                // "cpu", "cuda" or "cuda:N"
  std::uint64_t seed = 1;                    // network init, policy noise, augmentation draws
};

}  // namespace skipframe
