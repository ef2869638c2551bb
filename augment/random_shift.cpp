#include "augment/random_shift.h"

#include "augment/augmentation_registry.h"

namespace skipframe {
namespace {

struct RandomShiftSettings {
  int pad = 4;
};

const SettingsTable<RandomShiftSettings>& random_shift_settings() {
  static const SettingsTable<RandomShiftSettings> table = [] {
    SettingsTable<RandomShiftSettings> t("random_shift setting");
    t.add("pad", &RandomShiftSettings::pad, 0, 64, "pixels of replicate padding around the crop; shifts reach +-pad (DrQ: 4)");
    return t;
  }();
  return table;
}

}  // namespace

static const AugmentationRegistration registration{
    "random_shift",
    [](const AugmentationOptions& o) {
      const RandomShiftSettings settings = random_shift_settings().from_map(o.settings);
      return std::make_unique<RandomShiftAugmentation>(o.output_size, settings.pad, o.seed);
    },
    [] { return random_shift_settings().describe(); }, 40};

}  // namespace skipframe
