#include "agents/api/agent_registry.h"

namespace skipframe {
namespace {

NameRegistry<AgentEntry>& registry() {
  static NameRegistry<AgentEntry> agents("agent");
  return agents;
}

}  // namespace

AgentRegistration::AgentRegistration(const std::string& name, AgentSettingsDescriber settings, AgentFactory make,
                                     double cost_relative_to_sac, int order) {
  registry().add(name, AgentEntry{std::move(settings), std::move(make), cost_relative_to_sac}, order);
}

std::vector<std::string> agent_names() { return registry().names(); }

const AgentEntry& find_agent(const std::string& name) { return registry().find(name); }

std::vector<SettingDescription> agent_settings(const std::string& name) { return find_agent(name).settings(); }

std::unique_ptr<Agent> make_agent(const std::string& name, const AgentContext& context, const AgentBuildOptions& options) {
  return find_agent(name).make(context, options);
}

}  // namespace skipframe
