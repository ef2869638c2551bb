#include "augment/identity.h"

#include "augment/augmentation_registry.h"

namespace skipframe {

static const AugmentationRegistration registration{
    "identity", [](const AugmentationOptions& o) { return std::make_unique<IdentityAugmentation>(o.seed); }, {}, 10};

}  // namespace skipframe
