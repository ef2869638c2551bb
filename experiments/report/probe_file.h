#pragma once
// A run directory's probe file (`skipframe probe --run DIR --json > DIR/FILE`), as the reports that
// read one per seed find it: its header, the checks that it is the run's own, and the walk over the
// seeds of every run group that looks it up, names the seeds without it and refuses when no run has
// it. `report --transfer` and `report --probe --probe-file` read the files' bodies their own way.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

// What a probe file of one checkpoint says it probed.
struct ProbeFileHeader {
  std::string scale;
  long long samples = 0;
  long long env_steps = 0;
  std::string task, method;  // empty where the file does not say (then not checked against the run)
  long long seed = -1;       // -1 where the file does not say
};

// The header of a probe file's JSON: `scale`, `samples`, `env_steps`, and `task`, `method`, `seed`
// where it says them. UsageError naming the file, the key and its value for a missing field or one
// of the wrong type.
ProbeFileHeader read_probe_header(const nlohmann::json& json, const std::filesystem::path& file);

// "seed 3 has" or "seeds 1, 2 have", for the messages about probe files.
std::string seeds_have(const std::vector<std::int64_t>& seeds);

// UsageError, naming `option`, unless `file_name` is a file name with no folder in it (a path would
// read one file for every seed).
void check_probe_file_name(const std::string& file_name, const std::string& option);

// UsageError when the probe file at `path` names another task, method or seed than the run `seed`
// of `group` it lies in: a file copied from another run would be counted as this one's seed.
void check_probe_file_names_its_run(const ProbeFileHeader& header, const std::filesystem::path& path,
                                    const CurveGroup& group, const SeedCurve& seed);

// Reads the file of seed `seed` of group `group` (indices into the walked runs) and returns its header.
using ReadProbeFile =
    std::function<ProbeFileHeader(std::size_t group, std::size_t seed, const std::filesystem::path& file)>;

// For each group of `runs` but the references, each seed's `file_name` in its run directory: `read`
// for each that has it, in order, then check_probe_file_names_its_run on the header it returns. The
// seeds without it are named on stderr, a line per group ("left out of the tables" where no seed
// has it). Returns the indices of the groups with at least one file. UsageError, naming `option`,
// for a file name with a folder in it and when no run has the file.
std::vector<std::size_t> walk_probe_files(const std::vector<CurveGroup>& runs, const std::string& file_name,
                                          const std::string& option, const ReadProbeFile& read);

}  // namespace skipframe
