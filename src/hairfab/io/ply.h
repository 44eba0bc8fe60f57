// Generic PLY reader and writer (Greg Turk's polygon file format, as described
// in http://paulbourke.net/dataformats/ply/ and implemented by rply/hapPLY).
//
// A PLY file is a text header followed by data in one of three encodings
// (ascii, binary_little_endian, binary_big_endian). The header declares
// elements (a name and a row count), each with an ordered list of properties:
// scalars of one of eight types, or lists (a count of an integer type followed
// by that many values). Type names of both PLY generations are accepted:
//   char/int8  uchar/uint8  short/int16  ushort/uint16
//   int/int32  uint/uint32  float/float32  double/float64
//
// parse_ply reads every element into column storage (one packed array per
// property, native endianness) so that consumers (ply_strands, ply_mesh) can
// pull whole columns with one conversion loop instead of a virtual call per
// value. Fixed-layout binary rows are de-interleaved with strided copies.
//
// Safety: counts are checked against the remaining bytes (binary) and the
// remaining lines and bytes (ascii) before anything is allocated; every error
// throws IoError naming the source, the byte offset (binary) or the line
// (ascii), and what was expected.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hairfab/core/units.h"
#include "hairfab/util/error.h"

namespace hairfab::io {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class PlyType : std::uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

// Size in bytes of one value.
std::size_t ply_type_size(PlyType type);
// Name written by serialize_ply: char uchar short ushort int uint float double.
std::string_view ply_type_name(PlyType type);
// Accepts both spellings (uchar and uint8, float and float32, ...).
std::optional<PlyType> parse_ply_type(std::string_view name);
bool ply_type_is_integer(PlyType type);
// Largest value of an integer type (the longest list its count can give); 0 for floats.
std::uint64_t ply_type_max(PlyType type);
// "ascii", "binary_little_endian", "binary_big_endian".
std::string_view ply_format_name(PlyFormat format);

// True for the eight C++ types that PLY values can have.
template <typename T>
inline constexpr bool kIsPlyValueType =
    std::is_same_v<T, std::int8_t> || std::is_same_v<T, std::uint8_t> ||
    std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t> ||
    std::is_same_v<T, std::int32_t> || std::is_same_v<T, std::uint32_t> ||
    std::is_same_v<T, float> || std::is_same_v<T, double>;

// The PlyType of a C++ arithmetic type (int8_t .. double).
template <typename T>
constexpr PlyType ply_type_of() {
  if constexpr (std::is_same_v<T, std::int8_t>) return PlyType::kInt8;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return PlyType::kUint8;
  else if constexpr (std::is_same_v<T, std::int16_t>) return PlyType::kInt16;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return PlyType::kUint16;
  else if constexpr (std::is_same_v<T, std::int32_t>) return PlyType::kInt32;
  else if constexpr (std::is_same_v<T, std::uint32_t>) return PlyType::kUint32;
  else if constexpr (std::is_same_v<T, float>) return PlyType::kFloat32;
  else {
    static_assert(std::is_same_v<T, double>, "not a PLY value type");
    return PlyType::kFloat64;
  }
}

// Calls f(T{}) with the C++ type of `type` (one switch, then typed code).
template <typename F>
decltype(auto) visit_ply_type(PlyType type, F&& f) {
  switch (type) {
    case PlyType::kInt8: return f(std::int8_t{});
    case PlyType::kUint8: return f(std::uint8_t{});
    case PlyType::kInt16: return f(std::int16_t{});
    case PlyType::kUint16: return f(std::uint16_t{});
    case PlyType::kInt32: return f(std::int32_t{});
    case PlyType::kUint32: return f(std::uint32_t{});
    case PlyType::kFloat32: return f(float{});
    case PlyType::kFloat64: break;
  }
  return f(double{});
}

// Converts between value types without undefined behaviour: floating values
// going to an integer type are clamped to its range, NaN becomes 0; doubles
// beyond the float range become +-inf.
template <typename To, typename From>
To ply_convert(From v) {
  if constexpr (std::is_integral_v<To> && std::is_floating_point_v<From>) {
    if (!(v == v)) return To{0};
    constexpr double lo = static_cast<double>(std::numeric_limits<To>::lowest());
    constexpr double hi = static_cast<double>(std::numeric_limits<To>::max());
    double d = static_cast<double>(v);
    if (d <= lo) return std::numeric_limits<To>::lowest();
    if (d >= hi) return std::numeric_limits<To>::max();
    return static_cast<To>(d);
  } else if constexpr (std::is_same_v<To, float> && std::is_same_v<From, double>) {
    // Beyond the float range is undefined behaviour for a plain cast: saturate to inf.
    constexpr double kMax = static_cast<double>(std::numeric_limits<float>::max());
    if (v > kMax || v < -kMax) return v > 0 ? std::numeric_limits<float>::infinity()
                                            : -std::numeric_limits<float>::infinity();
    return static_cast<float>(v);
  } else {
    return static_cast<To>(v);
  }
}

// One property of an element, with its data.
//   scalar: values holds #rows values of `type`
//   list:   values holds all items of all rows back to back; row r owns items
//           [list_begin(r), list_begin(r) + list_size(r)). Either list_offsets
//           holds #rows+1 prefix sums, or it is empty and every row has
//           uniform_size items (what parse_ply produces for binary lists of
//           equal length, e.g. triangle faces: no per-row bookkeeping).
struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;      // value type (of the items, for a list)
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // type of a list's length (lists only)

  std::vector<unsigned char> values;        // packed, native endianness
  std::vector<std::uint64_t> list_offsets;  // lists: #rows+1 prefix sums, or empty
  std::uint64_t uniform_size = 0;           // lists with empty list_offsets: items per row

  std::size_t num_values() const { return values.size() / ply_type_size(type); }
  std::uint64_t list_begin(std::size_t row) const {
    return list_offsets.empty() ? row * uniform_size : list_offsets[row];
  }
  std::uint64_t list_size(std::size_t row) const {
    return list_offsets.empty() ? uniform_size : list_offsets[row + 1] - list_offsets[row];
  }

  // Value i (item i for lists) converted to T with ply_convert.
  template <typename T>
  T value(std::size_t i) const {
    return visit_ply_type(type, [&](auto tag) -> T {
      using S = decltype(tag);
      S s;
      std::memcpy(&s, values.data() + i * sizeof(S), sizeof(S));
      return ply_convert<T>(s);
    });
  }

  // Calls f(i, value) for every value, converted to T with ply_convert: one
  // switch on the type, then a typed loop the compiler can inline.
  template <typename T, typename F>
  void for_each(F&& f) const {
    const std::size_t n = num_values();
    const unsigned char* src = values.data();
    visit_ply_type(type, [&](auto tag) {
      using S = decltype(tag);
      for (std::size_t i = 0; i < n; ++i) {
        S s;
        std::memcpy(&s, src + i * sizeof(S), sizeof(S));
        f(i, ply_convert<T>(s));
      }
    });
  }

  // All values converted to T with ply_convert.
  template <typename T>
  std::vector<T> as() const {
    std::vector<T> out(num_values());
    if constexpr (kIsPlyValueType<T>) {
      if (type == ply_type_of<T>()) {
        if (!out.empty()) std::memcpy(out.data(), values.data(), out.size() * sizeof(T));
        return out;
      }
    }
    for_each<T>([&](std::size_t i, T v) { out[i] = v; });
    return out;
  }

  // A scalar property of n values of type T, value i = get(i), built in place.
  template <typename T, typename G>
  static PlyProperty generate(std::string name, std::size_t n, G&& get) {
    PlyProperty p;
    p.name = std::move(name);
    p.type = ply_type_of<T>();
    p.values.resize(n * sizeof(T));
    for (std::size_t i = 0; i < n; ++i) {
      const T v = get(i);
      std::memcpy(p.values.data() + i * sizeof(T), &v, sizeof(T));
    }
    return p;
  }

  // A scalar property holding `data` (#rows values).
  template <typename T>
  static PlyProperty scalar(std::string name, std::span<const T> data) {
    PlyProperty p;
    p.name = std::move(name);
    p.type = ply_type_of<T>();
    p.values.resize(data.size() * sizeof(T));
    if (!data.empty()) std::memcpy(p.values.data(), data.data(), data.size() * sizeof(T));
    return p;
  }
  // A list property: items back to back, offsets #rows+1 prefix sums.
  template <typename T>
  static PlyProperty list(std::string name, PlyType count_type, std::span<const T> items,
                          std::vector<std::uint64_t> offsets) {
    PlyProperty p = scalar<T>(std::move(name), items);
    p.is_list = true;
    p.count_type = count_type;
    p.list_offsets = std::move(offsets);
    return p;
  }
  // A list property whose rows all have `size` items (items.size() = #rows * size).
  template <typename T>
  static PlyProperty uniform_list(std::string name, PlyType count_type, std::span<const T> items,
                                  std::uint64_t size) {
    PlyProperty p = scalar<T>(std::move(name), items);
    p.is_list = true;
    p.count_type = count_type;
    p.uniform_size = size;
    return p;
  }
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;  // number of rows
  std::vector<PlyProperty> properties;

  // Where the rows are in the source (filled by parse_ply; for error messages).
  std::uint64_t data_offset = 0;  // binary: byte offset of row 0
  std::uint64_t first_line = 0;   // ascii: 1-based line of row 0

  const PlyProperty* find(std::string_view property) const;
  PlyProperty* find(std::string_view property);
  // Bytes of a binary row apart from list items: scalars plus list counts.
  std::size_t fixed_row_size() const;
  bool has_lists() const;
};

struct PlyFile {
  PlyFormat format = PlyFormat::kBinaryLittleEndian;
  std::vector<std::string> comments;  // text after "comment ", in order
  std::vector<std::string> obj_info;  // text after "obj_info ", in order
  std::vector<PlyElement> elements;   // in file order

  const PlyElement* find(std::string_view element) const;
  PlyElement* find(std::string_view element);

  // Location of row `row` of `element` (one of this file's elements) in the
  // source: its byte offset (binary, O(1) from the list offsets) or its line
  // (ascii). Only meaningful for files returned by parse_ply.
  IoError::Location location(const PlyElement& element, std::uint64_t row) const;
};

// Reads the header only: elements and properties are declared, no data is
// read (property values stay empty). Throws IoError on a malformed header.
PlyFile parse_ply_header(std::span<const char> bytes, const std::string& source);

// Reads the whole file. Bytes after the last element are ignored (as rply and
// hapPLY do). Throws IoError naming `source` and the offset/line.
PlyFile parse_ply(std::span<const char> bytes, const std::string& source);

// The bytes of `ply` in ply.format (ply_write.cpp). Floats are written exactly: raw bits in
// binary, shortest round-trip decimal (std::to_chars, at most 9 significant
// digits for float, 17 for double) in ascii. Throws InvalidData when property
// sizes disagree with element counts, a list length does not fit its count
// type, or a name is empty or contains whitespace.
std::string serialize_ply(const PlyFile& ply);

// ---- Helpers shared by the layouts built on PLY (ply_strands, ply_mesh) ----

// The scalar property `name` of `element`; nullptr when absent. Throws
// IoError when the property is a list.
const PlyProperty* find_ply_scalar(const PlyElement& element, std::string_view name,
                                   const std::string& source);

// A color channel as #rows floats in [0, 1]: uchar / 255, ushort / 65535,
// float and double as stored. Throws IoError naming the row for a float
// outside [0, 1] or not finite, and for other (signed or 32-bit) types.
std::vector<float> ply_color_channel(const PlyFile& ply, const PlyElement& element,
                                     const PlyProperty& channel, const std::string& source);

// hairfab records the length unit as a comment "hairfab unit=<mm|cm|m|in>".
// ply_unit returns kUnknown when no such comment is present.
LengthUnit ply_unit(const PlyFile& ply);
// The comment text to add for `unit` (empty for kUnknown).
std::string ply_unit_comment(LengthUnit unit);

// Internals shared by the PLY reader (ply.cpp) and writer (ply_write.cpp).
namespace ply_detail {
// s in quotes, cut to 60 characters, for error messages.
std::string show(std::string_view s);
// Byte-swaps count values of `size` bytes in place (big-endian PLY).
void reverse_each(unsigned char* p, std::size_t count, std::size_t size);
}  // namespace ply_detail

}  // namespace hairfab::io
