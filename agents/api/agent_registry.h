#pragma once
// Agents by name. A new agent is one file that defines its class (agents/api/agent.h) and
// registers it with one line:
//   static const AgentRegistration registration{"drq", describe_drq_settings, make_drq};
// from agents/<name>/ (a library the program links whole, so the registration is never dropped),
// or from a program's or a test's own source file. Torch-free header.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agents/api/agent.h"
#include "agents/api/agent_context.h"
#include "agents/api/relabeler.h"
#include "core/util/name_registry.h"
#include "core/util/settings_table.h"

namespace skipframe {

struct AgentBuildOptions {
  // Settings by key (SettingsTable text values); unknown keys are refused naming the key.
  std::map<std::string, std::string> settings;
  // What the method's relabeler needs of the agent (an inverse dynamics model, ...). An agent that
  // cannot provide it builds without; the relabeler's bind() then refuses the pairing by name.
  RelabelerNeeds relabeler_needs;
};

using AgentSettingsDescriber = std::function<std::vector<SettingDescription>()>;
using AgentFactory = std::function<std::unique_ptr<Agent>(const AgentContext&, const AgentBuildOptions&)>;

struct AgentEntry {
  AgentSettingsDescriber settings;
  AgentFactory make;
  // How much an agent step costs next to SAC's with the same relabeler and observations, for
  // the estimates of methods that have no measured cost (experiments/sweep/cost_model.h).
  double cost_relative_to_sac = 1.0;
};

// Registers at static initialisation; UsageError if the name is taken.
struct AgentRegistration {
  AgentRegistration(const std::string& name, AgentSettingsDescriber settings, AgentFactory make,
                    double cost_relative_to_sac = 1.0, int order = kUnorderedEntry);
};

std::vector<std::string> agent_names();
const AgentEntry& find_agent(const std::string& name);  // UsageError naming the nearest known one
// The keys the agent accepts, with defaults and docs (UsageError for an unknown name).
std::vector<SettingDescription> agent_settings(const std::string& name);
std::unique_ptr<Agent> make_agent(const std::string& name, const AgentContext& context, const AgentBuildOptions& options);

}  // namespace skipframe
