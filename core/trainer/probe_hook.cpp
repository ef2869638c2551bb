#include "core/trainer/probe_hook.h"

#include <fmt/format.h>

#include <cmath>

namespace skipframe {
namespace {

constexpr const char* kD2Errors[] = {"state_error", "pixel_error", "position_error", "velocity_error", "reward_error"};
constexpr const char* kD1Errors[] = {"state_error", "position_error", "velocity_error", "reward_error"};

double error_of(const CandidateError& error, const std::string& which) {
  if (which == "state_error") return error.state_error;
  if (which == "position_error") return error.position_error;
  if (which == "velocity_error") return error.velocity_error;
  if (which == "reward_error") return error.reward_error;
  return error.pixel_error ? *error.pixel_error : std::nan("");
}

void append_values(const std::map<std::string, CandidateError>& found, const std::vector<std::string>& names,
                   const std::string& which, std::vector<double>& row) {
  for (const std::string& candidate : names) {
    const auto entry = found.find(candidate);
    row.push_back(entry == found.end() ? std::nan("") : error_of(entry->second, which));
  }
}

}  // namespace

std::vector<std::string> probe_columns() {
  std::vector<std::string> columns = {"probe_env_step"};
  for (const char* error : kD2Errors) {
    for (const std::string& candidate : probe_candidate_names()) columns.push_back(fmt::format("probe_{}_{}", candidate, error));
  }
  for (const char* error : kD1Errors) {
    for (const std::string& candidate : probe_d1_candidate_names()) {
      columns.push_back(fmt::format("probe_d1_{}_{}", candidate, error));
    }
  }
  return columns;
}

ProbeHook::ProbeHook(std::function<std::unique_ptr<PhysicsReplay>()> make_env) : make_env_(std::move(make_env)) {}

std::vector<double> ProbeHook::on_evaluation(const TrainerView& view) {
  const TrainerSettings& s = view.settings;
  if (s.probe_samples < 1 || !probe_unavailable_reason(view.store).empty()) return {};
  if (!env_) env_ = make_env_();
  ProbeOptions options;
  options.samples = s.probe_samples;
  options.pixel_samples = s.probe_pixel_samples;
  options.include_best = s.probe_best;
  options.include_transfer = false;  // train.csv has no columns for it
  options.include_policy_distance = false;  // nor for this
  options.scale = parse_probe_scale(s.probe_scale, "run.probe_scale");
  // Its own stream, so training never sees the probe's draws (in_training_probe_seed).
  options.seed = in_training_probe_seed(s.seed, view.env_steps);
  const ProbeResult result = probe_pseudo_actions(view.store, *env_, view.agent, options);
  std::vector<double> row = {static_cast<double>(view.env_steps)};
  for (const char* error : kD2Errors) append_values(result.candidates, probe_candidate_names(), error, row);
  for (const char* error : kD1Errors) append_values(result.d1_candidates, probe_d1_candidate_names(), error, row);
  return row;
}

}  // namespace skipframe
