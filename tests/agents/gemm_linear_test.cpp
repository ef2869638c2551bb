// gemm_linear (agents/nn/gemm_linear.h): the same values and gradients as LibTorch's linear, for every
// combination of which inputs need a gradient, and the same parameters under GemmLinear's names.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "agents/nn/gemm_linear.h"

namespace skipframe {
namespace {

struct Grads {
  torch::Tensor output, input, weight, bias;
};

// Forward and backward of `linear` on copies of the tensors, with gradients where asked.
template <typename Linear>
Grads run(Linear linear, const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b, bool grad_x,
          bool grad_w, bool grad_b, const torch::Tensor& upstream) {
  torch::Tensor xi = x.clone().requires_grad_(grad_x), wi = w.clone().requires_grad_(grad_w);
  torch::Tensor bi = b.defined() ? b.clone().requires_grad_(grad_b) : torch::Tensor();
  Grads g;
  g.output = linear(xi, wi, bi);
  if (grad_x || grad_w || (b.defined() && grad_b)) g.output.backward(upstream);
  g.input = xi.grad();
  g.weight = wi.grad();
  if (bi.defined()) g.bias = bi.grad();
  return g;
}

void expect_close(const torch::Tensor& a, const torch::Tensor& b, const char* what) {
  ASSERT_EQ(a.defined(), b.defined()) << what;
  if (!a.defined()) return;
  ASSERT_EQ(a.sizes(), b.sizes()) << what;
  EXPECT_TRUE(torch::allclose(a, b, /*rtol=*/1e-5, /*atol=*/1e-5)) << what << ": max |diff| "
                                                                    << (a - b).abs().max().item<double>();
}

// float32 sums of 1024 products differ in their last bits with the summation order, so both
// paths are held against float64 instead: ours must be as accurate as LibTorch's own float32.
void expect_as_accurate(const torch::Tensor& ours, const torch::Tensor& torch32, const torch::Tensor& exact,
                        const char* what) {
  ASSERT_EQ(ours.defined(), exact.defined()) << what;
  ASSERT_EQ(torch32.defined(), exact.defined()) << what;
  if (!exact.defined()) return;
  ASSERT_EQ(ours.sizes(), exact.sizes()) << what;
  const double our_error = (ours.to(torch::kDouble) - exact).abs().max().item<double>();
  const double torch_error = (torch32.to(torch::kDouble) - exact).abs().max().item<double>();
  const double scale = 1.0 + exact.abs().max().item<double>();
  EXPECT_LE(our_error, 2.0 * torch_error + 1e-6 * scale) << what << ": LibTorch's float32 error " << torch_error;
}

TEST(GemmLinear, MatchesLibTorchsLinearValuesAndGradients) {
  ASSERT_STREQ(gemm_backend_name(), "onednn");
  torch::manual_seed(3);
  for (const auto& [m, k, n] : std::vector<std::tuple<int, int, int>>{{128, 1024, 1024}, {7, 39, 5}, {1, 3, 1}}) {
    const torch::Tensor x = torch::randn({m, k}), w = torch::randn({n, k}), b = torch::randn({n});
    const torch::Tensor upstream = torch::randn({m, n});
    for (int mask = 0; mask < 8; ++mask) {
      SCOPED_TRACE(testing::Message() << m << "x" << k << "x" << n << " grads " << mask);
      const bool gx = mask & 1, gw = mask & 2, gb = mask & 4;
      const Grads ours = run(gemm_linear, x, w, b, gx, gw, gb, upstream);
      const Grads reference = run(torch::nn::functional::linear, x, w, b, gx, gw, gb, upstream);
      const auto d = [](const torch::Tensor& t) { return t.to(torch::kDouble); };
      const Grads exact = run(torch::nn::functional::linear, d(x), d(w), d(b), gx, gw, gb, d(upstream));
      expect_as_accurate(ours.output, reference.output, exact.output, "output");
      expect_as_accurate(ours.input, reference.input, exact.input, "input gradient");
      expect_as_accurate(ours.weight, reference.weight, exact.weight, "weight gradient");
      expect_as_accurate(ours.bias, reference.bias, exact.bias, "bias gradient");
    }
  }
}

TEST(GemmLinear, HandlesNoBiasBatchedInputsAndOtherTypes) {
  torch::manual_seed(4);
  const torch::Tensor w = torch::randn({6, 4});
  const torch::Tensor upstream = torch::randn({2, 3, 6});
  const torch::Tensor x = torch::randn({2, 3, 4});
  const Grads ours = run(gemm_linear, x, w, torch::Tensor(), true, true, false, upstream);
  const Grads reference = run(torch::nn::functional::linear, x, w, torch::Tensor(), true, true, false, upstream);
  expect_close(ours.output, reference.output, "3-D output");
  expect_close(ours.input, reference.input, "3-D input gradient");
  expect_close(ours.weight, reference.weight, "weight gradient without bias");
  // Non-contiguous input (a transposed view) and float64 (LibTorch's path) give the same values.
  const torch::Tensor xt = torch::randn({4, 5}).t();
  EXPECT_TRUE(torch::allclose(gemm_linear(xt, w, torch::Tensor()), torch::nn::functional::linear(xt, w, {}), 1e-5, 1e-5));
  const torch::Tensor xd = torch::randn({3, 4}, torch::kDouble);
  EXPECT_TRUE(torch::equal(gemm_linear(xd, w.to(torch::kDouble), {}), torch::nn::functional::linear(xd, w.to(torch::kDouble), {})));
}

TEST(GemmLinear, IsALinearWithTheSameParameterNames) {
  GemmLinear layer(5, 3);
  const auto names = layer->named_parameters().keys();
  EXPECT_EQ(names, (std::vector<std::string>{"weight", "bias"}));
  EXPECT_NE(dynamic_cast<torch::nn::LinearImpl*>(layer.get()), nullptr);  // weight_init and checkpoints see a Linear
  const torch::Tensor x = torch::randn({2, 5});
  EXPECT_TRUE(torch::allclose(layer->forward(x), torch::nn::functional::linear(x, layer->weight, layer->bias), 1e-6, 1e-6));
}

}  // namespace
}  // namespace skipframe
