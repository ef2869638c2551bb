#pragma once
// make_method: a method's agent (with its augmentation inside) and relabeler, ready for the
// trainer. Torch-free header.
//
// Per agent step after the seed phase the trainer calls:
//   metrics = method.agent->update(d1_batch, update_index);        // IDM step inside, if any
//   for (int m = 0; m < method.spec.extra_updates; ++m) {
//     if (method.relabeler->uses_skipped_frames())
//       method.relabeler->update_critic_on_skipped(d2_batch, *method.agent);  // fills d2 actions
//     else
//       method.agent->update_critic(another_d1_batch);
//   }
// and once, when the seed phase ends, if method.relabeler->needs_inverse_dynamics():
//   for (i < seed agent steps) method.relabeler->fit(d1_batch, *method.agent);  // IDM pre-training
#include <map>
#include <memory>
#include <string>

#include "agents/agent.h"
#include "agents/agent_context.h"
#include "agents/method_spec.h"
#include "agents/relabeler.h"

namespace skipframe {

struct Method {
  MethodSpec spec;
  std::unique_ptr<Agent> agent;
  std::unique_ptr<Relabeler> relabeler;
};

// `context` gives the observation layout, action size, device and seed; its augmentation is
// replaced by the spec's. `agent_settings` are the agent's keys (agent_settings(spec.agent)).
// UsageError for unknown names or keys.
Method make_method(const MethodSpec& spec, AgentContext context,
                   const std::map<std::string, std::string>& agent_settings = {});
Method make_method(const std::string& method_name, const AgentContext& context,
                   const std::map<std::string, std::string>& agent_settings = {});

}  // namespace skipframe
