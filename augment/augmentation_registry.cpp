#include "augment/augmentation_registry.h"

#include "augment/augmentation.h"

namespace skipframe {
namespace {

struct AugmentationEntry {
  AugmentationFactory make;
  AugmentationSettingsDescriber settings;
};

NameRegistry<AugmentationEntry>& registry() {
  static NameRegistry<AugmentationEntry> augmentations("augmentation");
  return augmentations;
}

}  // namespace

AugmentationRegistration::AugmentationRegistration(const std::string& name, AugmentationFactory make,
                                                   AugmentationSettingsDescriber settings, int order) {
  registry().add(name, AugmentationEntry{std::move(make), std::move(settings)}, order);
}

std::vector<std::string> augmentation_names() { return registry().names(); }

std::vector<SettingDescription> augmentation_settings(const std::string& name) {
  const AugmentationEntry& entry = registry().find(name);
  return entry.settings ? entry.settings() : std::vector<SettingDescription>{};
}

std::unique_ptr<Augmentation> make_augmentation(const std::string& name, const AugmentationOptions& options) {
  const AugmentationEntry& entry = registry().find(name);
  if (!entry.settings && !options.settings.empty()) {
    usage_error("augmentation '{}' has no settings, but [augment] sets '{}'", name, options.settings.begin()->first);
  }
  return entry.make(options);
}

}  // namespace skipframe
