#include "envs/env.h"

#include "core/util/errors.h"

namespace skipframe {

const char* to_string(ObservationKind kind) { return kind == ObservationKind::Pixels ? "pixels" : "states"; }

ObservationKind parse_observation_kind(const std::string& text) {
  if (text == "pixels") return ObservationKind::Pixels;
  if (text == "states") return ObservationKind::States;
  usage_error("observation kind '{}' is not one of: pixels, states", text);
}

std::vector<int> EnvSpec::observation_shape() const {
  if (observation_kind == ObservationKind::Pixels) return {3, image_height, image_width};
  return {state_dim};
}

}  // namespace skipframe
