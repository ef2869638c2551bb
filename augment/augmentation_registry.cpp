#include "augment/augmentation_registry.h"

#include <fmt/format.h>

#include <functional>
#include <utility>

#include "augment/augmentation.h"
#include "augment/center_crop.h"
#include "augment/identity.h"
#include "augment/random_crop.h"
#include "augment/random_shift.h"
#include "core/errors.h"

namespace skipframe {

namespace {

using Factory = std::function<std::unique_ptr<Augmentation>(const AugmentationOptions&)>;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> entries = {
      {"identity", [](const AugmentationOptions& o) { return std::make_unique<IdentityAugmentation>(o.seed); }},
      {"center_crop",
       [](const AugmentationOptions& o) { return std::make_unique<CenterCropAugmentation>(o.output_size, o.seed); }},
      {"random_crop",
       [](const AugmentationOptions& o) { return std::make_unique<RandomCropAugmentation>(o.output_size, o.seed); }},
      {"random_shift",
       [](const AugmentationOptions& o) {
         return std::make_unique<RandomShiftAugmentation>(o.output_size, o.shift_pad, o.seed);
       }},
  };
  return entries;
}

}  // namespace

std::vector<std::string> augmentation_names() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Augmentation> make_augmentation(const std::string& name, const AugmentationOptions& options) {
  for (const auto& entry : registry()) {
    if (entry.first == name) return entry.second(options);
  }
  usage_error("unknown augmentation '{}' (known: {})", name, fmt::join(augmentation_names(), ", "));
}

}  // namespace skipframe
