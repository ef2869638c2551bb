#include "core/trainer/tensorboard_log.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/util/checked_write.h"
#include "core/util/console.h"
#include "core/util/errors.h"
#include "core/util/tensorboard_events.h"

namespace skipframe {
namespace {

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "localhost";
  return name;
}

// `path`, or `path`.1, .2, ... the first that does not exist yet: a file is never written over.
std::filesystem::path first_free_path(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path free = path;
  for (int i = 1; std::filesystem::exists(free, error); ++i) free = path.string() + "." + std::to_string(i);
  return free;
}

}  // namespace

TensorBoardLog::TensorBoardLog(const std::filesystem::path& run_dir, const std::string& config_text) {
  begin(run_dir, config_text);
}

TensorBoardLog::TensorBoardLog(const std::filesystem::path& run_dir, const std::string& file_name, std::uint64_t bytes,
                               const std::string& config_text) {
  const std::filesystem::path file = run_dir / "tb" / file_name;
  std::error_code error;
  const bool there = std::filesystem::is_regular_file(file, error) && std::filesystem::file_size(file, error) >= bytes;
  if (there && file_name.find('/') == std::string::npos) {
    try {
      writer_ = std::make_unique<TensorBoardEventWriter>(file, bytes);
      return;
    } catch (const UsageError& damaged) {
      // A derived log must not stop the run: the file goes out of tb/ under a name without
      // "tfevents" (TensorBoard reads every such file below its --logdir), and eval.csv and
      // train.csv keep every value.
      std::string name = file_name;
      if (const auto at = name.find("tfevents"); at != std::string::npos) name.replace(at, 8, "damaged");
      const std::filesystem::path aside = first_free_path(run_dir / "tb.corrupt" / name);
      std::filesystem::create_directories(aside.parent_path(), error);
      if (!error) std::filesystem::rename(file, aside, error);
      if (error) {
        say("warning: the run's TensorBoard log cannot go on ({}), nor be moved out of tb/ ({}): it goes on in a new "
            "file beside it (eval.csv and train.csv hold every value)",
            damaged.what(), error.message());
      } else {
        say("warning: the run's TensorBoard log cannot go on ({}): it is moved to {} and goes on in a new file "
            "(eval.csv and train.csv hold every value)",
            damaged.what(), aside.string());
      }
      begin(run_dir, config_text);
      return;
    }
  }
  say("warning: {} is missing or shorter than the checkpoint's {} bytes: the run's TensorBoard log goes on in a new "
      "file",
      file.string(), bytes);
  begin(run_dir, config_text);
}

TensorBoardLog::~TensorBoardLog() = default;

void TensorBoardLog::begin(const std::filesystem::path& run_dir, const std::string& config_text) {
  const std::filesystem::path folder = run_dir / "tb";
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) usage_error("cannot create {}: {}", folder.string(), error.message());
  sync_directory(run_dir);
  const double now = tensorboard_wall_time();
  // Two files begun in one second (a resume right after a lost tb/): keep both.
  const std::filesystem::path file = first_free_path(folder / tensorboard_event_file_name(now, host_name()));
  writer_ = std::make_unique<TensorBoardEventWriter>(file);
  writer_->write_text(0, now, "config", "```toml\n" + config_text + "```");
}

void TensorBoardLog::write_row(const std::string& group, const std::vector<std::string>& columns,
                               const std::vector<double>& row) {
  if (columns.empty() || row.size() != columns.size()) {
    throw std::logic_error("a TensorBoard row must have one value per column, env_step first");
  }
  std::vector<std::pair<std::string, double>> scalars;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (!std::isnan(row[i])) scalars.emplace_back(group + "/" + columns[i], row[i]);
  }
  writer_->write_scalars(static_cast<std::int64_t>(row[0]), tensorboard_wall_time(), scalars);
}

std::string TensorBoardLog::file_name() const { return writer_->path().filename().string(); }

std::uint64_t TensorBoardLog::size() const { return writer_->size(); }

}  // namespace skipframe
