#include "experiments/preset.h"

#include <algorithm>
#include <cstdlib>

#include "core/errors.h"

namespace skipframe {
namespace {

// Keys that describe the grid rather than a run.
const std::vector<std::string> kGridKeys = {"description", "tasks", "methods", "seeds", "variant", "name"};

bool is_grid_key(const std::string& key) {
  const std::string head = key.substr(0, key.find('.'));
  return std::find(kGridKeys.begin(), kGridKeys.end(), head) != kGridKeys.end();
}

// The run settings of a preset or variant table: everything but the grid keys.
Config run_settings(const Config& table) {
  Config settings;
  for (const std::string& key : table.keys()) {
    if (is_grid_key(key)) continue;
    settings.set_from_text(key + "=" + table.value_text(key));
  }
  return settings;
}

std::string sanitize(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return out;
}

std::vector<std::string> list_or(const Config& table, const std::string& key, const std::vector<std::string>& fallback) {
  return table.contains(key) ? table.get_string_list(key) : fallback;
}

std::vector<std::int64_t> int_list_or(const Config& table, const std::string& key,
                                      const std::vector<std::int64_t>& fallback) {
  return table.contains(key) ? table.get_int_list(key) : fallback;
}

}  // namespace

std::filesystem::path preset_directory() {
  const char* override_dir = std::getenv("SKIPFRAME_PRESET_DIR");
  return override_dir != nullptr ? std::filesystem::path(override_dir)
                                 : std::filesystem::path(SKIPFRAME_SOURCE_DIR) / "experiments" / "presets";
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(preset_directory(), error)) {
    if (entry.path().extension() == ".toml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

Preset load_preset(const std::string& name_or_path) {
  std::filesystem::path file = name_or_path;
  if (!std::filesystem::exists(file)) file = preset_directory() / (name_or_path + ".toml");
  if (!std::filesystem::exists(file)) {
    std::string known;
    for (const std::string& name : preset_names()) known += (known.empty() ? "" : ", ") + name;
    usage_error("preset '{}' is neither a file nor one of: {}", name_or_path, known);
  }
  return expand_preset(Config::load_file(file, {preset_directory()}), file.stem().string());
}

Preset expand_preset(const Config& preset, const std::string& name) {
  Preset result;
  result.name = name;
  result.description = preset.get_string("description", "");
  const std::vector<std::string> tasks = list_or(preset, "tasks", {});
  const std::vector<std::string> methods = list_or(preset, "methods", {});
  const std::vector<std::int64_t> seeds = int_list_or(preset, "seeds", {1});
  if (tasks.empty()) usage_error("preset {}: 'tasks' must list at least one task", name);
  if (methods.empty()) usage_error("preset {}: 'methods' must list at least one method", name);
  const Config shared = run_settings(preset);
  std::vector<Config> variants = preset.get_table_list("variant");
  const bool labelled = !variants.empty();
  if (!labelled) variants.emplace_back();
  for (const Config& variant : variants) {
    const std::string label = variant.get_string("name", "");
    if (labelled && label.empty()) usage_error("preset {}: every [[variant]] needs a name", name);
    const Config overrides = run_settings(variant);
    for (const std::string& task : list_or(variant, "tasks", tasks)) {
      for (const std::string& method : list_or(variant, "methods", methods)) {
        for (const std::int64_t seed : int_list_or(variant, "seeds", seeds)) {
          PresetRun run;
          run.config = shared;
          run.config.merge_from(overrides);
          run.config.set_string("run.task", task);
          run.config.set_string("run.method", method);
          run.config.set_int("run.seed", seed);
          if (!label.empty()) run.config.set_string("run.variant", label);
          run.name = task + "__" + method + (label.empty() ? "" : "__" + sanitize(label)) + "__s" + std::to_string(seed);
          result.runs.push_back(std::move(run));
        }
      }
    }
  }
  return result;
}

std::vector<PresetRun> filter_runs(const std::vector<PresetRun>& runs, const std::vector<std::string>& filters) {
  std::vector<PresetRun> kept;
  for (const PresetRun& run : runs) {
    bool keep = true;
    for (const std::string& filter : filters) {
      const auto equals = filter.find('=');
      if (equals == std::string::npos || equals == 0) {
        usage_error("--only '{}' is not key=value (e.g. --only run.task=cheetah-run)", filter);
      }
      const std::string key = filter.substr(0, equals), value = filter.substr(equals + 1);
      const std::string actual = run.config.contains(key) ? run.config.value_text(key) : "";
      const std::string unquoted =
          actual.size() >= 2 && actual.front() == '"' && actual.back() == '"' ? actual.substr(1, actual.size() - 2) : actual;
      keep = keep && unquoted == value;
    }
    if (keep) kept.push_back(run);
  }
  return kept;
}

}  // namespace skipframe
