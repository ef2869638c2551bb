#pragma once
// MethodSpec: a method is a preset of (agent, augmentation, relabeler, extra updates M). The table
// holds the paper's methods by name; make_method() (agents/method.h) builds one. Torch-free.
//
//   sac          SAC, center crop, M extra critic updates from D1
//   sac_avg      SAC, center crop, M extra updates from D2 labelled with the window average
//   sac_idm      SAC, center crop, M extra updates from D2 labelled by the IDM (the paper)
//   sac_idm_aux  SAC, center crop, IDM as an auxiliary loss only, M extra updates from D1
//   rad, rad_avg, rad_idm: the same with RAD's random crop
#include <string>
#include <vector>

namespace skipframe {

struct MethodSpec {
  std::string name;
  std::string agent;         // agent_names()
  std::string augmentation;  // augmentation_names(); ignored for state observations
  std::string relabeler;     // relabeler_names()
  int extra_updates = 1;     // M: critic-only updates per agent step after the full update
  std::string description;
};

const std::vector<MethodSpec>& method_specs();
std::vector<std::string> method_names();
// UsageError listing the known names when `name` is not one.
const MethodSpec& find_method(const std::string& name);

}  // namespace skipframe
