#pragma once
// Which code runs the agents' Adam steps (agents/nn/fused_adam.h). Torch-free header.

namespace skipframe {

// "fused" (the default) or "torch" (LibTorch's Adam step, when SKIPFRAME_ADAM=torch).
const char* adam_backend_name();

}  // namespace skipframe
