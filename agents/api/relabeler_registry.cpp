#include "agents/api/relabeler_registry.h"

namespace skipframe {
namespace {

struct RelabelerEntry {
  RelabelerFactory make;
  RelabelerSettingsDescriber settings;
};

NameRegistry<RelabelerEntry>& registry() {
  static NameRegistry<RelabelerEntry> relabelers("relabeler");
  return relabelers;
}

}  // namespace

RelabelerRegistration::RelabelerRegistration(const std::string& name, RelabelerFactory make,
                                             RelabelerSettingsDescriber settings, int order) {
  registry().add(name, RelabelerEntry{std::move(make), std::move(settings)}, order);
}

std::vector<std::string> relabeler_names() { return registry().names(); }

std::vector<SettingDescription> relabeler_settings(const std::string& name) {
  const RelabelerEntry& entry = registry().find(name);
  return entry.settings ? entry.settings() : std::vector<SettingDescription>{};
}

std::unique_ptr<Relabeler> make_relabeler(const std::string& name, const RelabelerSettings& settings) {
  const RelabelerEntry& entry = registry().find(name);
  if (!entry.settings && !settings.empty()) {
    usage_error("relabeler '{}' has no settings, but [relabeler] sets '{}'", name, settings.begin()->first);
  }
  return entry.make(settings);
}

RelabelerNeeds relabeler_needs(const std::string& name) { return make_relabeler(name)->needs(); }

}  // namespace skipframe
