#pragma once
// glibc's default malloc returns every large block (> 128 KiB, adaptively a few MiB) to the kernel
// with munmap and maps it afresh on the next request, so each large activation of a network update
// is page-faulted again: a batch-256 pixel critic update ran 12x slower that way. Keeping big
// blocks on the heap and not trimming it removes that cost. Call first thing in every main.
namespace skipframe {

struct MallocSettings {
  long mmap_threshold_bytes;  // blocks above this are mmap'd
  long trim_threshold_bytes;  // free heap top above this is returned to the kernel
  long top_pad_bytes;         // extra heap grown on every sbrk
};

// The settings tune_malloc() applies.
MallocSettings tuned_malloc_settings();

// Applies tuned_malloc_settings() with mallopt, unless SKIPFRAME_MALLOC=default is set in the
// environment (which the benchmarks use to measure the effect). Returns true when applied.
bool tune_malloc();

}  // namespace skipframe
