#include "agents/nn/operator_profile.h"

#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <algorithm>
#include <map>

namespace skipframe {

namespace {

namespace profiler = torch::autograd::profiler;

// Open operator calls of one thread: push/pop events nest, so a stack pairs them and charges
// each call's time to its own name and, as callee time, to its caller.
struct OpenCall {
  const profiler::LegacyEvent* push;
  double callee_us = 0.0;
};

std::string shapes_text(const std::vector<std::vector<std::int64_t>>& shapes) {
  std::string text;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (i > 0) text += ", ";
    text += "[";
    for (std::size_t d = 0; d < shapes[i].size(); ++d) text += (d > 0 ? ", " : "") + std::to_string(shapes[i][d]);
    text += "]";
  }
  return text;
}

}  // namespace

std::vector<OperatorTime> profile_operators(const std::function<void()>& work, bool by_input_shapes) {
  profiler::enableProfilerLegacy(profiler::ProfilerConfig(profiler::ProfilerState::CPU, by_input_shapes));
  profiler::thread_event_lists lists;
  try {
    work();
  } catch (...) {
    profiler::disableProfilerLegacy();
    throw;
  }
  lists = profiler::disableProfilerLegacy();

  std::map<std::string, OperatorTime> by_name;
  for (const auto& events : lists) {
    std::vector<OpenCall> open;
    std::map<std::string, int> open_by_name;  // a recursive call's time is its outermost call's
    for (const auto& event : events) {
      if (event.kind() == profiler::EventKind::PushRange) {
        open.push_back({&event});
        open_by_name[event.name()] += 1;
      } else if (event.kind() == profiler::EventKind::PopRange && !open.empty()) {
        const OpenCall call = open.back();
        open.pop_back();
        const double elapsed_us = call.push->cpuElapsedUs(event);
        const bool outermost = --open_by_name[call.push->name()] == 0;
        const std::string shapes = by_input_shapes ? shapes_text(call.push->shapes()) : std::string();
        OperatorTime& entry = by_name[std::string(call.push->name()) + "\n" + shapes];
        entry.name = call.push->name();
        entry.input_shapes = shapes;
        entry.calls += 1;
        entry.self_ms += (elapsed_us - call.callee_us) * 1e-3;
        if (outermost) entry.total_ms += elapsed_us * 1e-3;
        if (!open.empty()) open.back().callee_us += elapsed_us;
      }
    }
  }
  std::vector<OperatorTime> result;
  result.reserve(by_name.size());
  for (auto& [name, entry] : by_name) result.push_back(std::move(entry));
  std::sort(result.begin(), result.end(),
            [](const OperatorTime& a, const OperatorTime& b) { return a.self_ms > b.self_ms; });
  return result;
}

}  // namespace skipframe
