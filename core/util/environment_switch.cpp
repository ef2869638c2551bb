#include "core/util/environment_switch.h"

#include <cstdlib>
#include <cstring>

namespace skipframe {

bool environment_variable_is(const char* name, const char* value) {
  const char* setting = std::getenv(name);
  return setting != nullptr && std::strcmp(setting, value) == 0;
}

}  // namespace skipframe
