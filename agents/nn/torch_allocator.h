#pragma once
// LibTorch's CPU tensors, allocated so that freed memory is reused. Torch-free header.
//
// LibTorch's default CPU allocator takes every buffer from posix_memalign(64). In glibc, an
// aligned request for n bytes asks the heap for n + 64 + a header, so a freed buffer of exactly
// the same size never fits the next identical request: each update's activations (27 MB per conv
// output at batch 128, 65 MB for an augmented batch pair) come from fresh heap pages, and every
// first touch of a page is a page fault (2.6 ms per MB on this machine's VM, i.e. 170 ms for one
// 65 MB tensor). Taking buffers from plain malloc, 64 bytes over and aligned by hand, lets the
// next request of the same size land in the block just freed (1.5 ms for the same tensor).
// `skipframe bench update` reports which allocator ran; SKIPFRAME_TORCH_ALLOCATOR=default keeps
// LibTorch's own, to measure the difference (docs/benchmarks.md).
//
// The allocator is registered with LibTorch before main runs (a static registrar at a priority
// above LibTorch's default), in every program that links the torch layer, tests included.

namespace skipframe {

// "malloc" (the one above) or "default" (LibTorch's, when SKIPFRAME_TORCH_ALLOCATOR=default).
const char* torch_cpu_allocator_name();

}  // namespace skipframe
