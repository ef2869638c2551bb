// `cutout` (DeVries & Taylor 2017, as RAD's random_cutout applies it to frames): the center
// window, then per sample one box of uniform random height and width in [min_size, max_size] at a
// uniform position inside the output is set to 0 in all its stacked frames. Evaluation: the
// center window alone. Not a crop window, so it overrides augment_pair() itself.

#include "augment/augmentation_registry.h"
#include "augment/center_crop.h"

namespace skipframe {
namespace {

struct CutoutSettings {
  int min_size = 10;  // RAD's random_cutout: min_cut 10, max_cut 30 at 84 x 84
  int max_size = 30;
};

const SettingsTable<CutoutSettings>& cutout_settings() {
  static const SettingsTable<CutoutSettings> table = [] {
    SettingsTable<CutoutSettings> t("cutout setting");
    t.add("min_size", &CutoutSettings::min_size, 0, 4096, "smallest side of the erased box, in output pixels");
    t.add("max_size", &CutoutSettings::max_size, 0, 4096, "largest side of the erased box (at most the output size)");
    return t;
  }();
  return table;
}

class CutoutAugmentation : public CenterCropAugmentation {
 public:
  CutoutAugmentation(int output_size, const CutoutSettings& settings, std::uint64_t seed)
      : CenterCropAugmentation(output_size, seed), settings_(settings) {
    if (settings_.min_size > settings_.max_size || settings_.max_size > output_size) {
      usage_error("augment.min_size = {} and augment.max_size = {} are not allowed: cutout needs min_size <= max_size "
                  "<= the network input size {}",
                  settings_.min_size, settings_.max_size, output_size);
    }
  }

  std::string name() const override { return "cutout"; }
  bool is_deterministic() const override { return settings_.max_size == 0; }

  torch::Tensor augment_pair(const std::uint8_t* first, const std::uint8_t* second, int count, int channels,
                             int height, int width, const torch::Device& device) override {
    torch::Tensor out = evaluate_pair(first, second, count, channels, height, width, device);
    const int rows = second != nullptr ? 2 * count : count;
    const int size = output_size(height);
    // Boxes drawn in row order on the CPU (obs rows, then next_obs rows), applied on the device.
    std::vector<int> boxes(static_cast<std::size_t>(rows) * 4);
    std::uniform_int_distribution<int> side(settings_.min_size, settings_.max_size);
    for (int n = 0; n < rows; ++n) {
      const int h = side(rng()), w = side(rng());
      boxes[4 * n] = std::uniform_int_distribution<int>(0, size - h)(rng());
      boxes[4 * n + 1] = std::uniform_int_distribution<int>(0, size - w)(rng());
      boxes[4 * n + 2] = h;
      boxes[4 * n + 3] = w;
    }
    for (int n = 0; n < rows; ++n) {
      const int top = boxes[4 * n], left = boxes[4 * n + 1], h = boxes[4 * n + 2], w = boxes[4 * n + 3];
      if (h > 0 && w > 0) out[n].narrow(1, top, h).narrow(2, left, w).zero_();
    }
    return out;
  }

 private:
  CutoutSettings settings_;
};

}  // namespace

static const AugmentationRegistration registration{
    "cutout",
    [](const AugmentationOptions& o) {
      return std::make_unique<CutoutAugmentation>(o.output_size, cutout_settings().from_map(o.settings), o.seed);
    },
    [] { return cutout_settings().describe(); }, 50};

}  // namespace skipframe
