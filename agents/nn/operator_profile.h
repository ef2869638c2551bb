#pragma once
// Where a piece of LibTorch work spends its time, operator by operator: `bench update --profile`
// uses it to show what separates the critic update's rate from the convolution ceiling.
// Torch-free header.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace skipframe {

struct OperatorTime {
  std::string name;        // the LibTorch operator ("aten::convolution_backward", "aten::add_", ...)
  std::string input_shapes;  // with by_input_shapes: its inputs' sizes, "[128, 32, 39, 39], []";
                             // empty for ranges that take none (the autograd engine's own)
  std::int64_t calls = 0;
  double self_ms = 0.0;    // time inside the operator less the operators it called
  double total_ms = 0.0;   // time inside the operator, callees included (a call nested in a call of
                           // the same operator counts once, with its outer call)
};

// Runs `work` once under LibTorch's CPU profiler and returns the operators it ran, largest self
// time first. Self times add up to the profiled time spent inside operators (plus the profiler's
// own overhead per call, a few microseconds); work outside any operator (the caller's own loops)
// is not seen.
// With `by_input_shapes`, calls of one operator on different input sizes are listed apart.
std::vector<OperatorTime> profile_operators(const std::function<void()>& work, bool by_input_shapes = false);

}  // namespace skipframe
