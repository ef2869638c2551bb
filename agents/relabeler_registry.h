#pragma once
// Relabelers by name: none, average, idm, idm_aux. A new strategy is one class plus one line in
// relabeler_registry.cpp. Torch-free.
#include <memory>
#include <string>
#include <vector>

#include "agents/relabeler.h"

namespace skipframe {

std::vector<std::string> relabeler_names();
// UsageError listing the known names when `name` is not one.
std::unique_ptr<Relabeler> make_relabeler(const std::string& name);

}  // namespace skipframe
