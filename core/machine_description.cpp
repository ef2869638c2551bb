#include "core/machine_description.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

namespace skipframe {
namespace {

// The value of the first "key : value" line of a /proc file that starts with `key`, or "".
std::string proc_field(const char* path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::size_t begin = line.find_first_not_of(" \t", colon + 1);
    return begin == std::string::npos ? std::string() : line.substr(begin);
  }
  return {};
}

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
  const std::string memory = proc_field("/proc/meminfo", "MemTotal");  // "24683532 kB"
  const double kib = std::strtod(memory.c_str(), nullptr);  // 0 when absent or unreadable
  if (kib > 0.0) parts.push_back(fmt::format("{:.0f} GiB", kib / (1024.0 * 1024.0)));
  std::string line;
  for (const std::string& part : parts) line += (line.empty() ? "" : ", ") + part;
  return line.empty() ? "unknown machine" : line;
}

}  // namespace skipframe
