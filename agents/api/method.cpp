#include "agents/api/method.h"

#include "agents/api/agent_registry.h"
#include "agents/api/relabeler_registry.h"
#include "core/util/errors.h"

namespace skipframe {

Method make_method(const MethodSpec& spec, AgentContext context, const MethodSettings& settings) {
  if (spec.extra_updates < 0) usage_error("method '{}': extra_updates = {} (expected >= 0)", spec.name, spec.extra_updates);
  Method method;
  method.spec = spec;
  method.relabeler = make_relabeler(spec.relabeler, settings.relabeler);
  // State observations have nothing to crop: the augmentation applies to pixels only.
  const bool pixels = context.kind == ObservationKind::Pixels;
  context.augmentation = pixels ? spec.augmentation : "identity";
  context.augmentation_settings = pixels ? settings.augmentation : std::map<std::string, std::string>{};
  AgentBuildOptions options;
  options.settings = settings.agent;
  options.relabeler_needs = method.relabeler->needs();
  method.agent = make_agent(spec.agent, context, options);
  method.relabeler->bind(*method.agent, spec.agent);
  return method;
}

Method make_method(const std::string& method_name, const AgentContext& context,
                   const std::map<std::string, std::string>& agent_settings) {
  MethodSettings settings;
  settings.agent = agent_settings;
  return make_method(find_method(method_name), context, settings);
}

}  // namespace skipframe
