// The paper's methods on the SAC agent: pixel SAC with a center crop, and RAD's random crop, each
// with the baseline's extra updates from D1 (none), the window average, or the IDM.
#include "agents/api/method_spec.h"

namespace skipframe {
namespace {

const MethodRegistration sac{{"sac", "sac", "center_crop", "none", 1, "pixel SAC; extra critic updates from D1 (the paper's baseline)"}, 10};
const MethodRegistration sac_avg{{"sac_avg", "sac", "center_crop", "average", 1, "extra updates from skipped frames, window-average action [16]"}, 20};
const MethodRegistration sac_idm{{"sac_idm", "sac", "center_crop", "idm", 1, "extra updates from skipped frames, IDM pseudo-actions (the paper)"}, 30};
const MethodRegistration sac_idm_aux{{"sac_idm_aux", "sac", "center_crop", "idm_aux", 1, "IDM trained as an auxiliary loss only; extra updates from D1"}, 40};
const MethodRegistration rad{{"rad", "sac", "random_crop", "none", 1, "SAC with RAD's random crop; extra critic updates from D1"}, 60};
const MethodRegistration rad_avg{{"rad_avg", "sac", "random_crop", "average", 1, "RAD crop, skipped frames with the window-average action"}, 70};
const MethodRegistration rad_idm{{"rad_idm", "sac", "random_crop", "idm", 1, "RAD crop, skipped frames with IDM pseudo-actions"}, 80};

}  // namespace
}  // namespace skipframe
