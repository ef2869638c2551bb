#pragma once
// make_method: a method's agent (with its augmentation inside) and relabeler, bound to each other
// and ready for the trainer. Torch-free header.
//
// The relabeler's needs() decide what the agent is built with (an IDM head, ...) and what the
// store keeps; bind() then checks the pairing once, here: `--set method.agent=X` with a relabeler
// X cannot serve fails when the method is built, naming both, before any env step.
//
// Per agent step after the seed phase the trainer calls:
//   metrics = method.agent->update(d1_batch, update_index);   // the IDM step inside, if any
//   for (int i = 1; i < idm_updates; ++i) method.relabeler->fit(fresh_d1_batch);  // agent.idm_updates
//   for (int m = 0; m < method.spec.extra_updates; ++m) {
//     if (method.relabeler->needs().skipped_frames)
//       method.relabeler->update_critic_on_skipped(d2_batch);   // labels, then the critic update
//     else
//       method.agent->update_critic(another_d1_batch);
//   }
// and once, when the seed phase ends, if the relabeler needs an inverse dynamics model:
//   for (i < seed agent steps) method.relabeler->fit(d1_batch);  // IDM pre-training
#include <map>
#include <memory>
#include <string>

#include "agents/api/agent.h"
#include "agents/api/agent_context.h"
#include "agents/api/method_spec.h"
#include "agents/api/relabeler.h"

namespace skipframe {

struct Method {
  MethodSpec spec;
  std::unique_ptr<Agent> agent;
  std::unique_ptr<Relabeler> relabeler;
};

// The method's own tables, each key's value as text.
struct MethodSettings {
  std::map<std::string, std::string> agent;         // [agent]: agent_settings(spec.agent)
  std::map<std::string, std::string> relabeler;     // [relabeler]: relabeler_settings(spec.relabeler)
  std::map<std::string, std::string> augmentation;  // [augment]: augmentation_settings(spec.augmentation)
};

// `context` gives the observation layout, action size, device and seed; its augmentation (and
// the augmentation's settings) are replaced by the spec's. UsageError for unknown names or keys,
// or a relabeler the agent cannot serve.
Method make_method(const MethodSpec& spec, AgentContext context, const MethodSettings& settings = {});
Method make_method(const std::string& method_name, const AgentContext& context,
                   const std::map<std::string, std::string>& agent_settings = {});

}  // namespace skipframe
