#include "core/trainer/checkpoint.h"

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <set>
#include <vector>

#include <fmt/format.h>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/text_file.h"

namespace skipframe {
namespace fs = std::filesystem;
namespace {

constexpr char kManifest[] = "MANIFEST.json";
constexpr char kCheckpoint[] = "checkpoint";
constexpr char kOldCheckpoint[] = "checkpoint.old";
constexpr char kTemporaryPrefix[] = "checkpoint.tmp-";
// Locked by the process that trains into a run directory; never renamed or replaced, so the lock
// holds whatever happens to the files beside it (config.toml is replaced atomically).
constexpr char kLockFile[] = ".lock";

constexpr std::uint64_t kMultiplier = 0x9E3779B97F4A7C15ull;

std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return h;
}

}  // namespace

std::uint64_t hash_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) usage_error("cannot read {}: {}", path.string(), std::strerror(errno));
  // Four independent lanes over 8-byte words, so the multiplications overlap.
  std::array<std::uint64_t, 4> lanes = {1, 2, 3, 4};
  std::vector<unsigned char> buffer(1 << 20);
  std::uint64_t total = 0;
  std::size_t filled = 0;  // bytes in buffer not yet hashed (fewer than 32 between reads)
  const auto consume = [&](std::size_t bytes) {
    std::size_t i = 0;
    for (; i + 32 <= bytes; i += 32) {
      for (int lane = 0; lane < 4; ++lane) {
        std::uint64_t word;
        std::memcpy(&word, buffer.data() + i + 8 * lane, 8);
        lanes[lane] = (lanes[lane] ^ word) * kMultiplier;
        lanes[lane] ^= lanes[lane] >> 31;
      }
    }
    return i;
  };
  while (true) {
    const ssize_t n = ::read(fd, buffer.data() + filled, buffer.size() - filled);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      usage_error("cannot read {}: {}", path.string(), std::strerror(saved));
    }
    if (n == 0) break;
    total += static_cast<std::uint64_t>(n);
    filled += static_cast<std::size_t>(n);
    const std::size_t used = consume(filled);
    std::memmove(buffer.data(), buffer.data() + used, filled - used);
    filled -= used;
  }
  ::close(fd);
  std::uint64_t h = mix(total);
  for (std::size_t i = 0; i < filled; ++i) h = (h ^ buffer[i]) * kMultiplier;
  for (std::uint64_t lane : lanes) h = mix(h ^ mix(lane));
  return h;
}

std::string manifest_hash(const fs::path& path) { return fmt::format("{:016x}", hash_file(path)); }

std::string text_hash(const std::string& text) {
  std::uint64_t h = mix(text.size());
  for (const unsigned char c : text) h = (h ^ c) * kMultiplier;
  return fmt::format("{:016x}", mix(h));
}

void sync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) usage_error("cannot open {} to flush it: {}", path.string(), std::strerror(errno));
  const int status = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (status != 0) usage_error("cannot flush {}: {}", path.string(), std::strerror(saved));
}

std::uint64_t write_checkpoint(const fs::path& run_dir, const std::function<void(const fs::path& dir)>& write_files,
                               const nlohmann::json& info) {
  static std::atomic<int> counter{0};
  const fs::path temporary =
      run_dir / fmt::format("{}{}-{}", kTemporaryPrefix, ::getpid(), counter.fetch_add(1));
  try {
    fs::remove_all(temporary);
    fs::create_directory(temporary);
    write_files(temporary);
    nlohmann::ordered_json manifest;
    manifest["format"] = kCheckpointDirectoryFormat;
    for (const auto& [key, value] : info.items()) manifest[key] = value;
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    std::uint64_t total = 0;
    std::vector<fs::path> entries;
    for (const auto& entry : fs::directory_iterator(temporary)) entries.push_back(entry.path());
    std::sort(entries.begin(), entries.end());
    for (const fs::path& file : entries) {
      sync_path(file);
      const std::uint64_t bytes = fs::file_size(file);
      total += bytes;
      files.push_back({{"name", file.filename().string()}, {"bytes", bytes}, {"hash", manifest_hash(file)}});
    }
    manifest["files"] = files;
    // The manifest vouches for itself too: a flipped byte in it is refused like one in a file.
    manifest["manifest_hash"] = text_hash(manifest.dump());
    write_file_atomically(temporary / kManifest, manifest.dump(2) + "\n");  // fsyncs the file and the directory
    sync_path(temporary);

    const fs::path target = run_dir / kCheckpoint;
    if (!fs::exists(target)) {
      fs::rename(temporary, target);
    } else if (::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(temporary);  // now the previous checkpoint
    } else {
      // No RENAME_EXCHANGE here: keep the previous one as checkpoint.old until the new one is in place.
      const fs::path old = run_dir / kOldCheckpoint;
      fs::remove_all(old);
      fs::rename(target, old);
      sync_path(run_dir);
      fs::rename(temporary, target);
      sync_path(run_dir);
      fs::remove_all(old);
    }
    // A checkpoint.old a resume started from (the fallback above was cut short) is superseded now.
    fs::remove_all(run_dir / kOldCheckpoint);
    sync_path(run_dir);
    return total;
  } catch (const fs::filesystem_error& e) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    usage_error("cannot write the checkpoint of {}: {}", run_dir.string(), e.what());
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    throw;
  }
}

nlohmann::json read_checkpoint_manifest(const fs::path& checkpoint_dir) {
  const fs::path manifest_path = checkpoint_dir / kManifest;
  if (!fs::is_regular_file(manifest_path)) {
    usage_error("{} is incomplete: it has no {} (the manifest is written last); refusing to load it",
                checkpoint_dir.string(), kManifest);
  }
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(read_text_file(manifest_path));
  } catch (const nlohmann::json::exception&) {
    usage_error("{} is corrupt: its manifest does not parse", checkpoint_dir.string());
  }
  if (!manifest.is_object() || !manifest.contains("format") || !manifest["format"].is_number_integer() ||
      !manifest.contains("files") || !manifest["files"].is_array()) {
    usage_error("{} is corrupt: its manifest lacks the format or the file list", checkpoint_dir.string());
  }
  const int format = manifest["format"].get<int>();
  if (format < 1 || format > kCheckpointDirectoryFormat) {
    usage_error("{} has checkpoint format {}; this build reads formats 1 to {}", checkpoint_dir.string(), format,
                kCheckpointDirectoryFormat);
  }
  if (format >= 2) {
    if (!manifest.contains("manifest_hash") || !manifest["manifest_hash"].is_string()) {
      usage_error("{} is corrupt: its manifest has no hash of its own", checkpoint_dir.string());
    }
    nlohmann::ordered_json body = nlohmann::ordered_json::parse(read_text_file(manifest_path));
    body.erase("manifest_hash");
    if (text_hash(body.dump()) != manifest["manifest_hash"].get<std::string>()) {
      usage_error("{} is corrupt: its manifest does not match its own hash", checkpoint_dir.string());
    }
  }
  return manifest;
}

bool has_checkpoint(const fs::path& run_dir) {
  return fs::exists(run_dir / kCheckpoint) || fs::exists(run_dir / kOldCheckpoint);
}

std::optional<fs::path> find_checkpoint(const fs::path& run_dir, const std::vector<std::string>& required_files) {
  fs::path dir = run_dir / kCheckpoint;
  if (!fs::exists(dir)) {
    // Only the two-rename fallback of write_checkpoint leaves checkpoint.old without checkpoint.
    dir = run_dir / kOldCheckpoint;
    if (!fs::exists(dir)) return std::nullopt;
  }
  const nlohmann::json manifest = read_checkpoint_manifest(dir);
  // Every file of the directory is listed, and every file a checkpoint must have is there.
  std::set<std::string> listed;
  for (const auto& file : manifest["files"]) {
    if (file.is_object() && file.contains("name") && file["name"].is_string()) listed.insert(file["name"].get<std::string>());
  }
  for (const std::string& name : required_files) {
    if (listed.count(name) == 0) usage_error("{} is incomplete: its manifest does not list {}", dir.string(), name);
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != kManifest && listed.count(name) == 0) {
      usage_error("{} is corrupt: {} is there but its manifest does not list it", dir.string(), name);
    }
  }
  for (const auto& file : manifest["files"]) {
    if (!file.is_object() || !file.contains("name") || !file["name"].is_string() || !file.contains("bytes") ||
        !file.contains("hash")) {
      usage_error("{} is corrupt: a manifest entry lacks its name, size or hash", dir.string());
    }
    const std::string name = file["name"].get<std::string>();
    if (name.empty() || name.find('/') != std::string::npos || name == "..") {
      usage_error("{} is corrupt: the manifest names '{}'", dir.string(), name);
    }
    const fs::path path = dir / name;
    if (!fs::is_regular_file(path)) usage_error("{} is incomplete: {} is missing", dir.string(), name);
    const std::uint64_t bytes = fs::file_size(path);
    if (bytes != file["bytes"].get<std::uint64_t>()) {
      usage_error("{} is corrupt: {} has {} bytes, the manifest says {}", dir.string(), name, bytes,
                  file["bytes"].get<std::uint64_t>());
    }
    if (manifest_hash(path) != file["hash"].get<std::string>()) {
      usage_error("{} is corrupt: {} does not match the hash in its manifest", dir.string(), name);
    }
  }
  return dir;
}

void remove_checkpoint_temporaries(const fs::path& run_dir) {
  std::error_code error;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(run_dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kTemporaryPrefix, 0) == 0) stale.push_back(entry.path());
  }
  for (const fs::path& path : stale) fs::remove_all(path, error);
}

RunDirectoryLock::RunDirectoryLock(const fs::path& run_dir) {
  const fs::path file = run_dir / kLockFile;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) usage_error("cannot lock {}: {}", file.string(), std::strerror(errno));
  // A few tries: a `sweep` checking whether the run is in use holds a shared lock for an instant.
  constexpr int kTries = 20;
  for (int attempt = 1; ::flock(fd_, LOCK_EX | LOCK_NB) != 0; ++attempt) {
    if (errno != EWOULDBLOCK || attempt == kTries) {
      ::close(fd_);
      fd_ = -1;
      usage_error("{} is in use: another skipframe process is training into it", run_dir.string());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

bool run_directory_in_use(const fs::path& run_dir) {
  const fs::path file = run_dir / kLockFile;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // releases the shared lock, if it was taken
  return held;
}

RunDirectoryLock::~RunDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace skipframe
