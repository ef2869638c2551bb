#pragma once
// Running means of update metrics between two train.csv rows.
#include <cmath>
#include <map>
#include <string>

#include "agents/api/agent.h"
#include "core/util/state_archive.h"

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
  void save(StateArchiveWriter& out, const std::string& prefix) const {
    std::vector<std::string> keys;
    for (const auto& [key, sum] : sums_) {
      out.put_double(prefix + key + ".total", sum.total);
      out.put_int(prefix + key + ".count", sum.count);
      keys.push_back(key);
    }
    std::string joined;
    for (const std::string& key : keys) joined += key + "\n";
    out.put_string(prefix + "keys", joined);
  }
  void load(const StateArchiveReader& in, const std::string& prefix) {
    sums_.clear();
    const std::string joined = in.get_string(prefix + "keys");
    std::size_t start = 0;
    for (std::size_t end; (end = joined.find('\n', start)) != std::string::npos; start = end + 1) {
      const std::string key = joined.substr(start, end - start);
      sums_[key] = Sum{in.get_double(prefix + key + ".total"), in.get_int(prefix + key + ".count")};
    }
  }

 private:
  struct Sum {
    double total = 0.0;
    std::int64_t count = 0;
  };
  std::map<std::string, Sum> sums_;
};

}  // namespace skipframe
