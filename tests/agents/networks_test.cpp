// Network building blocks: the reference initialisation, the conv trunk's shapes and its NHWC
// path, the encoder head's optional tanh, and the IDM head's depth.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "agents/nn/conv_trunk.h"
#include "agents/nn/encoder.h"
#include "agents/nn/inverse_dynamics_model.h"
#include "agents/nn/weight_init.h"

namespace skipframe {
namespace {

TEST(WeightInit, OrthogonalLinearAndDeltaOrthogonalConv) {
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(1);
  torch::nn::Sequential net(torch::nn::Linear(40, 16), torch::nn::Conv2d(torch::nn::Conv2dOptions(9, 32, 3)),
                            torch::nn::Linear(8, 30));
  reference_init(*net, gen);
  const auto w0 = net[0]->as<torch::nn::Linear>()->weight;  // 16 x 40: orthonormal rows
  EXPECT_TRUE(torch::allclose(torch::mm(w0, w0.t()), torch::eye(16), 1e-5, 1e-5));
  EXPECT_TRUE((net[0]->as<torch::nn::Linear>()->bias == 0).all().item<bool>());
  const auto w2 = net[2]->as<torch::nn::Linear>()->weight;  // 30 x 8: orthonormal columns
  EXPECT_TRUE(torch::allclose(torch::mm(w2.t(), w2), torch::eye(8), 1e-5, 1e-5));

  const auto conv = net[1]->as<torch::nn::Conv2d>();
  const torch::Tensor center = conv->weight.select(3, 1).select(2, 1);  // 32 x 9
  EXPECT_TRUE(torch::allclose(torch::mm(center.t(), center), 2.0 * torch::eye(9), 1e-5, 1e-5));  // gain sqrt(2)
  torch::Tensor off_center = conv->weight.clone();
  off_center.select(3, 1).select(2, 1).zero_();
  EXPECT_TRUE((off_center == 0).all().item<bool>());
  EXPECT_TRUE((conv->bias == 0).all().item<bool>());

  // A seed fixes the draw.
  at::Generator a = at::make_generator<at::CPUGeneratorImpl>(5), b = at::make_generator<at::CPUGeneratorImpl>(5);
  torch::Tensor x = torch::empty({4, 6}), y = torch::empty({4, 6});
  orthogonal_(x, 1.0, a);
  orthogonal_(y, 1.0, b);
  EXPECT_TRUE(torch::equal(x, y));
}

TEST(ConvTrunk, ReferenceShapes) {
  ConvTrunk trunk(9, 84, 4, 32, /*channels_last=*/true);
  EXPECT_EQ(trunk.output_size(), 35);
  EXPECT_EQ(trunk.output_dim(), 32 * 35 * 35);
  torch::NoGradGuard no_grad;
  EXPECT_EQ(trunk.forward(torch::rand({2, 9, 84, 84})).sizes(), (std::vector<std::int64_t>{2, 32 * 35 * 35}));
  EXPECT_EQ(ConvTrunk(9, 100, 4, 32, false).output_size(), 43);
}

TEST(ConvTrunk, ChannelsLastIsTheSameFunctionUpToTheFlattenOrder) {
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(3);
  ConvTrunk nchw(9, 32, 4, 8, false), nhwc(9, 32, 4, 8, true);
  reference_init(nchw, gen);
  {
    torch::NoGradGuard no_grad;
    // Non-delta weights so that every tap matters.
    for (auto& p : nchw.parameters()) p.copy_(torch::randn(p.sizes(), gen) * 0.3);
    const auto from = nchw.parameters();
    auto to = nhwc.parameters();
    for (std::size_t i = 0; i < to.size(); ++i) to[i].copy_(from[i]);
  }
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::rand({3, 9, 32, 32}, gen);
  const torch::Tensor a = nchw.forward(x).view({3, 8, 9, 9});        // (c, h, w)
  const torch::Tensor b = nhwc.forward(x).view({3, 9, 9, 8}).permute({0, 3, 1, 2});  // (h, w, c)
  EXPECT_TRUE(torch::allclose(a, b, 1e-4, 1e-5));
}

TEST(EncoderHead, LayerNormAndOptionalTanh) {
  torch::manual_seed(0);
  EncoderHead logits(20, 6, false), squashed(20, 6, true);
  const torch::Tensor h = torch::randn({5, 20}) * 50.0;
  const torch::Tensor z = logits.forward(h);
  EXPECT_TRUE(torch::allclose(z.mean(-1), torch::zeros({5}), 1e-4, 1e-4));  // LayerNorm at init
  EXPECT_GT(z.abs().max().item<double>(), 1.0);                               // no tanh
  EXPECT_LE(squashed.forward(h).abs().max().item<double>(), 1.0);
}

TEST(InverseDynamicsModel, DepthAndOutputRange) {
  InverseDynamicsModel reference(50, 6, 256, 1), deeper(50, 6, 256, 2);
  EXPECT_EQ(reference.net->size(), 5u);  // Linear, LayerNorm, ReLU, Linear, Tanh
  EXPECT_EQ(deeper.net->size(), 8u);
  EXPECT_EQ(reference.net[0]->as<torch::nn::Linear>()->weight.sizes(), (std::vector<std::int64_t>{256, 100}));
  torch::NoGradGuard no_grad;
  const torch::Tensor a = deeper.forward(torch::randn({4, 50}) * 10, torch::randn({4, 50}) * 10);
  EXPECT_EQ(a.sizes(), (std::vector<std::int64_t>{4, 6}));
  EXPECT_LE(a.abs().max().item<double>(), 1.0);
}

}  // namespace
}  // namespace skipframe
