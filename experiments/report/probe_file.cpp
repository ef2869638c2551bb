#include "experiments/report/probe_file.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include "core/util/errors.h"

namespace skipframe {
namespace {

template <typename Value>
Value read_header_field(const nlohmann::json& json, const std::filesystem::path& file, const char* key,
                        bool (nlohmann::json::*is_type)() const noexcept, const char* type) {
  if (!json.contains(key) || !(json[key].*is_type)()) {
    usage_error("{}: {} = {}; allowed: {} (a file of `skipframe probe --run DIR --json`)", file.string(), key,
                json.contains(key) ? json[key].dump() : "(missing)", type);
  }
  return json[key].get<Value>();
}

}  // namespace

ProbeFileHeader read_probe_header(const nlohmann::json& json, const std::filesystem::path& file) {
  ProbeFileHeader header;
  header.scale = read_header_field<std::string>(json, file, "scale", &nlohmann::json::is_string, "samples or d2");
  header.samples =
      read_header_field<long long>(json, file, "samples", &nlohmann::json::is_number_integer, "an integer");
  header.env_steps =
      read_header_field<long long>(json, file, "env_steps", &nlohmann::json::is_number_integer, "an integer");
  if (json.contains("task") && json["task"].is_string()) header.task = json["task"].get<std::string>();
  if (json.contains("method") && json["method"].is_string()) header.method = json["method"].get<std::string>();
  if (json.contains("seed") && json["seed"].is_number_integer()) header.seed = json["seed"].get<long long>();
  return header;
}

std::string seeds_have(const std::vector<std::int64_t>& seeds) {
  return fmt::format("seed{} {} ha{}", seeds.size() == 1 ? "" : "s", fmt::join(seeds, ", "),
                     seeds.size() == 1 ? "s" : "ve");
}

void check_probe_file_name(const std::string& file_name, const std::string& option) {
  if (file_name.empty() || std::filesystem::path(file_name).filename() != file_name) {
    usage_error("{} {}: allowed: a file name (no folder), looked up in each run directory, such as probe-1024.json",
                option, file_name.empty() ? "\"\"" : file_name);
  }
}

void check_probe_file_names_its_run(const ProbeFileHeader& header, const std::filesystem::path& path,
                                    const CurveGroup& group, const SeedCurve& seed) {
  const auto refuse = [&](const char* key, const std::string& says, const std::string& run) {
    usage_error("{}: {} = {}, but it lies in a run of {} {}; a probe file belongs in the run it probed", path.string(),
                key, says, key, run);
  };
  if (!header.task.empty() && header.task != group.task) refuse("task", header.task, group.task);
  // A run with a swapped part is labelled "name[part=X]"; its file says the name.
  const std::string method = group.method.substr(0, group.method.find('['));
  if (!header.method.empty() && header.method != method) refuse("method", header.method, method);
  if (header.seed >= 0 && header.seed != seed.seed) {
    refuse("seed", std::to_string(header.seed), std::to_string(seed.seed));
  }
}

std::vector<std::size_t> walk_probe_files(const std::vector<CurveGroup>& runs, const std::string& file_name,
                                          const std::string& option, const ReadProbeFile& read) {
  check_probe_file_name(file_name, option);
  std::vector<std::size_t> probed_groups;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    const CurveGroup& group = runs[g];
    if (group.reference) continue;
    std::vector<std::int64_t> unprobed;
    for (std::size_t s = 0; s < group.seeds.size(); ++s) {
      const SeedCurve& seed = group.seeds[s];
      const std::filesystem::path file = std::filesystem::path(seed.source) / file_name;
      if (!std::filesystem::is_regular_file(file)) {
        unprobed.push_back(seed.seed);
        continue;
      }
      check_probe_file_names_its_run(read(g, s, file), file, group, seed);
    }
    const bool none = unprobed.size() == group.seeds.size();
    if (!unprobed.empty()) {
      spdlog::warn("{} on {}: {} no {}, left out{}", group.label, group.task, seeds_have(unprobed), file_name,
                   none ? " of the tables" : "");
    }
    if (!none) probed_groups.push_back(g);
  }
  if (probed_groups.empty()) {
    usage_error("{} {}: no run here has it; `skipframe probe --run DIR --samples 1024 --json > DIR/{}` makes one from "
                "a run's checkpoint",
                option, file_name, file_name);
  }
  return probed_groups;
}

}  // namespace skipframe
