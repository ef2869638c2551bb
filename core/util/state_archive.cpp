#include "core/util/state_archive.h"

#include <cstring>
#include <fstream>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

constexpr char kMagic[] = "skipframe state archive 1\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;

std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

template <typename T>
void append(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
std::string raw(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

const char* type_name(char type) {
  switch (type) {
    case 'i': return "an integer";
    case 'd': return "a number";
    case 's': return "a string";
    case 'D': return "a list of numbers";
    case 'F': return "a list of float32";
    case 'B': return "bytes";
    default: return "an unknown type";
  }
}

template <typename T>
std::vector<T> unpack(const std::string& payload) {
  std::vector<T> values(payload.size() / sizeof(T));
  if (!values.empty()) std::memcpy(values.data(), payload.data(), values.size() * sizeof(T));
  return values;
}

}  // namespace

StateArchiveWriter::StateArchiveWriter(const StateArchiveReader& from) : entries_(from.entries_) {}

void StateArchiveWriter::put(const std::string& key, char type, std::string payload) {
  entries_[key] = {type, std::move(payload)};
}

void StateArchiveWriter::put_int(const std::string& key, std::int64_t value) {
  std::string p;
  append(p, value);
  put(key, 'i', p);
}
void StateArchiveWriter::put_double(const std::string& key, double value) {
  std::string p;
  append(p, value);
  put(key, 'd', p);
}
void StateArchiveWriter::put_string(const std::string& key, const std::string& value) { put(key, 's', value); }
void StateArchiveWriter::put_doubles(const std::string& key, const std::vector<double>& values) { put(key, 'D', raw(values)); }
void StateArchiveWriter::put_floats(const std::string& key, const std::vector<float>& values) { put(key, 'F', raw(values)); }
void StateArchiveWriter::put_bytes(const std::string& key, const std::vector<std::uint8_t>& values) { put(key, 'B', raw(values)); }

std::string StateArchiveWriter::serialize() const {
  std::string out(kMagic, kMagicSize);
  append(out, static_cast<std::uint64_t>(entries_.size()));
  for (const auto& [key, entry] : entries_) {
    append(out, static_cast<std::uint32_t>(key.size()));
    out += key;
    out += entry.first;
    append(out, static_cast<std::uint64_t>(entry.second.size()));
    out += entry.second;
  }
  append(out, fnv1a(out.data(), out.size()));
  return out;
}

void StateArchiveWriter::write(const std::filesystem::path& path) const { write_file_atomically(path, serialize()); }

StateArchiveReader::StateArchiveReader(const std::filesystem::path& path, std::uint64_t max_bytes) : source_(path.string()) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) usage_error("{} cannot be read: {}", source_, error.message());
  if (size > max_bytes) usage_error("{} is corrupt: {} bytes, more than the {} a state archive may hold", source_, size, max_bytes);
  std::ifstream in(path, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) usage_error("{} cannot be read", source_);
  parse(bytes);
}

StateArchiveReader::StateArchiveReader(const std::string& bytes, const std::string& source) : source_(source) { parse(bytes); }

void StateArchiveReader::parse(const std::string& bytes) {
  if (bytes.size() < kMagicSize + 16 || bytes.compare(0, kMagicSize, kMagic) != 0) {
    usage_error("{} is not a skipframe state archive (or one of another format)", source_);
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (fnv1a(bytes.data(), bytes.size() - 8) != stored) usage_error("{} is corrupt: its hash does not match its content", source_);
  std::size_t at = kMagicSize;
  const std::size_t end = bytes.size() - 8;
  const auto take = [&](std::size_t n) {
    if (n > end - at) usage_error("{} is corrupt: an entry runs past the end", source_);
    const std::size_t from = at;
    at += n;
    return from;
  };
  std::uint64_t count = 0;
  std::memcpy(&count, bytes.data() + take(8), 8);
  for (std::uint64_t i = 0; i < count; ++i) {
    std::uint32_t key_size = 0;
    std::memcpy(&key_size, bytes.data() + take(4), 4);
    const std::string key = bytes.substr(take(key_size), key_size);
    const char type = bytes[take(1)];
    std::uint64_t size = 0;
    std::memcpy(&size, bytes.data() + take(8), 8);
    if (size > end - at) usage_error("{} is corrupt: entry '{}' runs past the end", source_, key);
    entries_[key] = {type, bytes.substr(take(size), size)};
  }
  if (at != end) usage_error("{} is corrupt: {} bytes after its last entry", source_, end - at);
}

const std::string& StateArchiveReader::payload(const std::string& key, char type) const {
  const auto found = entries_.find(key);
  if (found == entries_.end()) usage_error("{} has no '{}' (written by another version?)", source_, key);
  if (found->second.first != type) {
    usage_error("{}: '{}' is {}, expected {}", source_, key, type_name(found->second.first), type_name(type));
  }
  const std::size_t unit = type == 'i' || type == 'd' || type == 'D' ? 8 : type == 'F' ? 4 : 1;
  if (found->second.second.size() % unit != 0 || ((type == 'i' || type == 'd') && found->second.second.size() != 8)) {
    usage_error("{} is corrupt: '{}' has {} bytes", source_, key, found->second.second.size());
  }
  return found->second.second;
}

std::int64_t StateArchiveReader::get_int(const std::string& key) const { return unpack<std::int64_t>(payload(key, 'i'))[0]; }
double StateArchiveReader::get_double(const std::string& key) const { return unpack<double>(payload(key, 'd'))[0]; }
std::string StateArchiveReader::get_string(const std::string& key) const { return payload(key, 's'); }
std::vector<double> StateArchiveReader::get_doubles(const std::string& key) const { return unpack<double>(payload(key, 'D')); }
std::vector<float> StateArchiveReader::get_floats(const std::string& key) const { return unpack<float>(payload(key, 'F')); }
std::vector<std::uint8_t> StateArchiveReader::get_bytes(const std::string& key) const {
  return unpack<std::uint8_t>(payload(key, 'B'));
}

}  // namespace skipframe
