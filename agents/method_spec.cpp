#include "agents/method_spec.h"

#include <fmt/format.h>

#include "core/errors.h"

namespace skipframe {

const std::vector<MethodSpec>& method_specs() {
  static const std::vector<MethodSpec> specs = {
      {"sac", "sac", "center_crop", "none", 1, "pixel SAC; extra critic updates from D1 (the paper's baseline)"},
      {"sac_avg", "sac", "center_crop", "average", 1, "extra updates from skipped frames, window-average action [16]"},
      {"sac_idm", "sac", "center_crop", "idm", 1, "extra updates from skipped frames, IDM pseudo-actions (the paper)"},
      {"sac_idm_aux", "sac", "center_crop", "idm_aux", 1, "IDM trained as an auxiliary loss only; extra updates from D1"},
      {"rad", "sac", "random_crop", "none", 1, "SAC with RAD's random crop; extra critic updates from D1"},
      {"rad_avg", "sac", "random_crop", "average", 1, "RAD crop, skipped frames with the window-average action"},
      {"rad_idm", "sac", "random_crop", "idm", 1, "RAD crop, skipped frames with IDM pseudo-actions"},
  };
  return specs;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const MethodSpec& spec : method_specs()) names.push_back(spec.name);
  return names;
}

const MethodSpec& find_method(const std::string& name) {
  for (const MethodSpec& spec : method_specs()) {
    if (spec.name == name) return spec;
  }
  usage_error("unknown method '{}' (known: {})", name, fmt::join(method_names(), ", "));
}

}  // namespace skipframe
