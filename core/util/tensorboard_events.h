#pragma once
// TensorBoard event files, written without a protobuf dependency: a TFRecord stream of
// hand-encoded tensorflow.Event messages that TensorBoard reads like those TensorFlow writes.
//
// The formats followed are the published specifications: TFRecord framing ("TFRecords format
// details" in TensorFlow's documentation) and the messages of event.proto, summary.proto,
// tensor.proto, tensor_shape.proto and types.proto (tensorflow/core/util, tensorflow/core/framework;
// TensorBoard's copies under tensorboard/compat/proto).
//
// Each write_* call is one record, appended whole and fsync'd (DurableAppendFile), so a killed run
// leaves only complete records, and a resumed run can drop exactly the records written after its
// checkpoint by reopening the file at the checkpointed size().
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace skipframe {

class DurableAppendFile;

class TensorBoardEventWriter {
 public:
  // keep_bytes == 0: creates `file` (refusing an existing one) and writes its first record, the
  // file_version event TensorBoard expects. keep_bytes > 0 (a size() checkpointed earlier, never 0
  // since the first record is written here): resumes `file`, cutting it back to its first
  // keep_bytes bytes; refuses a missing file, one shorter than keep_bytes, or a keep_bytes that does
  // not end on a record boundary.
  explicit TensorBoardEventWriter(const std::filesystem::path& file, std::uint64_t keep_bytes = 0);
  ~TensorBoardEventWriter();
  TensorBoardEventWriter(const TensorBoardEventWriter&) = delete;
  TensorBoardEventWriter& operator=(const TensorBoardEventWriter&) = delete;

  // One event holding every (tag, value) pair; nothing is written for an empty list. Values are
  // stored as float32 (simple_value is a float): they are rounded to float, a finite value beyond
  // float's range becomes +-inf, and NaN and inf are written as the float NaN and inf, which
  // TensorBoard shows.
  void write_scalars(std::int64_t step, double wall_time, const std::vector<std::pair<std::string, double>>& scalars);

  // One event for TensorBoard's text plugin: `text` (markdown) as a string scalar under `tag`.
  void write_text(std::int64_t step, double wall_time, const std::string& tag, const std::string& text);

  // Bytes in the file, all of them complete records: what a checkpoint stores to resume with.
  std::uint64_t size() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::unique_ptr<DurableAppendFile> file_;
};

// The name TensorFlow gives an event file: "events.out.tfevents.<whole seconds, 10 digits>.<host>".
// TensorBoard finds event files in a log directory by the "tfevents" in their names.
std::string tensorboard_event_file_name(double wall_time, const std::string& host);

// Now, as an Event's wall_time: seconds since the Unix epoch.
double tensorboard_wall_time();

}  // namespace skipframe
