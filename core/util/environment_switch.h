#pragma once

namespace skipframe {

// True when the environment variable `name` is set to exactly `value`. The switches that turn a
// speed measure off for a comparison (SKIPFRAME_MALLOC=default, SKIPFRAME_TORCH_ALLOCATOR=default,
// SKIPFRAME_GEMM=torch, SKIPFRAME_ADAM=torch) are all read this way: unset or any other value keeps the default.
bool environment_variable_is(const char* name, const char* value);

}  // namespace skipframe
