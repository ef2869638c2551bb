#include "agents/api/method_spec.h"

namespace skipframe {
namespace {

NameRegistry<MethodSpec>& registry() {
  static NameRegistry<MethodSpec> methods("method");
  return methods;
}

}  // namespace

MethodRegistration::MethodRegistration(const MethodSpec& spec, int order) { registry().add(spec.name, spec, order); }

std::vector<MethodSpec> method_specs() {
  std::vector<MethodSpec> specs;
  for (const std::string& name : registry().names()) specs.push_back(registry().find(name));
  return specs;
}

std::vector<std::string> method_names() { return registry().names(); }

int method_order(const std::string& name) { return registry().position(name); }

const MethodSpec& find_method(const std::string& name) { return registry().find(name); }

}  // namespace skipframe
