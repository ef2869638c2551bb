#include "agents/none_relabeler.h"

#include <stdexcept>

namespace skipframe {

void NoneRelabeler::relabel(TransitionBatch&, Agent&) {
  throw std::logic_error("relabeler 'none' draws its extra updates from D1; relabel() must not be called");
}

}  // namespace skipframe
