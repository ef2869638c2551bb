#include "agents/agent_registry.h"

#include <fmt/format.h>

#include <functional>

#include "agents/sac_agent.h"
#include "agents/sac_config.h"
#include "core/errors.h"

namespace skipframe {

namespace {

struct AgentEntry {
  std::string name;
  std::function<std::vector<SettingDescription>()> settings;
  std::function<std::unique_ptr<Agent>(const AgentContext&, const AgentBuildOptions&)> make;
};

std::unique_ptr<Agent> make_sac(const AgentContext& context, const AgentBuildOptions& options) {
  SacConfig config = sac_settings().from_map(options.settings);
  config.inverse_dynamics = options.inverse_dynamics;
  return std::make_unique<SacAgent>(context, config);
}

const std::vector<AgentEntry>& registry() {
  static const std::vector<AgentEntry> entries = {
      {"sac", [] { return sac_settings().describe(); }, make_sac},
  };
  return entries;
}

const AgentEntry& find(const std::string& name) {
  for (const AgentEntry& entry : registry()) {
    if (entry.name == name) return entry;
  }
  usage_error("unknown agent '{}' (known: {})", name, fmt::join(agent_names(), ", "));
}

}  // namespace

std::vector<std::string> agent_names() {
  std::vector<std::string> names;
  for (const AgentEntry& entry : registry()) names.push_back(entry.name);
  return names;
}

std::vector<SettingDescription> agent_settings(const std::string& name) { return find(name).settings(); }

std::unique_ptr<Agent> make_agent(const std::string& name, const AgentContext& context, const AgentBuildOptions& options) {
  return find(name).make(context, options);
}

}  // namespace skipframe
