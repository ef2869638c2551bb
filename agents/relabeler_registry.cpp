#include "agents/relabeler_registry.h"

#include <fmt/format.h>

#include <functional>
#include <utility>

#include "agents/average_relabeler.h"
#include "agents/idm_relabeler.h"
#include "agents/none_relabeler.h"
#include "core/errors.h"

namespace skipframe {

namespace {

using Factory = std::function<std::unique_ptr<Relabeler>()>;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> entries = {
      {"none", [] { return std::make_unique<NoneRelabeler>(); }},
      {"average", [] { return std::make_unique<AverageRelabeler>(); }},
      {"idm", [] { return std::make_unique<IdmRelabeler>(true); }},
      {"idm_aux", [] { return std::make_unique<IdmRelabeler>(false); }},
  };
  return entries;
}

}  // namespace

std::vector<std::string> relabeler_names() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Relabeler> make_relabeler(const std::string& name) {
  for (const auto& entry : registry()) {
    if (entry.first == name) return entry.second();
  }
  usage_error("unknown relabeler '{}' (known: {})", name, fmt::join(relabeler_names(), ", "));
}

}  // namespace skipframe
