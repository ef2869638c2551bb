#include "agents/nn/gemm_linear.h"

#include <ATen/record_function.h>
#include <torch/autograd.h>
#include <torch/nn/functional/linear.h>

#include <stdexcept>
#include <string>

#include "core/util/environment_switch.h"

// oneDNN's BLAS-like entry point (dnnl.h, stable since oneDNN 1.0): row-major
// C = alpha op(A) op(B) + beta C, with op(A) M x K and op(B) K x N; lda, ldb and ldc are the row
// strides of A, B and C as stored. It runs on OpenMP threads, which torch::set_num_threads sets.
// The library is the one LibTorch itself links (CMakeLists.txt).
extern "C" int dnnl_sgemm(char transa, char transb, std::int64_t M, std::int64_t N, std::int64_t K, float alpha,
                          const float* A, std::int64_t lda, const float* B, std::int64_t ldb, float beta, float* C,
                          std::int64_t ldc);

namespace skipframe {

namespace {

void sgemm(char transa, char transb, std::int64_t m, std::int64_t n, std::int64_t k, const torch::Tensor& a,
           std::int64_t lda, const torch::Tensor& b, std::int64_t ldb, float beta, torch::Tensor& c) {
  RECORD_FUNCTION("dnnl_sgemm", std::vector<c10::IValue>({a, b}));  // a row of its own in LibTorch's profiler
  const int status = dnnl_sgemm(transa, transb, m, n, k, 1.0f, a.data_ptr<float>(), lda, b.data_ptr<float>(), ldb,
                                beta, c.data_ptr<float>(), n);
  if (status != 0) {
    throw std::runtime_error("dnnl_sgemm failed with status " + std::to_string(status) + " on a " +
                             std::to_string(m) + "x" + std::to_string(k) + "x" + std::to_string(n) + " product");
  }
}

bool onednn_enabled() {
  static const bool enabled = !environment_variable_is("SKIPFRAME_GEMM", "torch");
  return enabled;
}

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// x W^T for a 2-D contiguous x (m x k) and W (n x k); gemm_linear adds the bias outside, as
// LibTorch 1.13's custom functions take no undefined (absent) tensor among their inputs.
struct GemmProductFunction : public torch::autograd::Function<GemmProductFunction> {
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& input, const torch::Tensor& weight) {
    ctx->save_for_backward({input, weight});
    const std::int64_t m = input.size(0), k = input.size(1), n = weight.size(0);
    torch::Tensor output = torch::empty({m, n}, input.options());
    sgemm('N', 'T', m, n, k, input, k, weight, k, 0.0f, output);
    return output;
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor& input = saved[0];
    const torch::Tensor& weight = saved[1];
    const torch::Tensor grad = grad_outputs[0].contiguous();
    const std::int64_t m = input.size(0), k = input.size(1), n = weight.size(0);
    torch::Tensor grad_input, grad_weight;
    if (ctx->needs_input_grad(0)) {  // dx = dy W
      grad_input = torch::empty({m, k}, grad.options());
      sgemm('N', 'N', m, k, n, grad, n, weight, k, 0.0f, grad_input);
    }
    if (ctx->needs_input_grad(1)) {  // dW = dy^T x
      grad_weight = torch::empty({n, k}, grad.options());
      sgemm('T', 'N', n, k, m, grad, n, input, k, 0.0f, grad_weight);
    }
    return {grad_input, grad_weight};
  }
};

}  // namespace

const char* gemm_backend_name() { return onednn_enabled() ? "onednn" : "torch"; }

torch::Tensor gemm_linear(const torch::Tensor& input, const torch::Tensor& weight, const torch::Tensor& bias) {
  const bool eligible = onednn_enabled() && input.device().is_cpu() && weight.device().is_cpu() &&
                        input.scalar_type() == torch::kFloat && weight.scalar_type() == torch::kFloat &&
                        (!bias.defined() || bias.scalar_type() == torch::kFloat) && input.dim() >= 1 &&
                        input.numel() > 0 && weight.dim() == 2 && input.size(-1) == weight.size(1);
  if (!eligible) return torch::nn::functional::linear(input, weight, bias);
  const std::int64_t k = input.size(-1);
  const torch::Tensor rows = input.reshape({-1, k}).contiguous();
  torch::Tensor output = GemmProductFunction::apply(rows, weight.contiguous());
  if (bias.defined()) output = output + bias;
  if (input.dim() == 2) return output;
  std::vector<std::int64_t> shape(input.sizes().begin(), input.sizes().end());
  shape.back() = weight.size(0);
  return output.reshape(shape);
}

}  // namespace skipframe
