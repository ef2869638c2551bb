#include "core/util/env_step_text.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/util/errors.h"

namespace skipframe {

std::int64_t parse_env_step(const std::string& text, const std::string& flag) {
  std::string number = text;
  double scale = 1.0;
  if (!number.empty() && (number.back() == 'k' || number.back() == 'K')) {
    scale = 1e3;
    number.pop_back();
  } else if (!number.empty() && (number.back() == 'm' || number.back() == 'M')) {
    scale = 1e6;
    number.pop_back();
  }
  errno = 0;
  char* end = nullptr;
  const double value = number.empty() ? 0.0 : std::strtod(number.c_str(), &end);
  const bool parsed = !number.empty() && end == number.c_str() + number.size() && errno == 0 &&
                      std::isdigit(static_cast<unsigned char>(number.front())) != 0;
  const double steps = value * scale;
  if (!parsed || !std::isfinite(steps) || steps < 0 || steps > 9.0e15 || steps != std::floor(steps)) {
    usage_error("{} '{}' is not an env-step count: expected a whole number such as 100000, 100k, 1M or 5e5", flag,
                text);
  }
  return static_cast<std::int64_t>(steps);
}

std::vector<std::int64_t> parse_env_step_list(const std::string& text, const std::string& flag) {
  std::vector<std::int64_t> steps;
  std::string item;
  std::istringstream in(text);
  bool any = false;
  while (std::getline(in, item, ',')) {
    any = true;
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (item.empty()) usage_error("{} '{}' has an empty entry: expected counts separated by commas, e.g. 100000,500000", flag, text);
    const std::int64_t step = parse_env_step(item, flag);
    if (std::find(steps.begin(), steps.end(), step) == steps.end()) steps.push_back(step);
  }
  if (!any || text.back() == ',') {
    usage_error("{} '{}' has an empty entry: expected counts separated by commas, e.g. 100000,500000", flag, text);
  }
  return steps;
}

std::string format_env_step(std::int64_t env_step) {
  if (env_step != 0 && env_step % 1000000 == 0) return std::to_string(env_step / 1000000) + "M";
  if (env_step != 0 && env_step % 1000 == 0) return std::to_string(env_step / 1000) + "k";
  return std::to_string(env_step);
}

}  // namespace skipframe
