// Bounds-checked readers shared by every parser. A parser never indexes the
// input directly: it asks these readers, which throw IoError naming the
// source, the byte offset (binary) or the line (text), and what was expected.
// That is what makes truncated files, absurd counts and garbage safe.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hairfab/util/error.h"

namespace hairfab::io {

static_assert(std::endian::native == std::endian::little,
              "binary hair formats are little-endian; a big-endian port must byte-swap");

// Whole file into memory. Throws IoError when it cannot be opened or read.
std::vector<char> read_file_bytes(const std::filesystem::path& path);

// A read-only memory map of a whole file: parsers read straight from the page
// cache, with no copy and no zero-filled buffer (for the large strand files
// that halves the read time). Throws IoError like read_file_bytes.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::span<const char> bytes() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

class ByteReader {
 public:
  ByteReader(std::span<const char> data, std::string source)
      : data_(data), source_(std::move(source)) {}

  std::size_t offset() const { return offset_; }
  std::size_t size() const { return data_.size(); }
  std::size_t remaining() const { return data_.size() - offset_; }
  bool at_end() const { return offset_ == data_.size(); }
  const std::string& source() const { return source_; }

  // Reads one little-endian value of trivially copyable type T.
  template <typename T>
  T read(std::string_view what) {
    static_assert(std::is_trivially_copyable_v<T>);
    require(sizeof(T), what);
    T value;
    std::memcpy(&value, data_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }

  // Reads count values of T into out (resized). Checks first that count
  // values fit in the rest of the input, so an absurd count never allocates.
  template <typename T>
  void read_array(std::vector<T>& out, std::size_t count, std::string_view what) {
    static_assert(std::is_trivially_copyable_v<T>);
    require_elements(count, sizeof(T), what);
    out.resize(count);
    if (count) std::memcpy(out.data(), data_.data() + offset_, count * sizeof(T));
    offset_ += count * sizeof(T);
  }

  // Raw bytes.
  std::span<const char> read_bytes(std::size_t n, std::string_view what) {
    require(n, what);
    auto s = data_.subspan(offset_, n);
    offset_ += n;
    return s;
  }

  void skip(std::size_t n, std::string_view what) {
    require(n, what);
    offset_ += n;
  }
  void seek(std::size_t offset, std::string_view what) {
    if (offset > data_.size())
      fail(std::string(what) + " at offset " + std::to_string(offset) + " is past the end (" +
           std::to_string(data_.size()) + " bytes)");
    offset_ = offset;
  }

  // Throws unless n bytes remain.
  void require(std::size_t n, std::string_view what) const {
    if (n > remaining())
      fail("truncated: expected " + std::to_string(n) + " bytes of " + std::string(what) +
           ", " + std::to_string(remaining()) + " left");
  }
  // Throws unless count elements of elem_size bytes remain (overflow-safe).
  void require_elements(std::size_t count, std::size_t elem_size, std::string_view what) const {
    if (elem_size && count > remaining() / elem_size)
      fail(std::string(what) + ": count " + std::to_string(count) + " needs " +
           (count > (std::size_t(1) << 50) ? std::string("more") : std::to_string(count * elem_size)) +
           " bytes but only " + std::to_string(remaining()) + " remain");
  }

  [[noreturn]] void fail(const std::string& reason) const { fail_at(offset_, reason); }
  // Fails naming an earlier offset, e.g. where a bad count was read.
  [[noreturn]] void fail_at(std::size_t offset, const std::string& reason) const {
    throw IoError(source_, reason, {.byte_offset = offset, .line = std::nullopt});
  }

 private:
  std::span<const char> data_;
  std::string source_;
  std::size_t offset_ = 0;
};

// Line-by-line reader for text formats. Lines end at \n; a trailing \r is
// dropped. Tokens are separated by spaces or tabs.
class LineReader {
 public:
  LineReader(std::span<const char> data, std::string source)
      : data_(data.data(), data.size()), source_(std::move(source)) {}

  // Next line into `line`; false at end of input.
  bool next(std::string_view& line);
  std::uint64_t line_number() const { return line_; }
  std::size_t offset() const { return offset_; }
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const std::string& reason) const {
    throw IoError(source_, reason, {.byte_offset = std::nullopt, .line = line_});
  }

  // Parse helpers that fail() with `what` in the message.
  float parse_float(std::string_view token, std::string_view what) const;
  double parse_double(std::string_view token, std::string_view what) const;
  long long parse_int(std::string_view token, std::string_view what) const;

 private:
  std::string_view data_;
  std::string source_;
  std::size_t offset_ = 0;
  std::uint64_t line_ = 0;
};

// Allocation-free cursor over the space/tab separated tokens of one line
// (the hot loop of the text parsers).
struct Tokens {
  std::string_view line;
  std::size_t pos = 0;
  bool next(std::string_view& tok) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
    if (pos == line.size()) return false;
    std::size_t start = pos;
    while (pos < line.size() && line[pos] != ' ' && line[pos] != '\t') ++pos;
    tok = line.substr(start, pos - start);
    return true;
  }
};

// Splits on spaces/tabs, skipping empty tokens.
std::vector<std::string_view> split_tokens(std::string_view line);

// Writers format into a string first, then hand it to
// hairfab::write_bytes_atomically (util/atomic_file.h).

// Appends the raw bytes of a trivially copyable value / array.
template <typename T>
void append_pod(std::string& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
void append_pod_array(std::string& out, const T* values, std::size_t count) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(values), count * sizeof(T));
}

}  // namespace hairfab::io
