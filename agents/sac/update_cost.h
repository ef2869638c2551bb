#pragma once
// The arithmetic of a critic update and the machine's practical ceiling for it, for `bench
// update`. Torch-free header.
#include "agents/api/agent_context.h"
#include "agents/sac/sac_config.h"

namespace skipframe {

// Analytic FLOPs (a multiply-add counts 2) of one critic update of SacAgent at `batch`:
//   forwards: the online trunk of s' (the TD target's a'), the target encoder of s', the online
//   encoder of s (with gradient); the encoder heads (FC + LayerNorm), the actor MLP on s', the
//   target Q MLPs on s', the online Q MLPs on s;
//   backward: weight and input gradients of the online Q MLPs, its encoder head and its trunk
//   (weight gradients in every layer, input gradients in all but the first, whose input is the
//   observation).
// Element-wise work (ReLU, LayerNorm, Adam, augmentation) is not counted: it is what separates the
// update's rate from the convolution ceiling.
double critic_update_flops(const AgentContext& context, const SacConfig& config, int batch);

// FLOPs of one forward of the largest convolution the pixel trunk runs after its first layer
// (filters -> filters, 3x3, stride 1, on the first layer's output), at `batch`.
double large_conv_forward_flops(const SacConfig& config, int batch);

// The measured rate, in GFLOP/s, of that convolution's forward (the layout SacAgent uses, no
// gradient) on the current LibTorch threads: best of `repeats` after a warm-up. The practical
// ceiling of the critic update's rate, which is made of such convolutions and their gradients.
double measure_large_conv_gflops(const SacConfig& config, int batch, int repeats = 10);

// The rate, in GFLOP/s, at which this LibTorch runs exactly the convolution work of one pixel
// critic update, each kernel measured alone on the update's own shapes: every layer's forward
// three times (online s', target s', online s), its weight gradient, and its input gradient for
// all but the first layer. Backward kernels run slower than forwards (oneDNN's weight gradient
// in particular), so this is the ceiling for an update made of nothing but these convolutions;
// the update also runs linear layers, element-wise ops and the optimizer.
double measure_conv_mix_gflops(const AgentContext& context, const SacConfig& config, int batch, int repeats = 5);

}  // namespace skipframe
