// FusedAdam (agents/nn/fused_adam.h): the same steps as LibTorch's Adam, the same checkpoints, and
// LibTorch's own path for what it does not fuse.
#include "agents/nn/fused_adam.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <sstream>
#include <vector>

namespace skipframe {
namespace {

// Parameters of the shapes the agents have, and odd ones: a vector width's remainder, a scalar.
std::vector<torch::Tensor> make_parameters(std::uint64_t seed) {
  torch::manual_seed(seed);
  std::vector<torch::Tensor> params;
  for (const std::vector<std::int64_t>& shape : std::vector<std::vector<std::int64_t>>{{1024, 56}, {1037}, {}, {3, 5}}) {
    params.push_back(torch::randn(shape).requires_grad_(true));
  }
  return params;
}

std::vector<torch::Tensor> copies(const std::vector<torch::Tensor>& params) {
  std::vector<torch::Tensor> out;
  for (const torch::Tensor& p : params) out.push_back(p.detach().clone().requires_grad_(true));
  return out;
}

// Gives every parameter but those in `skip` the same pseudo-random gradient for step `step`.
void set_gradients(std::vector<torch::Tensor>& params, int step, const std::vector<std::size_t>& skip = {}) {
  torch::manual_seed(1000 + step);
  for (std::size_t i = 0; i < params.size(); ++i) {
    const torch::Tensor g = torch::randn(params[i].sizes()) * (0.1 + i);
    if (std::find(skip.begin(), skip.end(), i) != skip.end()) {
      params[i].mutable_grad() = torch::Tensor();
      continue;
    }
    params[i].mutable_grad() = g;
  }
}

void expect_close(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Float rounding apart (LibTorch's kernels use fused multiply-adds): relative 1e-6, and an
    // absolute floor scaled to the tensor, for elements near 0 in a sum of squares of ~10.
    const double scale = 1.0 + b[i].abs().max().item<double>();
    EXPECT_TRUE(torch::allclose(a[i], b[i], /*rtol=*/1e-6, /*atol=*/1e-7 * scale))
        << what << " " << i << ": max |diff| " << (a[i] - b[i]).abs().max().item<double>() << " max rel "
        << ((a[i] - b[i]).abs() / (b[i].abs() + 1e-30)).max().item<double>() << " scale " << scale << " sizes "
        << a[i].sizes();
  }
}

const torch::optim::AdamParamState& state_of(const torch::optim::Optimizer& optimizer, const torch::Tensor& p) {
  return static_cast<const torch::optim::AdamParamState&>(
      *optimizer.state().at(c10::guts::to_string(p.unsafeGetTensorImpl())));
}

TEST(FusedAdam, StepsAsLibTorchsAdamDoes) {
  ASSERT_STREQ(adam_backend_name(), "fused");
  for (const auto& options : {torch::optim::AdamOptions(1e-3).betas({0.9, 0.999}),
                              torch::optim::AdamOptions(3e-2).betas({0.5, 0.99}).eps(1e-6)}) {
    std::vector<torch::Tensor> ours = make_parameters(1), theirs = copies(ours);
    FusedAdam fused(ours, options);
    torch::optim::Adam reference(theirs, options);
    for (int step = 0; step < 50; ++step) {
      set_gradients(ours, step);
      set_gradients(theirs, step);
      fused.step();
      reference.step();
    }
    expect_close(ours, theirs, "parameter");
    // The parameters moved: 50 steps of ~lr each.
    EXPECT_GT((ours[0] - make_parameters(1)[0]).abs().max().item<double>(), 10 * options.lr());
    for (std::size_t i = 0; i < ours.size(); ++i) {
      const auto& a = state_of(fused, ours[i]);
      const auto& b = state_of(reference, theirs[i]);
      EXPECT_EQ(a.step(), 50);
      EXPECT_EQ(a.step(), b.step());
      expect_close({a.exp_avg(), a.exp_avg_sq()}, {b.exp_avg(), b.exp_avg_sq()}, "moment");
    }
  }
}

TEST(FusedAdam, SkipsParametersWithoutAGradientAsLibTorchDoes) {
  std::vector<torch::Tensor> ours = make_parameters(2), theirs = copies(ours);
  const torch::Tensor untouched = ours[1].detach().clone();
  FusedAdam fused(ours, torch::optim::AdamOptions(1e-2));
  torch::optim::Adam reference(theirs, torch::optim::AdamOptions(1e-2));
  for (int step = 0; step < 5; ++step) {
    set_gradients(ours, step, {1});
    set_gradients(theirs, step, {1});
    fused.step();
    reference.step();
  }
  expect_close(ours, theirs, "parameter");
  EXPECT_TRUE(torch::equal(ours[1], untouched));
  EXPECT_EQ(fused.state().count(c10::guts::to_string(ours[1].unsafeGetTensorImpl())), 0u);
}

// A checkpoint is an optimizer's save(): each class continues from the other's as from its own.
TEST(FusedAdam, ItsStateLoadsIntoLibTorchsAdamAndBack) {
  const auto options = torch::optim::AdamOptions(1e-2).betas({0.9, 0.999});
  std::vector<torch::Tensor> a = make_parameters(3);
  FusedAdam fused(a, options);
  for (int step = 0; step < 7; ++step) {
    set_gradients(a, step);
    fused.step();
  }
  std::stringstream saved;
  {
    torch::serialize::OutputArchive archive;
    fused.save(archive);
    archive.save_to(saved);
  }
  std::vector<torch::Tensor> b = copies(a), c = copies(a);
  torch::optim::Adam reference(b, options);
  FusedAdam reloaded(c, options);
  for (torch::optim::Optimizer* target : std::vector<torch::optim::Optimizer*>{&reference, &reloaded}) {
    torch::serialize::InputArchive archive;
    std::stringstream copy(saved.str());
    archive.load_from(copy);
    target->load(archive);
  }
  EXPECT_EQ(state_of(reference, b[0]).step(), 7);
  EXPECT_EQ(state_of(reloaded, c[0]).step(), 7);
  for (int step = 7; step < 10; ++step) {
    for (auto* params : {&a, &b, &c}) set_gradients(*params, step);
    fused.step();
    reference.step();
    reloaded.step();
  }
  expect_close(a, b, "after LibTorch's Adam continued");
  expect_close(a, c, "after a reloaded FusedAdam continued");
}

TEST(FusedAdam, TakesLibTorchsPathForWhatItDoesNotFuse) {
  // Weight decay and float64 are not fused; the steps must still be Adam's.
  const auto decayed = torch::optim::AdamOptions(1e-2).weight_decay(0.1);
  std::vector<torch::Tensor> ours = make_parameters(4), theirs = copies(ours);
  FusedAdam fused(ours, decayed);
  torch::optim::Adam reference(theirs, decayed);
  std::vector<torch::Tensor> ours64{torch::randn({17}, torch::kDouble).requires_grad_(true)};
  std::vector<torch::Tensor> theirs64 = copies(ours64);
  FusedAdam fused64(ours64, torch::optim::AdamOptions(1e-2));
  torch::optim::Adam reference64(theirs64, torch::optim::AdamOptions(1e-2));
  for (int step = 0; step < 5; ++step) {
    for (auto* params : {&ours, &theirs, &ours64, &theirs64}) set_gradients(*params, step);
    fused.step();
    reference.step();
    fused64.step();
    reference64.step();
  }
  EXPECT_TRUE(torch::equal(ours[0], theirs[0]));  // the very same code ran
  EXPECT_TRUE(torch::equal(ours64[0], theirs64[0]));

  // A closure that computes the gradients: run once, its loss returned, the step Adam's.
  std::vector<torch::Tensor> mine{torch::randn({9}).requires_grad_(true)};
  std::vector<torch::Tensor> yours = copies(mine);
  FusedAdam with_closure(mine, torch::optim::AdamOptions(1e-2));
  torch::optim::Adam reference_closure(yours, torch::optim::AdamOptions(1e-2));
  int calls = 0;
  const auto loss_of = [&calls](torch::optim::Optimizer& optimizer, const torch::Tensor& p) {
    return [&calls, &optimizer, p]() {
      ++calls;
      optimizer.zero_grad();
      torch::Tensor loss = (p * p).sum();
      loss.backward();
      return loss;
    };
  };
  const torch::Tensor loss = with_closure.step(loss_of(with_closure, mine[0]));
  reference_closure.step(loss_of(reference_closure, yours[0]));
  EXPECT_EQ(calls, 2);
  EXPECT_TRUE(loss.defined());
  EXPECT_TRUE(torch::equal(mine[0], yours[0]));
}

// The update writes through raw pointers; autograd still sees each parameter as changed.
TEST(FusedAdam, AGraphThatSavedASteppedParameterRefusesToBackPropagate) {
  std::vector<torch::Tensor> params{torch::randn({4}).requires_grad_(true)};
  FusedAdam fused(params, torch::optim::AdamOptions(1e-2));
  const torch::Tensor stale = (params[0] * params[0]).sum();  // saves params[0] for its gradient
  params[0].mutable_grad() = torch::ones({4});
  fused.step();
  EXPECT_THROW(stale.backward(), c10::Error);
}

}  // namespace
}  // namespace skipframe
