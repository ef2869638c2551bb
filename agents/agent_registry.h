#pragma once
// Agents by name. A new agent is one class implementing Agent (agents/agent.h) plus one registry
// line: an entry in agent_registry.cpp for the agents shipped in agents/, or, from a program's or
// a test's own source file, a static AgentRegistration (docs/new_agent.md). Torch-free header.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agents/agent.h"
#include "agents/agent_context.h"
#include "agents/settings_table.h"

namespace skipframe {

struct AgentBuildOptions {
  // Settings by key (SettingsTable text values); unknown keys are refused naming the key.
  std::map<std::string, std::string> settings;
  // Build the inverse dynamics model (make_method sets it for relabelers that need one).
  bool inverse_dynamics = false;
};

using AgentSettingsDescriber = std::function<std::vector<SettingDescription>()>;
using AgentFactory = std::function<std::unique_ptr<Agent>(const AgentContext&, const AgentBuildOptions&)>;

// Adds an agent under `name`, after the shipped ones; UsageError if the name is taken.
void register_agent(const std::string& name, AgentSettingsDescriber settings, AgentFactory make);

// Registers at static initialisation: `static const AgentRegistration tiny{"tiny", describe, make};`
// in the file that defines the agent (a file linked into the program itself: the linker drops
// unreferenced objects of static libraries, registrations included).
struct AgentRegistration {
  AgentRegistration(const std::string& name, AgentSettingsDescriber settings, AgentFactory make) {
    register_agent(name, std::move(settings), std::move(make));
  }
};

std::vector<std::string> agent_names();
// The keys the agent accepts, with defaults and docs (UsageError for an unknown name).
std::vector<SettingDescription> agent_settings(const std::string& name);
std::unique_ptr<Agent> make_agent(const std::string& name, const AgentContext& context, const AgentBuildOptions& options);

}  // namespace skipframe
