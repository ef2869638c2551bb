#pragma once
// Checkpoint directories: how a run's checkpoint is written, found and checked.
//
//   RUN/checkpoint/            the newest complete checkpoint (never anything else)
//     agent.pt                 Agent::save (networks, optimizers, temperature, generators)
//     replay.bin               ReplayStore::save (both views, actions, encoded frames)
//     trainer.bin              the trainer's loop state (counters, generators, open episode)
//     config.toml              the run's settings when it was written
//     MANIFEST.json            written last: format, env step, every file's size and hash
//   RUN/checkpoint.tmp-PID-N/  a checkpoint being written (ignored, removed when found later)
//
// write_checkpoint fills a fresh temporary directory, fsyncs every file, writes the manifest,
// fsyncs the directory and then exchanges it with RUN/checkpoint in one rename
// (renameat2 RENAME_EXCHANGE; on file systems without it, two renames with RUN/checkpoint.old as
// the fallback the reader also accepts). The previous checkpoint stays complete until the new one
// is. A checkpoint is loaded only when its manifest is present and every file has the size and
// hash it lists.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace skipframe {

// 2: the manifest carries a hash of itself (format 1 is still read).
inline constexpr int kCheckpointDirectoryFormat = 2;

// The files a training checkpoint must hold (agent, replay store, trainer state, settings).
inline const std::vector<std::string> kCheckpointFiles = {"agent.pt", "config.toml", "replay.bin", "trainer.bin"};

// 64-bit hash of a file's bytes (not cryptographic: it catches truncation and corruption).
std::uint64_t hash_file(const std::filesystem::path& path);
// hash_file as MANIFEST.json lists it: 16 lower-case hex digits.
std::string manifest_hash(const std::filesystem::path& path);
// The same hash of a string (the manifest's hash of itself).
std::string text_hash(const std::string& text);

// fsync a file or a directory (UsageError naming it when that fails).
void sync_path(const std::filesystem::path& path);

// Writes RUN/checkpoint atomically: `write_files(dir)` writes the files into the temporary
// directory `dir`; `info` goes into the manifest beside the file list. Returns the bytes written.
std::uint64_t write_checkpoint(const std::filesystem::path& run_dir,
                               const std::function<void(const std::filesystem::path& dir)>& write_files,
                               const nlohmann::json& info);

// The run's complete checkpoint directory, verified against its manifest; nullopt when the run has
// none (temporary directories never count). A checkpoint that is present but incomplete or
// corrupt is a UsageError naming what is wrong: it is never loaded, and never silently skipped.
// Every file in the directory must be listed and `required_files` must all be there.
std::optional<std::filesystem::path> find_checkpoint(const std::filesystem::path& run_dir,
                                                     const std::vector<std::string>& required_files = kCheckpointFiles);

// Whether the run has a checkpoint directory at all (complete or not; temporaries never count).
bool has_checkpoint(const std::filesystem::path& run_dir);

// The manifest of a verified checkpoint directory.
nlohmann::json read_checkpoint_manifest(const std::filesystem::path& checkpoint_dir);

// Removes RUN/checkpoint.tmp-* left behind by a killed process (call only while holding the lock).
void remove_checkpoint_temporaries(const std::filesystem::path& run_dir);

// An exclusive advisory lock (flock) on RUN/.lock for as long as the object lives, so two
// processes never train into one run directory. It is taken before anything else is written
// there, on a file nothing renames. A lock held for more than a second is a
// UsageError (shorter holds are run_directory_in_use's checks, waited out); the kernel releases
// it when the process dies, however it dies.
class RunDirectoryLock {
 public:
  explicit RunDirectoryLock(const std::filesystem::path& run_dir);
  ~RunDirectoryLock();
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// Whether another process holds RUN's RunDirectoryLock, i.e. is training into RUN now: false when
// RUN/.lock is missing. It takes a shared lock for an instant, which a RunDirectoryLock being
// taken at that moment waits out.
bool run_directory_in_use(const std::filesystem::path& run_dir);

}  // namespace skipframe
