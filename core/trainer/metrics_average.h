#pragma once
// Running means of update metrics between two train.csv rows.
#include <cmath>
#include <map>
#include <string>

#include "agents/agent.h"
#include "core/binary_file.h"

namespace skipframe {

class MetricsAverage {
 public:
  void add(const Metrics& metrics, const std::string& prefix = "") {
    for (const auto& [key, value] : metrics) {
      Sum& sum = sums_[prefix + key];
      sum.total += value;
      ++sum.count;
    }
  }
  void add(const std::string& key, double value) { add(Metrics{{key, value}}); }
  // The mean since the last clear(), or NaN when nothing was added under `key`.
  double mean(const std::string& key) const {
    const auto found = sums_.find(key);
    return found == sums_.end() || found->second.count == 0 ? std::nan("") : found->second.total / found->second.count;
  }
  void clear() { sums_.clear(); }

  // Checkpoints: the sums as they are, so a resumed run's next train.csv row is the same.
  void save(BinaryFileWriter& out) const {
    out.write_value<std::uint32_t>(static_cast<std::uint32_t>(sums_.size()));
    for (const auto& [key, sum] : sums_) {
      out.write_string(key);
      out.write_value(sum.total);
      out.write_value(sum.count);
    }
  }
  void load(BinaryFileReader& in) {
    sums_.clear();
    const auto count = in.read_value<std::uint32_t>();
    for (std::uint32_t i = 0; i < count && i < 4096; ++i) {
      const std::string key = in.read_string(4096);
      Sum& sum = sums_[key];
      sum.total = in.read_value<double>();
      sum.count = in.read_value<long>();
    }
  }

 private:
  struct Sum {
    double total = 0.0;
    long count = 0;
  };
  std::map<std::string, Sum> sums_;
};

}  // namespace skipframe
