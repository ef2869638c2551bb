#pragma once
// Augmentations by name. A new one is one file that defines its class (augment/augmentation.h)
// and registers it with one line:
//   static const AugmentationRegistration registration{"cutout", make_cutout, describe_cutout};
// Its settings are the [augment] table (`--set augment.max_size=20`), checked against the keys
// its describer lists. This header is torch-free; include augment/augmentation.h to use the result.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/util/name_registry.h"
#include "core/util/settings_table.h"

namespace skipframe {

class Augmentation;

struct AugmentationOptions {
  int output_size = 84;  // network input size (identity keeps the input size)
  std::uint64_t seed = 1;
  std::map<std::string, std::string> settings;  // the augmentation's own keys ([augment]), as text
};

using AugmentationFactory = std::function<std::unique_ptr<Augmentation>(const AugmentationOptions&)>;
using AugmentationSettingsDescriber = std::function<std::vector<SettingDescription>()>;

struct AugmentationRegistration {
  AugmentationRegistration(const std::string& name, AugmentationFactory make,
                           AugmentationSettingsDescriber settings = {}, int order = kUnorderedEntry);
};

std::vector<std::string> augmentation_names();
// The keys the augmentation accepts (empty for most), with defaults and docs.
std::vector<SettingDescription> augmentation_settings(const std::string& name);
// UsageError naming the nearest known name when `name` is not one, or for a key it does not have.
std::unique_ptr<Augmentation> make_augmentation(const std::string& name, const AugmentationOptions& options);

}  // namespace skipframe
