#include "augment/random_crop.h"

#include "augment/augmentation_registry.h"

namespace skipframe {

static const AugmentationRegistration registration{
    "random_crop", [](const AugmentationOptions& o) { return std::make_unique<RandomCropAugmentation>(o.output_size, o.seed); },
    {}, 30};

}  // namespace skipframe
