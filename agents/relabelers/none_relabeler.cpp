#include "agents/relabelers/none_relabeler.h"

#include <stdexcept>

#include "agents/api/relabeler_registry.h"

namespace skipframe {

void NoneRelabeler::label(TransitionBatch&) {
  throw std::logic_error("relabeler 'none' draws its extra updates from D1; label() must not be called");
}

static const RelabelerRegistration registration{"none", [](const RelabelerSettings&) { return std::make_unique<NoneRelabeler>(); }, {}, 10};

}  // namespace skipframe
