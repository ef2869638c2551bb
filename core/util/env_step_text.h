#pragma once
// Env-step counts as people write them on a command line and in table headers: 500000, 500k, 1M,
// 5e5 all mean the same step.
#include <cstdint>
#include <string>
#include <vector>

namespace skipframe {

// Parses one count: digits with an optional fraction or exponent and an optional k (×1000) or M
// (×1,000,000) suffix; the result must be a whole, non-negative number of steps. `flag` names the
// option in the UsageError thrown otherwise.
std::int64_t parse_env_step(const std::string& text, const std::string& flag);

// Parses "100000,500k": one or more counts separated by commas; duplicates are dropped, order kept.
std::vector<std::int64_t> parse_env_step_list(const std::string& text, const std::string& flag);

// Short form for headers: 1000000 -> "1M", 100000 -> "100k", 12345 -> "12345".
std::string format_env_step(std::int64_t env_step);

}  // namespace skipframe
