#pragma once
// A minimal binary archive for checkpoints: tagged fields, so that a file from another version, another scene
// or another backend is refused with a clear message instead of being misread. Values are stored bit for bit
// (doubles as their 8 bytes), which is what makes a resumed run bit-identical to an uninterrupted one.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace shaker {

class ArchiveWriter {
 public:
  template <class T>
  void put(const char* tag, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    header(tag, sizeof(T), 1);
    append(&value, sizeof(T));
  }
  template <class T>
  void put(const char* tag, const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    header(tag, sizeof(T), values.size());
    append(values.data(), values.size() * sizeof(T));
  }
  void put(const char* tag, const std::string& text) {
    header(tag, 1, text.size());
    append(text.data(), text.size());
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void header(const char* tag, std::uint64_t element, std::uint64_t count) {
    std::uint32_t n = static_cast<std::uint32_t>(std::strlen(tag));
    append(&n, sizeof n);
    append(tag, n);
    append(&element, sizeof element);
    append(&count, sizeof count);
  }
  void append(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class ArchiveReader {
 public:
  ArchiveReader(std::string bytes, std::string name) : bytes_(std::move(bytes)), name_(std::move(name)) {}
  template <class T>
  void get(const char* tag, T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    expect(tag, sizeof(T), 1);
    take(&value, sizeof(T));
  }
  template <class T>
  void get(const char* tag, std::vector<T>& values, size_t max_count = size_t(1) << 32) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t count = expect(tag, sizeof(T), -1);
    if (count > max_count || count * sizeof(T) > bytes_.size() - pos_)
      fail(std::string("field ") + tag + " is truncated or too large");
    values.resize(count);
    take(values.data(), count * sizeof(T));
  }
  void get(const char* tag, std::string& text) {
    std::uint64_t count = expect(tag, 1, -1);
    if (count > bytes_.size() - pos_) fail(std::string("field ") + tag + " is truncated");
    text.assign(bytes_.data() + pos_, count);
    pos_ += count;
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(name_ + ": " + why + " (at byte " + std::to_string(pos_) +
                     "); not a checkpoint of this version");
  }

 private:
  std::uint64_t expect(const char* tag, std::uint64_t element, long long count) {
    std::uint32_t n = 0;
    take(&n, sizeof n);
    if (n > 256 || n > bytes_.size() - pos_) fail(std::string("expected field ") + tag);
    std::string found(bytes_.data() + pos_, n);
    pos_ += n;
    if (found != tag) fail(std::string("expected field ") + tag + ", found " + found);
    std::uint64_t e = 0, c = 0;
    take(&e, sizeof e);
    take(&c, sizeof c);
    if (e != element) fail(std::string("field ") + tag + " has the wrong element size");
    if (count >= 0 && c != static_cast<std::uint64_t>(count))
      fail(std::string("field ") + tag + " has the wrong length");
    return c;
  }
  void take(void* p, size_t n) {
    if (n > bytes_.size() - pos_) fail("file ends early");
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy must not get
    std::memcpy(p, bytes_.data() + pos_, n);
    pos_ += n;
  }
  std::string bytes_, name_;
  size_t pos_ = 0;
};

// A checkpoint on disk is the archive followed by its 64-bit FNV-1a hash, so any damage is detected up front.
inline std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}
inline std::string seal(const std::string& payload) {
  std::uint64_t h = fnv1a(payload);
  return payload + std::string(reinterpret_cast<const char*>(&h), sizeof h);
}
inline std::string unseal(const std::string& file, const std::string& name) {
  if (file.size() < sizeof(std::uint64_t)) throw InputError(name + ": too short for a checkpoint");
  std::string payload = file.substr(0, file.size() - sizeof(std::uint64_t));
  std::uint64_t h = 0;
  std::memcpy(&h, file.data() + payload.size(), sizeof h);
  if (h != fnv1a(payload))
    throw InputError(name + ": checksum mismatch: the checkpoint is damaged or truncated");
  return payload;
}
// A sealed file's payload, checked: `what` names it in refusals ("a checkpoint").
inline std::string read_sealed_file(const std::string& path, const std::string& what) {
  refuse_irregular_file(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + what);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return unseal(buffer.str(), path);
}

}  // namespace shaker
