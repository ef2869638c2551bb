#include "augment/center_crop.h"

#include "augment/augmentation_registry.h"

namespace skipframe {

static const AugmentationRegistration registration{
    "center_crop", [](const AugmentationOptions& o) { return std::make_unique<CenterCropAugmentation>(o.output_size, o.seed); },
    {}, 20};

}  // namespace skipframe
