#include "agents/nn/fused_adam.h"

#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <c10/util/string_utils.h>
#include <torch/types.h>
#include <torch/utils.h>

#include <cmath>
#include <memory>

#include "core/util/environment_switch.h"

namespace skipframe {

namespace {

bool fused_enabled() {
  static const bool enabled = !environment_variable_is("SKIPFRAME_ADAM", "torch");
  return enabled;
}

// A CPU float32 dense contiguous tensor of the parameter's shape.
bool plain_like(const torch::Tensor& t, const torch::Tensor& param) {
  return t.defined() && t.device().is_cpu() && t.scalar_type() == torch::kFloat && t.layout() == torch::kStrided &&
         t.is_contiguous() && t.sizes() == param.sizes();
}

// m <- b1 m + (1 - b1) g;  v <- b2 v + (1 - b2) g²;  p <- p - step_size m / (sqrt(v) / sqrt(bc2) + eps),
// the order of LibTorch's operations, element by element. Built with -fno-math-errno (CMakeLists.txt)
// so that the compiler vectorises the square root (sqrtps). Every coefficient is computed in double and rounded once, as LibTorch's scalars are: 1 - 0.999
// in float would be 1 - float(0.999), 1.3e-5 away from float(1 - 0.999).
void adam_pass(float* p, const float* g, float* m, float* v, std::int64_t n, double beta1_d, double beta2_d,
               double sqrt_bias_correction2_d, double eps_d, double step_size_d) {
  const float beta1 = static_cast<float>(beta1_d), one_minus_beta1 = static_cast<float>(1 - beta1_d);
  const float beta2 = static_cast<float>(beta2_d), one_minus_beta2 = static_cast<float>(1 - beta2_d);
  const float sqrt_bias_correction2 = static_cast<float>(sqrt_bias_correction2_d), eps = static_cast<float>(eps_d);
  const float step_size = static_cast<float>(step_size_d);
  at::parallel_for(0, n, 1 << 15, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      const float gi = g[i];
      const float mi = m[i] * beta1 + one_minus_beta1 * gi;
      const float vi = v[i] * beta2 + one_minus_beta2 * gi * gi;
      m[i] = mi;
      v[i] = vi;
      p[i] -= step_size * (mi / (std::sqrt(vi) / sqrt_bias_correction2 + eps));
    }
  });
}

}  // namespace

const char* adam_backend_name() { return fused_enabled() ? "fused" : "torch"; }

torch::Tensor FusedAdam::step(LossClosure closure) {
  // A closure computes the gradients inside step(): LibTorch's own step runs it, once.
  if (!fused_enabled() || closure != nullptr) return torch::optim::Adam::step(closure);
  // One parameter it cannot fuse sends the whole step to LibTorch, so that no parameter is ever
  // stepped twice or by two different rules within one call.
  for (auto& group : param_groups_) {
    const auto& options = static_cast<const torch::optim::AdamOptions&>(group.options());
    if (options.amsgrad() || options.weight_decay() != 0) return torch::optim::Adam::step(closure);
    for (const torch::Tensor& p : group.params()) {
      if (!p.grad().defined()) continue;
      if (!plain_like(p, p) || !plain_like(p.grad(), p)) return torch::optim::Adam::step(closure);
      const auto found = state_.find(c10::guts::to_string(p.unsafeGetTensorImpl()));
      if (found == state_.end()) continue;
      const auto& state = static_cast<const torch::optim::AdamParamState&>(*found->second);
      if (!plain_like(state.exp_avg(), p) || !plain_like(state.exp_avg_sq(), p)) {
        return torch::optim::Adam::step(closure);
      }
    }
  }
  torch::NoGradGuard no_grad;
  for (auto& group : param_groups_) {
    const auto& options = static_cast<const torch::optim::AdamOptions&>(group.options());
    for (torch::Tensor& p : group.params()) {
      if (!p.grad().defined()) continue;
      // A profiler row per parameter step, with its shapes, as an operator's has (bench update --profile).
      RECORD_FUNCTION("fused_adam", std::vector<c10::IValue>({p, p.grad()}));
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto found = state_.find(key);
      if (found == state_.end()) {
        auto fresh = std::make_unique<torch::optim::AdamParamState>();
        fresh->step(0);
        fresh->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        fresh->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        found = state_.emplace(key, std::move(fresh)).first;
      }
      auto& state = static_cast<torch::optim::AdamParamState&>(*found->second);
      state.step(state.step() + 1);
      const double beta1 = std::get<0>(options.betas()), beta2 = std::get<1>(options.betas());
      const double bias_correction1 = 1 - std::pow(beta1, state.step());
      const double bias_correction2 = 1 - std::pow(beta2, state.step());
      adam_pass(p.data_ptr<float>(), p.grad().data_ptr<float>(), state.exp_avg().data_ptr<float>(),
                state.exp_avg_sq().data_ptr<float>(), p.numel(), beta1, beta2, std::sqrt(bias_correction2),
                options.eps(), options.lr() / bias_correction1);
      // Written through raw pointers: tell autograd, as an in-place operation would, so that a
      // graph that saved one of these tensors refuses to back-propagate through stale values.
      for (const torch::Tensor* written : {&p, &state.exp_avg(), &state.exp_avg_sq()}) {
        written->unsafeGetTensorImpl()->bump_version();
      }
    }
  }
  return {};
}

}  // namespace skipframe
