#pragma once
// Running means of update metrics between two train.csv rows.
#include <cmath>
#include <map>
#include <string>

#include "agents/agent.h"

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

 private:
  struct Sum {
    double total = 0.0;
    long count = 0;
  };
  std::map<std::string, Sum> sums_;
};

}  // namespace skipframe
