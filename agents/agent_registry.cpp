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
  AgentSettingsDescriber settings;
  AgentFactory make;
};

std::unique_ptr<Agent> make_sac(const AgentContext& context, const AgentBuildOptions& options) {
  SacConfig config = sac_settings().from_map(options.settings);
  config.inverse_dynamics = options.inverse_dynamics;
  return std::make_unique<SacAgent>(context, config);
}

// The shipped agents, one line each. A function-local static, so that registrations from other
// files' static initialisers find it built whatever the initialisation order.
std::vector<AgentEntry>& registry() {
  static std::vector<AgentEntry> entries = {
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

void register_agent(const std::string& name, AgentSettingsDescriber settings, AgentFactory make) {
  for (const AgentEntry& entry : registry()) {
    if (entry.name == name) usage_error("register_agent: an agent named '{}' is already registered", name);
  }
  registry().push_back({name, std::move(settings), std::move(make)});
}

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
