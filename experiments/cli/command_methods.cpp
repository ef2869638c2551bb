// `skipframe methods [--json]`: every registered method (agent, augmentation, relabeler, M) and
// the parts it is made of, with what each relabeler needs: the listing comes from the registries,
// so a method, agent, relabeler or augmentation added in its own file appears with no edit here.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include "agents/api/agent_registry.h"
#include "agents/api/method_spec.h"
#include "agents/api/relabeler_registry.h"
#include "augment/augmentation_registry.h"
#include "core/util/text_table.h"
#include "experiments/cli/commands.h"

namespace skipframe {
namespace {

std::vector<std::string> needs_words(const RelabelerNeeds& needs) {
  std::vector<std::string> words;
  if (needs.skipped_frames) words.push_back("skipped frames");
  if (needs.physics_states) words.push_back("physics states");
  if (needs.stored_labels) words.push_back("stored labels");
  if (needs.inverse_dynamics) words.push_back("an IDM on the agent");
  return words;
}

std::vector<std::string> keys_of(const std::vector<SettingDescription>& descriptions) {
  std::vector<std::string> keys;
  for (const SettingDescription& d : descriptions) keys.push_back(d.key);
  return keys;
}

void print_methods(bool json) {
  if (json) {
    nlohmann::ordered_json out;
    for (const MethodSpec& m : method_specs()) {
      out["methods"].push_back({{"name", m.name}, {"agent", m.agent}, {"augmentation", m.augmentation},
                                {"relabeler", m.relabeler}, {"extra_updates", m.extra_updates},
                                {"description", m.description}});
    }
    for (const std::string& name : agent_names()) {
      out["agents"].push_back({{"name", name}, {"settings", keys_of(agent_settings(name))}});
    }
    for (const std::string& name : relabeler_names()) {
      out["relabelers"].push_back({{"name", name},
                                   {"needs", needs_words(relabeler_needs(name))},
                                   {"settings", keys_of(relabeler_settings(name))}});
    }
    for (const std::string& name : augmentation_names()) {
      out["augmentations"].push_back({{"name", name}, {"settings", keys_of(augmentation_settings(name))}});
    }
    fmt::print("{}\n", out.dump(2));
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (const MethodSpec& m : method_specs()) {
    rows.push_back({m.name, m.agent, m.augmentation, m.relabeler, std::to_string(m.extra_updates), m.description});
  }
  fmt::print("{}\n", format_table({"method", "agent", "augmentation", "relabeler", "M", "description"}, rows,
                                  {ColumnAlign::Left, ColumnAlign::Left, ColumnAlign::Left, ColumnAlign::Left,
                                   ColumnAlign::Right},
                                  TableStyle::Plain));
  fmt::print("agents: {}\n", fmt::join(agent_names(), ", "));
  fmt::print("relabelers:\n");
  for (const std::string& name : relabeler_names()) {
    const std::vector<std::string> needs = needs_words(relabeler_needs(name));
    fmt::print("  {:<12} needs {}\n", name, needs.empty() ? std::string("nothing") : fmt::format("{}", fmt::join(needs, ", ")));
  }
  fmt::print("augmentations: {} (pixels only; state runs see the state vector as it is)\n",
             fmt::join(augmentation_names(), ", "));

}

}  // namespace

void add_methods_command(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand("methods", "List the methods and the agents, relabelers and augmentations they are built from");
  command->add_flag("--json", *json, "Print JSON instead of a table");
  command->callback([json] { print_methods(*json); });
}

}  // namespace skipframe
