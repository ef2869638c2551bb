#pragma once
// Lists one of a run's checkpoint files in its manifest as the file now is, as a binary that wrote
// it so would have: a test's edit is then what the checkpoint holds, not damage the manifest catches.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/trainer/checkpoint.h"

namespace skipframe::testing {

inline void relist_checkpoint_file(const std::filesystem::path& run, const std::string& name) {
  const std::filesystem::path edited = run / "checkpoint" / name;
  std::ifstream in(run / "checkpoint" / "MANIFEST.json");
  nlohmann::ordered_json manifest = nlohmann::ordered_json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
  for (auto& file : manifest["files"]) {
    if (file["name"] != name) continue;
    file["bytes"] = std::filesystem::file_size(edited);
    file["hash"] = manifest_hash(edited);
  }
  // The manifest's hash of itself, as write_checkpoint computes it.
  manifest.erase("manifest_hash");
  manifest["manifest_hash"] = text_hash(manifest.dump());
  std::ofstream(run / "checkpoint" / "MANIFEST.json") << manifest.dump(2);
}

}  // namespace skipframe::testing
