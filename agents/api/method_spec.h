#pragma once
// MethodSpec: a method is a preset of (agent, augmentation, relabeler, extra updates M), known by
// name. Methods register beside what makes them (agents/sac/sac_methods.cpp has the paper's; a
// relabeler's or an agent's file adds its own) with one line each:
//   static const MethodRegistration sac_oracle{{"sac_oracle", "sac", "center_crop", "oracle", 1, "..."}, 50};
// make_method() (agents/api/method.h) builds one. Torch-free.
#include <string>
#include <vector>

#include "core/util/name_registry.h"

namespace skipframe {

struct MethodSpec {
  std::string name;
  std::string agent;         // agent_names()
  std::string augmentation;  // augmentation_names(); ignored for state observations
  std::string relabeler;     // relabeler_names()
  int extra_updates = 1;     // M: critic-only updates per agent step after the full update
  std::string description;
};

// `order` places the method in listings, reports and plots (the paper's legend order for the
// shipped ones; kUnorderedEntry follows them, by name).
struct MethodRegistration {
  MethodRegistration(const MethodSpec& spec, int order = kUnorderedEntry);
};

std::vector<MethodSpec> method_specs();  // in listing order
std::vector<std::string> method_names();
// Position in method_names() (unknown methods sort last), for tables and legends.
int method_order(const std::string& name);
// UsageError naming the nearest known method and listing them when `name` is not one.
const MethodSpec& find_method(const std::string& name);

}  // namespace skipframe
