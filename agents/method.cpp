#include "agents/method.h"

#include "agents/agent_registry.h"
#include "agents/relabeler_registry.h"
#include "augment/augmentation.h"
#include "augment/augmentation_registry.h"
#include "core/errors.h"

namespace skipframe {

Method make_method(const MethodSpec& spec, AgentContext context, const std::map<std::string, std::string>& agent_settings) {
  if (spec.extra_updates < 0) usage_error("method '{}': extra_updates = {} (expected >= 0)", spec.name, spec.extra_updates);
  Method method;
  method.spec = spec;
  method.relabeler = make_relabeler(spec.relabeler);
  // State observations have nothing to crop: the augmentation applies to pixels only.
  context.augmentation = context.kind == ObservationKind::Pixels ? spec.augmentation : "identity";
  (void)make_augmentation(context.augmentation, {});  // refuse an unknown name before building networks
  AgentBuildOptions options;
  options.settings = agent_settings;
  options.inverse_dynamics = method.relabeler->needs_inverse_dynamics();
  method.agent = make_agent(spec.agent, context, options);
  return method;
}

Method make_method(const std::string& method_name, const AgentContext& context,
                   const std::map<std::string, std::string>& agent_settings) {
  return make_method(find_method(method_name), context, agent_settings);
}

}  // namespace skipframe
