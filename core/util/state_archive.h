#pragma once
// StateArchive: a small checkpoint file of named, typed values (the trainer's counters and
// generators, a relabeler's state), so that state is saved field by field rather than as a raw
// struct dump, and a file of another layout or a damaged one is refused by name instead of read
// as garbage. Written whole and renamed into place (write_file_atomically); its last 8 bytes are
// a 64-bit FNV-1a hash of everything before them, checked on load.
//
// Keys are dotted names ("counters.env_steps"); a reader refuses a missing key or one of another
// type with a UsageError naming the file and the key.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace skipframe {

class StateArchiveReader;

class StateArchiveWriter {
 public:
  StateArchiveWriter() = default;
  // Every entry of a read archive, to be changed and written again (tools, tests).
  explicit StateArchiveWriter(const StateArchiveReader& from);

  void put_int(const std::string& key, std::int64_t value);
  void put_double(const std::string& key, double value);
  void put_string(const std::string& key, const std::string& value);  // any bytes
  void put_doubles(const std::string& key, const std::vector<double>& values);
  void put_floats(const std::string& key, const std::vector<float>& values);
  void put_bytes(const std::string& key, const std::vector<std::uint8_t>& values);

  // The archive as bytes, and written atomically to `path` (UsageError naming it on failure).
  std::string serialize() const;
  void write(const std::filesystem::path& path) const;

 private:
  void put(const std::string& key, char type, std::string payload);
  std::map<std::string, std::pair<char, std::string>> entries_;
};

class StateArchiveReader {
 public:
  // Reads and checks the whole file (at most `max_bytes`); UsageError naming it when it is
  // missing, larger, truncated, of another format or fails its hash.
  explicit StateArchiveReader(const std::filesystem::path& path, std::uint64_t max_bytes = std::uint64_t{1} << 32);
  // From bytes (`source` names them in messages).
  StateArchiveReader(const std::string& bytes, const std::string& source);

  bool contains(const std::string& key) const { return entries_.count(key) > 0; }
  std::int64_t get_int(const std::string& key) const;
  double get_double(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  std::vector<double> get_doubles(const std::string& key) const;
  std::vector<float> get_floats(const std::string& key) const;
  std::vector<std::uint8_t> get_bytes(const std::string& key) const;
  const std::string& source() const { return source_; }

 private:
  friend class StateArchiveWriter;
  void parse(const std::string& bytes);
  const std::string& payload(const std::string& key, char type) const;
  std::string source_;
  std::map<std::string, std::pair<char, std::string>> entries_;
};

}  // namespace skipframe
