#pragma once
// Which library runs the linear layers' matrix products (agents/nn/gemm_linear.h). Torch-free header.

namespace skipframe {

// "onednn" (the default) or "torch" (LibTorch's BLAS path, when SKIPFRAME_GEMM=torch).
const char* gemm_backend_name();

}  // namespace skipframe
