#include "core/util/malloc_tuning.h"

#include <malloc.h>

#include "core/util/environment_switch.h"

namespace skipframe {

MallocSettings tuned_malloc_settings() {
  // 1 GiB: larger than any activation we allocate, so nothing is mmap'd per update.
  return {1L << 30, 2L << 30, 256L << 20};
}

bool tune_malloc() {
  if (environment_variable_is("SKIPFRAME_MALLOC", "default")) return false;
  const MallocSettings settings = tuned_malloc_settings();
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(settings.mmap_threshold_bytes));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(settings.trim_threshold_bytes > 0x7fffffff ? 0x7fffffff
                                                                                          : settings.trim_threshold_bytes));
  mallopt(M_TOP_PAD, static_cast<int>(settings.top_pad_bytes));
  return true;
}

}  // namespace skipframe
