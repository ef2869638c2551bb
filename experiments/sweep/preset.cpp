#include "experiments/sweep/preset.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "agents/api/method_spec.h"
#include "core/util/errors.h"
#include "envs/task_registry.h"

namespace skipframe {
namespace {

// Keys that describe the grid rather than a run.
const std::vector<std::string> kGridKeys = {"description", "tasks", "methods", "seeds", "variant", "name",
                                            "override", "variants", "slurm"};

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

// A name in a preset's list must be a real task or method: a typo would otherwise silently
// match no run (overrides) or fail only when that run starts (grids).
void check_names(const std::vector<std::string>& names, const std::vector<std::string>& known,
                 const std::string& where, const std::string& kind) {
  for (const std::string& name : names) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      usage_error("{}: '{}' is not a {} (known: {})", where, name, kind, fmt::join(known, ", "));
    }
  }
}

// Whether the setting at `key` reads as `value` from the command line: strings as they are (TOML
// text would quote them), numbers by value (1e5 matches 100000).
bool setting_equals(const Config& config, const std::string& key, const std::string& value) {
  try {
    return config.get_string(key) == value;
  } catch (const UsageError&) {
    // not a string
  }
  const std::string actual = config.value_text(key);
  if (actual == value) return true;
  char* end_actual = nullptr;
  char* end_value = nullptr;
  const double a = std::strtod(actual.c_str(), &end_actual), v = std::strtod(value.c_str(), &end_value);
  return *end_actual == '\0' && *end_value == '\0' && !value.empty() && a == v;
}

struct Override {
  std::string name;
  std::vector<std::string> tasks, methods, variants;  // empty: any
  Config settings;
  bool matches(const std::string& task, const std::string& method, const std::string& variant) const {
    auto in = [](const std::vector<std::string>& list, const std::string& value) {
      return list.empty() || std::find(list.begin(), list.end(), value) != list.end();
    };
    return in(tasks, task) && in(methods, method) && in(variants, variant);
  }
};

std::vector<Override> read_overrides(const Config& preset, const std::string& name,
                                     const std::vector<std::string>& variant_names) {
  std::vector<Override> overrides;
  std::vector<std::string> names;
  for (const std::string& key : preset.keys()) {
    if (key.rfind("override.", 0) != 0) continue;
    const std::string rest = key.substr(9);
    const std::string label = rest.substr(0, rest.find('.'));
    if (rest.find('.') == std::string::npos) {
      usage_error("preset {}: '{}' must be a table ([override.{}] with tasks/methods/variants and settings)", name, key,
                  label);
    }
    if (std::find(names.begin(), names.end(), label) == names.end()) names.push_back(label);
  }
  std::sort(names.begin(), names.end());
  for (const std::string& label : names) {
    const Config table = preset.get_table("override." + label);
    const std::string where = fmt::format("preset {} [override.{}]", name, label);
    Override entry;
    entry.name = label;
    entry.tasks = list_or(table, "tasks", {});
    entry.methods = list_or(table, "methods", {});
    entry.variants = list_or(table, "variants", {});
    check_names(entry.tasks, task_names(), where + " tasks", "task");
    check_names(entry.methods, method_names(), where + " methods", "method");
    check_names(entry.variants, variant_names, where + " variants", "variant of this preset");
    entry.settings = run_settings(table);
    if (entry.settings.keys().empty()) usage_error("{}: sets nothing", where);
    overrides.push_back(std::move(entry));
  }
  return overrides;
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
  // A path only when it names a file: a sweep folder named after its preset (runs/fig4 when run
  // from runs/) is not a preset file.
  std::filesystem::path file = name_or_path;
  if (!std::filesystem::is_regular_file(file)) file = preset_directory() / (name_or_path + ".toml");
  if (!std::filesystem::is_regular_file(file)) {
    std::string known;
    for (const std::string& name : preset_names()) known += (known.empty() ? "" : ", ") + name;
    usage_error("preset '{}' is neither a file nor one of: {}", name_or_path, known);
  }
  return expand_preset(Config::load_file(file, {preset_directory()}), file.stem().string());
}

Preset expand_preset(const Config& preset, const std::string& name) {
  Preset result;
  result.name = name;
  result.source = preset;
  result.description = preset.get_string("description", "");
  const std::vector<std::string> tasks = list_or(preset, "tasks", {});
  const std::vector<std::string> methods = list_or(preset, "methods", {});
  const std::vector<std::int64_t> seeds = int_list_or(preset, "seeds", {1});
  if (tasks.empty()) usage_error("preset {}: 'tasks' must list at least one task", name);
  if (methods.empty()) usage_error("preset {}: 'methods' must list at least one method", name);
  check_names(tasks, task_names(), fmt::format("preset {} tasks", name), "task");
  check_names(methods, method_names(), fmt::format("preset {} methods", name), "method");
  const Config shared = run_settings(preset);
  std::vector<Config> variants = preset.get_table_list("variant");
  const bool labelled = !variants.empty();
  if (!labelled) variants.emplace_back();
  std::vector<std::string> variant_names;
  for (const Config& variant : variants) {
    const std::string label = variant.get_string("name", "");
    if (labelled && label.empty()) usage_error("preset {}: every [[variant]] needs a name", name);
    if (std::find(variant_names.begin(), variant_names.end(), label) != variant_names.end()) {
      usage_error("preset {}: two variants are named '{}'", name, label);
    }
    variant_names.push_back(label);
  }
  const std::vector<Override> overrides = read_overrides(preset, name, variant_names);
  for (const Config& variant : variants) {
    const std::string label = variant.get_string("name", "");
    const Config variant_settings = run_settings(variant);
    const std::string where = fmt::format("preset {} variant '{}'", name, label);
    check_names(list_or(variant, "tasks", {}), task_names(), where + " tasks", "task");
    check_names(list_or(variant, "methods", {}), method_names(), where + " methods", "method");
    for (const std::string& task : list_or(variant, "tasks", tasks)) {
      for (const std::string& method : list_or(variant, "methods", methods)) {
        for (const std::int64_t seed : int_list_or(variant, "seeds", seeds)) {
          PresetRun run;
          run.config = shared;
          run.config.merge_from(variant_settings);
          for (const Override& entry : overrides) {
            if (entry.matches(task, method, label)) run.config.merge_from(entry.settings);
          }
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

void apply_settings(std::vector<PresetRun>& runs, const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) {
    const std::string key = assignment.substr(0, assignment.find('='));
    for (const char* naming : {"run.task", "run.method", "run.seed", "run.variant"}) {
      if (key == naming) {
        usage_error("{} names a sweep's runs and cannot be set for all of them: use --grid {}=... (or --only)", key,
                    key.substr(4));
      }
    }
  }
  for (PresetRun& run : runs) {
    for (const std::string& assignment : assignments) run.config.set_from_text(assignment);
  }
}

namespace {

// The keys a grid may name by their last word only.
std::string grid_key(const std::string& key) {
  for (const char* run_key : {"seed", "task", "method", "obs"}) {
    if (key == run_key) return std::string("run.") + run_key;
  }
  return key;
}

// A grid label for a directory name: sanitize() keeping '='.
std::string grid_label(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '=' ? c : '_';
  return out;
}

struct Grid {
  std::string key;
  std::vector<std::string> values;
};

// "agent.critic_lr=1e-3,1e-4": the key (seed, task, method, obs for short) and its values, each once.
Grid parse_grid(const std::string& grid) {
  const auto equals = grid.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == grid.size()) {
    usage_error("--grid '{}' is not key=value,value,... (e.g. --grid agent.critic_lr=1e-3,1e-4)", grid);
  }
  Grid parsed{grid_key(grid.substr(0, equals)), {}};
  std::istringstream parts(grid.substr(equals + 1));
  for (std::string part; std::getline(parts, part, ',');) {
    if (part.empty()) usage_error("--grid '{}' has an empty value", grid);
    if (std::find(parsed.values.begin(), parsed.values.end(), part) != parsed.values.end()) {
      usage_error("--grid '{}' names {} twice", grid, part);
    }
    parsed.values.push_back(part);
  }
  return parsed;
}

bool is_list_grid(const std::string& key) { return key == "run.seed" || key == "run.task" || key == "run.method"; }

std::string run_name(const Config& config, const std::string& labels) {
  const std::string variant = config.get_string("run.variant", "");
  std::string name = config.get_string("run.task") + "__" + config.get_string("run.method");
  if (!variant.empty()) name += "__" + sanitize(variant);
  return name + labels + "__s" + std::to_string(config.get_int("run.seed"));
}

}  // namespace

Preset apply_list_grids(const Preset& preset, const std::vector<std::string>& grids, std::vector<std::string>& rest) {
  Config source = preset.source;
  bool changed = false;
  rest.clear();
  for (const std::string& grid : grids) {
    const Grid parsed = parse_grid(grid);
    if (!is_list_grid(parsed.key)) {
      rest.push_back(grid);
      continue;
    }
    const std::string& key = parsed.key;
    const std::vector<std::string>& values = parsed.values;
    if (key == "run.seed") {
      std::vector<std::int64_t> seeds;
      for (const std::string& value : values) {
        char* end = nullptr;
        const long long seed = std::strtoll(value.c_str(), &end, 10);
        if (end != value.c_str() + value.size() || seed < 0) usage_error("--grid '{}': '{}' is not a seed", grid, value);
        seeds.push_back(seed);
      }
      source.erase("seeds");
      source.set_from_text("seeds=[" + fmt::format("{}", fmt::join(seeds, ", ")) + "]");
    } else {
      source.set_string_list(key == "run.task" ? "tasks" : "methods", values);
    }
    changed = true;
  }
  return changed ? expand_preset(source, preset.name) : preset;
}

std::vector<PresetRun> expand_grid(const std::vector<PresetRun>& runs, const std::vector<std::string>& grids) {
  std::vector<Grid> parsed;
  for (const std::string& grid : grids) {
    Grid entry = parse_grid(grid);
    if (is_list_grid(entry.key)) throw std::logic_error("expand_grid: " + entry.key + " is apply_list_grids' grid");
    for (const Grid& earlier : parsed) {
      if (earlier.key == entry.key) usage_error("--grid names {} twice: give its values in one --grid", entry.key);
    }
    parsed.push_back(std::move(entry));
  }
  // Each run with the labels its directory gets so far and the preset's own variant (its name's).
  struct Expanded {
    PresetRun run;
    std::string labels;
    std::string own_variant;
  };
  std::vector<Expanded> expanded;
  for (const PresetRun& run : runs) expanded.push_back({run, "", run.config.get_string("run.variant", "")});
  for (const Grid& grid : parsed) {
    const std::string leaf = grid.key.substr(grid.key.rfind('.') + 1);
    std::vector<Expanded> crossed;
    std::vector<std::string> names;
    for (const Expanded& entry : expanded) {
      for (const std::string& value : grid.values) {
        Expanded copy = entry;
        copy.run.config.set_from_text(grid.key + "=" + value);
        const std::string label = leaf + "=" + copy.run.config.value_argument(grid.key);  // joint, not 'joint'
        const std::string variant = copy.run.config.get_string("run.variant", "");
        copy.labels += "__" + grid_label(label);
        copy.run.config.set_string("run.variant", variant.empty() ? label : variant + " " + label);
        Config named = copy.run.config;
        named.set_string("run.variant", copy.own_variant);
        copy.run.name = run_name(named, copy.labels);
        if (std::find(names.begin(), names.end(), copy.run.name) != names.end()) {
          usage_error("--grid {}: two of its values give the run directory {}", grid.key, copy.run.name);
        }
        names.push_back(copy.run.name);
        crossed.push_back(std::move(copy));
      }
    }
    expanded = std::move(crossed);
  }
  std::vector<PresetRun> result;
  for (Expanded& entry : expanded) result.push_back(std::move(entry.run));
  return result;
}

namespace {

// One --only filter, split once: "method=sac,sac_idm" keeps either value.
struct RunFilter {
  std::string key;
  std::string value;                      // as given
  std::vector<std::string> alternatives;  // its comma-separated parts
};

RunFilter parse_filter(const std::string& filter) {
  const auto equals = filter.find('=');
  if (equals == std::string::npos || equals == 0) {
    usage_error("--only '{}' is not key=value (e.g. --only run.task=cheetah-run)", filter);
  }
  RunFilter parsed{filter.substr(0, equals), filter.substr(equals + 1), {}};
  std::istringstream parts(parsed.value);
  for (std::string part; std::getline(parts, part, ',');) {
    if (!part.empty()) parsed.alternatives.push_back(part);
  }
  return parsed;
}

// The whole value is tried first, so a setting whose own text holds a comma still matches itself.
bool run_matches(const Config& config, const RunFilter& filter) {
  if (!config.contains(filter.key)) return false;
  if (setting_equals(config, filter.key, filter.value)) return true;
  if (filter.key == "run.variant") {  // a grid's runs: the preset's variant, then " " and the grid's labels
    const std::string variant = config.get_string("run.variant");
    const auto begins = [&](const std::string& own) { return variant.rfind(own + " ", 0) == 0; };
    if (begins(filter.value) || std::any_of(filter.alternatives.begin(), filter.alternatives.end(), begins)) return true;
  }
  return std::any_of(filter.alternatives.begin(), filter.alternatives.end(),
                     [&](const std::string& alternative) { return setting_equals(config, filter.key, alternative); });
}

}  // namespace

std::vector<PresetRun> filter_runs(const std::vector<PresetRun>& runs, const std::vector<std::string>& filters) {
  std::vector<RunFilter> parsed;
  for (const std::string& filter : filters) parsed.push_back(parse_filter(filter));
  std::vector<PresetRun> kept;
  for (const PresetRun& run : runs) {
    const bool keep = std::all_of(parsed.begin(), parsed.end(),
                                  [&](const RunFilter& filter) { return run_matches(run.config, filter); });
    if (keep) kept.push_back(run);
  }
  return kept;
}

}  // namespace skipframe
