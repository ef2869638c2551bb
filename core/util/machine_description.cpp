#include "core/util/machine_description.h"

#include <fmt/format.h>

#include <cstdlib>
#include <sstream>
#include <thread>
#include <vector>

#include "core/util/proc_field.h"

namespace skipframe {
namespace {

bool has_flag(const std::string& flags, const std::string& flag) {
  std::istringstream words(flags);
  std::string word;
  while (words >> word) {
    if (word == flag) return true;
  }
  return false;
}

}  // namespace

std::string describe_machine() {
  std::vector<std::string> parts;
  const std::string model = proc_field("/proc/cpuinfo", "model name");
  if (!model.empty()) parts.push_back(model);
  if (const unsigned threads = std::thread::hardware_concurrency(); threads > 0) {
    parts.push_back(fmt::format("{} hardware threads", threads));
  }
  // The vector width decides LibTorch's convolution speed more than the clock does.
  const std::string flags = proc_field("/proc/cpuinfo", "flags");
  if (!flags.empty()) {
    parts.push_back(has_flag(flags, "avx512f") ? "AVX-512"
                    : has_flag(flags, "avx2")  ? "AVX2 (no AVX-512)"
                                               : "no AVX2");
  }
  const double kib = std::strtod(proc_field("/proc/meminfo", "MemTotal").c_str(), nullptr);  // "24683532 kB"; 0 if absent
  if (kib > 0.0) parts.push_back(fmt::format("{:.0f} GiB", kib / (1024.0 * 1024.0)));
  std::string line;
  for (const std::string& part : parts) line += (line.empty() ? "" : ", ") + part;
  return line.empty() ? "unknown machine" : line;
}

}  // namespace skipframe
