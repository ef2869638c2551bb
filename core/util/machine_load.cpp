#include "core/util/machine_load.h"

#include <cstdlib>

namespace skipframe {

double load_average_1min() {
  double loads[3] = {0, 0, 0};
  return getloadavg(loads, 3) >= 1 ? loads[0] : -1.0;
}

}  // namespace skipframe
