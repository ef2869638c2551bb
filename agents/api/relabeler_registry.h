#pragma once
// Relabelers by name. A new strategy is one file in agents/relabelers/ (or a program's or test's
// own source file) that defines its class and registers it with one line:
//   static const RelabelerRegistration registration{"average", make_average};
// Its settings, if it has any, are the [relabeler] table (RelabelerRegistration's describer).
// Torch-free.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agents/api/relabeler.h"
#include "core/util/name_registry.h"
#include "core/util/settings_table.h"

namespace skipframe {

using RelabelerSettings = std::map<std::string, std::string>;  // [relabeler] keys, as text
using RelabelerFactory = std::function<std::unique_ptr<Relabeler>(const RelabelerSettings&)>;
using RelabelerSettingsDescriber = std::function<std::vector<SettingDescription>()>;

struct RelabelerRegistration {
  RelabelerRegistration(const std::string& name, RelabelerFactory make, RelabelerSettingsDescriber settings = {},
                        int order = kUnorderedEntry);
};

std::vector<std::string> relabeler_names();
// The keys the relabeler accepts (empty for most), with defaults and docs.
std::vector<SettingDescription> relabeler_settings(const std::string& name);
// UsageError naming the nearest known name when `name` is not one, or for an unknown key.
std::unique_ptr<Relabeler> make_relabeler(const std::string& name, const RelabelerSettings& settings = {});
// What the relabeler needs (builds one with its defaults to ask).
RelabelerNeeds relabeler_needs(const std::string& name);

}  // namespace skipframe
