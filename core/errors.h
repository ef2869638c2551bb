#pragma once
// Error types shared by every layer.
//
// UsageError is what a user can fix: a bad flag, key, value or file. The command-line program
// prints its message on one line and exits with status 2. Anything else that escapes a command is
// an internal failure (status 1).
#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace skipframe {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws a UsageError with a fmt-formatted message.
template <typename... Args>
[[noreturn]] void usage_error(fmt::format_string<Args...> format, Args&&... args) {
  throw UsageError(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace skipframe
