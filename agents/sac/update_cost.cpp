#include "agents/sac/update_cost.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>

namespace skipframe {
namespace {

// Output side of a 3x3 convolution without padding.
int conv_output_size(int input, int stride) { return (input - 3) / stride + 1; }

double linear_flops(double in, double out) { return 2.0 * in * out; }

// A Q network: Linear(feature + |A| -> hidden), Linear(hidden -> hidden), Linear(hidden -> 1).
double q_forward_flops(const SacConfig& c, int action_dim) {
  return linear_flops(c.feature_dim + action_dim, c.hidden_dim) + linear_flops(c.hidden_dim, c.hidden_dim) +
         linear_flops(c.hidden_dim, 1);
}

// The actor MLP on trunk features through its own head: head FC, then Linear(feature -> hidden),
// Linear(hidden -> hidden), Linear(hidden -> 2|A|).
double actor_mlp_flops(const SacConfig& c, int action_dim) {
  return linear_flops(c.feature_dim, c.hidden_dim) + linear_flops(c.hidden_dim, c.hidden_dim) +
         linear_flops(c.hidden_dim, 2.0 * action_dim);
}

struct TrunkFlops {
  double forward = 0.0;
  double input_gradients = 0.0;  // all layers but the first
  double trunk_output = 0.0;     // size of the flattened trunk output (the head's input)
};

TrunkFlops pixel_trunk(const AgentContext& context, const SacConfig& c) {
  TrunkFlops t;
  int size = conv_output_size(c.image_size, 2);
  t.forward = 2.0 * context.channels * c.conv_filters * 9 * size * size;
  for (int l = 1; l < c.conv_layers; ++l) {
    size = conv_output_size(size, 1);
    const double conv = 2.0 * c.conv_filters * c.conv_filters * 9 * size * size;
    t.forward += conv;
    t.input_gradients += conv;
  }
  t.trunk_output = static_cast<double>(c.conv_filters) * size * size;
  return t;
}

TrunkFlops state_trunk(const AgentContext& context, const SacConfig& c) {
  TrunkFlops t;
  double width = context.channels;
  for (int l = 0; l < c.state_trunk_layers; ++l) {
    const double layer = linear_flops(width, c.state_trunk_dim);
    t.forward += layer;
    if (l > 0) t.input_gradients += layer;
    width = c.state_trunk_dim;
  }
  t.trunk_output = width;
  return t;
}

}  // namespace

double critic_update_flops(const AgentContext& context, const SacConfig& c, int batch) {
  const TrunkFlops trunk = context.kind == ObservationKind::Pixels ? pixel_trunk(context, c) : state_trunk(context, c);
  const double head = linear_flops(trunk.trunk_output, c.feature_dim);
  const double q = q_forward_flops(c, context.action_dim);
  const double forwards = 3 * trunk.forward      // online s' (no grad), target s', online s
                          + 2 * head             // target head of s', online head of s
                          + actor_mlp_flops(c, context.action_dim) + linear_flops(trunk.trunk_output, c.feature_dim)
                          + 2 * q                // target Q1, Q2 on s'
                          + 2 * q;               // online Q1, Q2 on s
  const double backward = 2 * 2 * q              // weight and input gradients of Q1, Q2
                          + 2 * head             // head: weight and input gradients
                          + trunk.forward        // trunk weight gradients
                          + trunk.input_gradients;
  return (forwards + backward) * batch;
}

double large_conv_forward_flops(const SacConfig& c, int batch) {
  const int input = conv_output_size(c.image_size, 2);
  const int output = conv_output_size(input, 1);
  return 2.0 * batch * c.conv_filters * c.conv_filters * 9 * output * output;
}

double measure_large_conv_gflops(const SacConfig& c, int batch, int repeats) {
  torch::NoGradGuard no_grad;
  const int input = conv_output_size(c.image_size, 2);
  const auto format = c.channels_last ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
  const torch::Tensor x = torch::rand({batch, c.conv_filters, input, input}).contiguous(format);
  const torch::Tensor w = torch::randn({c.conv_filters, c.conv_filters, 3, 3}).contiguous(format);
  const torch::Tensor bias = torch::zeros({c.conv_filters});
  torch::conv2d(x, w, bias);  // warm-up: oneDNN builds its primitive once
  double best = 1e30;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    const auto start = std::chrono::steady_clock::now();
    const torch::Tensor y = torch::conv2d(x, w, bias);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return large_conv_forward_flops(c, batch) / best / 1e9;
}

double measure_conv_mix_gflops(const AgentContext& context, const SacConfig& c, int batch, int repeats) {
  const auto format = c.channels_last ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
  const auto best_seconds = [repeats](const auto& kernel) {
    kernel();  // warm-up
    double best = 1e30;
    for (int i = 0; i < std::max(1, repeats); ++i) {
      const auto start = std::chrono::steady_clock::now();
      kernel();
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
  };
  double seconds = 0.0, flops = 0.0;
  int in_channels = context.channels, size = c.image_size;
  for (int layer = 0; layer < c.conv_layers; ++layer) {
    const int stride = layer == 0 ? 2 : 1;
    const int out_size = conv_output_size(size, stride);
    const torch::Tensor x = torch::rand({batch, in_channels, size, size}).contiguous(format);
    const torch::Tensor w = torch::randn({c.conv_filters, in_channels, 3, 3}).contiguous(format);
    const torch::Tensor bias = torch::zeros({c.conv_filters});
    const torch::Tensor grad = torch::randn({batch, c.conv_filters, out_size, out_size}).contiguous(format);
    const std::vector<std::int64_t> strides = {stride, stride}, zeros = {0, 0}, ones = {1, 1};
    const std::vector<std::int64_t> bias_sizes = {c.conv_filters};
    const auto backward = [&](bool input, bool weight) {
      return at::convolution_backward(grad, x, w, bias_sizes, strides, zeros, ones, false, zeros, 1,
                                      {input, weight, weight});
    };
    const double layer_flops = 2.0 * batch * c.conv_filters * in_channels * 9 * out_size * out_size;
    {
      torch::NoGradGuard no_grad;
      seconds += 3 * best_seconds([&] { return torch::conv2d(x, w, bias, strides); });
    }
    seconds += best_seconds([&] { return backward(false, true); });
    flops += 4 * layer_flops;
    if (layer > 0) {
      seconds += best_seconds([&] { return backward(true, false); });
      flops += layer_flops;
    }
    in_channels = c.conv_filters;
    size = out_size;
  }
  return flops / seconds / 1e9;
}

}  // namespace skipframe
