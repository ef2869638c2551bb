#pragma once
// Agents by name. A new agent is one class implementing Agent (agents/agent.h) plus one entry in
// agent_registry.cpp: its name, its settings table and its factory. Torch-free header.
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

std::vector<std::string> agent_names();
// The keys the agent accepts, with defaults and docs (UsageError for an unknown name).
std::vector<SettingDescription> agent_settings(const std::string& name);
std::unique_ptr<Agent> make_agent(const std::string& name, const AgentContext& context, const AgentBuildOptions& options);

}  // namespace skipframe
