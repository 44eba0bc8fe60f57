#include "hairfab/io/npy.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/point_list.h"

namespace hairfab::io {
namespace {

constexpr std::string_view kMagic = "\x93NUMPY";
constexpr std::size_t kAlign = 64;             // numpy's ARRAY_ALIGN
constexpr std::size_t kGrowthAxisDigits = 21;  // numpy's GROWTH_AXIS_MAX_DIGITS


struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::uint64_t> shape;
};

// Parser of the header's Python dict literal. Only what numpy writes is
// accepted: string keys, string / True / False / tuple-of-int values.
class HeaderParser {
 public:
  HeaderParser(const ByteReader& r, std::string_view text, std::size_t base)
      : r_(r), text_(text), base_(base) {}

  NpyHeader parse() {
    NpyHeader h;
    bool seen_descr = false, seen_order = false, seen_shape = false;
    skip_ws();
    expect('{', "'{' opening the header dict");
    while (true) {
      skip_ws();
      if (peek() == '}') break;
      const std::size_t key_at = pos_;
      const std::string key = parse_string("a dict key");
      skip_ws();
      expect(':', "':' after a dict key");
      skip_ws();
      auto once = [&](bool& seen) {
        if (seen) fail(key_at, "duplicate key '" + key + "'");
        seen = true;
      };
      if (key == "descr") {
        once(seen_descr);
        h.descr = parse_string("the 'descr' string");
      } else if (key == "fortran_order") {
        once(seen_order);
        h.fortran_order = parse_bool();
      } else if (key == "shape") {
        once(seen_shape);
        h.shape = parse_shape();
      } else {
        fail(key_at, "unexpected key '" + key + "' (expected descr, fortran_order, shape)");
      }
      skip_ws();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != '}') fail(pos_, "expected ',' or '}' in the header dict");
    }
    ++pos_;  // '}'
    // numpy pads with spaces and ends the header with '\n'.
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n')) ++pos_;
    if (pos_ != text_.size()) fail(pos_, "unexpected characters after the header dict");
    if (!seen_descr) fail(0, "the header dict has no 'descr'");
    if (!seen_order) fail(0, "the header dict has no 'fortran_order'");
    if (!seen_shape) fail(0, "the header dict has no 'shape'");
    return h;
  }

 private:
  [[noreturn]] void fail(std::size_t pos, const std::string& reason) const {
    r_.fail_at(base_ + pos, "npy header: " + reason);
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void skip_ws() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  void expect(char c, const char* what) {
    if (peek() != c) fail(pos_, std::string("expected ") + what);
    ++pos_;
  }
  std::string parse_string(const char* what) {
    const char q = peek();
    if (q != '\'' && q != '"') fail(pos_, std::string("expected ") + what + " in quotes");
    const std::size_t start = ++pos_;
    while (pos_ < text_.size() && text_[pos_] != q) {
      if (text_[pos_] == '\\') fail(pos_, "escapes in strings are not supported");
      ++pos_;
    }
    if (pos_ >= text_.size()) fail(start, std::string("unterminated ") + what);
    return std::string(text_.substr(start, pos_++ - start));
  }
  bool parse_bool() {
    if (text_.substr(pos_, 4) == "True") return pos_ += 4, true;
    if (text_.substr(pos_, 5) == "False") return pos_ += 5, false;
    fail(pos_, "expected True or False for 'fortran_order'");
  }
  std::vector<std::uint64_t> parse_shape() {
    std::vector<std::uint64_t> shape;
    expect('(', "a tuple for 'shape'");
    while (true) {
      skip_ws();
      if (peek() == ')') break;
      if (shape.size() >= 32) fail(pos_, "more than 32 dimensions");
      std::uint64_t v = 0;
      const char* b = text_.data() + pos_;
      const char* e = text_.data() + text_.size();
      auto [ptr, ec] = std::from_chars(b, e, v);
      if (ec == std::errc::result_out_of_range) fail(pos_, "a 'shape' entry is too large");
      if (ec != std::errc() || ptr == b) fail(pos_, "expected a non-negative integer in 'shape'");
      pos_ += static_cast<std::size_t>(ptr - b);
      if (peek() == 'L') ++pos_;  // Python 2 long literal
      shape.push_back(v);
      skip_ws();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != ')') fail(pos_, "expected ',' or ')' in 'shape'");
    }
    ++pos_;
    return shape;
  }

  const ByteReader& r_;
  std::string_view text_;
  std::size_t base_;
  std::size_t pos_ = 0;
};

std::string shape_string(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

Strands parse_npy_strands(std::span<const char> bytes, const std::string& source,
                          std::size_t points_per_strand) {
  ByteReader r(bytes, source);
  if (bytes.empty()) r.fail_at(0, "empty file (expected the .npy magic \\x93NUMPY)");
  const auto magic = r.read_bytes(std::min(kMagic.size(), bytes.size()), "magic");
  if (std::string_view(magic.data(), magic.size()) != kMagic)
    r.fail_at(0, "not a .npy file: expected the magic \\x93NUMPY");
  const std::size_t version_at = r.offset();
  const auto major = r.read<std::uint8_t>("format major version");
  const auto minor = r.read<std::uint8_t>("format minor version");
  if (major < 1 || major > 3 || minor != 0)
    r.fail_at(version_at,
            "unsupported .npy format version " + std::to_string(major) + "." +
                std::to_string(minor) + " (expected 1.0, 2.0 or 3.0)");
  const std::uint64_t header_len =
      major == 1 ? r.read<std::uint16_t>("header length") : r.read<std::uint32_t>("header length");
  const std::size_t header_at = r.offset();
  const auto header_bytes = r.read_bytes(header_len, "header dict");
  const NpyHeader h =
      HeaderParser(r, std::string_view(header_bytes.data(), header_bytes.size()), header_at)
          .parse();

  std::size_t elem = 0;
  if (h.descr == "<f4")
    elem = 4;
  else if (h.descr == "<f8")
    elem = 8;
  else
    r.fail_at(header_at, "unsupported dtype '" + h.descr + "' (expected '<f4' or '<f8')");
  if (h.fortran_order)
    r.fail_at(header_at, "fortran_order True is not supported (expected a C-order array)");
  const bool point_list = h.shape.size() == 2 && h.shape[1] == 3;
  if (point_list && points_per_strand == 0)
    r.fail_at(header_at, "shape " + shape_string(h.shape) +
                             " is not (#strands, #points, 3); an (N, 3) point list needs a "
                             "points-per-strand count");
  if (!point_list && (h.shape.size() != 3 || h.shape[2] != 3))
    r.fail_at(header_at, "shape " + shape_string(h.shape) + " is not (#strands, #points, 3)");
  if (point_list && h.shape[0] > std::numeric_limits<std::uint32_t>::max())
    r.fail_at(header_at, "more than 2^32-1 points in total");
  if (point_list) point_list_offsets(h.shape[0], points_per_strand, source);  // throws unless divisible
  // An (N, 3) point list is (N / points_per_strand, points_per_strand, 3) in C order.
  const std::uint64_t S = point_list ? h.shape[0] / points_per_strand : h.shape[0];
  const std::uint64_t P = point_list ? points_per_strand : h.shape[1];
  if (S > 0 && P == 0)
    r.fail_at(header_at, "shape " + shape_string(h.shape) + " has strands without points");

  std::uint64_t num_points = 0, count = 0;
  if (__builtin_mul_overflow(S, P, &num_points) || __builtin_mul_overflow(num_points, 3, &count))
    r.fail_at(header_at, "shape " + shape_string(h.shape) + " overflows");
  const std::size_t data_at = r.offset();
  r.require_elements(count, elem, "array data of shape " + shape_string(h.shape));
  if (num_points > std::numeric_limits<std::uint32_t>::max())
    r.fail_at(header_at, "more than 2^32-1 points in total");
  if (r.remaining() != count * elem)
    r.fail_at(data_at + count * elem,
            std::to_string(r.remaining() - count * elem) + " trailing bytes after the array");

  Strands strands;
  strands.reserve(S, num_points);
  const char* data = r.read_bytes(count * elem, "array data").data();
  for (std::uint64_t s = 0; s < S; ++s) {
    for (std::uint64_t k = 0; k < P; ++k) {
      const std::uint64_t i = (s * P + k) * 3;
      float xyz[3];
      if (elem == 4) {
        std::memcpy(xyz, data + i * 4, 12);
      } else {
        double d[3];
        std::memcpy(d, data + i * 8, 24);
        for (int c = 0; c < 3; ++c) xyz[c] = static_cast<float>(d[c]);
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        r.fail_at(data_at + i * elem,
                "strand " + std::to_string(s) + " point " + std::to_string(k) +
                    (elem == 8 ? " is not finite as float32" : " is not finite"));
      strands.points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    strands.offsets.push_back(static_cast<std::uint32_t>(strands.points.size()));
  }
  return strands;
}

std::string serialize_npy_strands(const Strands& strands) {
  strands.validate({.allow_empty_strands = true, .allow_single_point = true});
  const std::size_t S = strands.num_strands();
  const std::size_t P = S ? strands.strand_size(0) : 0;
  for (std::size_t s = 1; s < S; ++s)
    if (strands.strand_size(s) != P)
      throw InvalidData(".npy needs the same point count in every strand: strand " +
                        std::to_string(s) + " has " + std::to_string(strands.strand_size(s)) +
                        " points, strand 0 has " + std::to_string(P));
  if (S > 0 && P == 0) throw InvalidData(".npy: the strands have no points");

  // The header numpy >= 1.23 writes: sorted keys, spare spaces so the first
  // axis can grow in place, then space padding to 64 bytes and '\n'.
  const std::string s_text = std::to_string(S);
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + s_text + ", " +
                       std::to_string(P) + ", 3), }";
  header.append(kGrowthAxisDigits > s_text.size() ? kGrowthAxisDigits - s_text.size() : 0, ' ');
  const std::size_t prefix = kMagic.size() + 2 + 2;  // magic, version, uint16 length
  const std::size_t pad = kAlign - (prefix + header.size() + 1) % kAlign;
  header.append(pad, ' ');
  header.push_back('\n');

  std::string out;
  out.reserve(prefix + header.size() + 12 * strands.num_points());
  out.append(kMagic);
  out.push_back('\x01');
  out.push_back('\x00');
  append_pod(out, static_cast<std::uint16_t>(header.size()));
  out.append(header);
  for (const Vec3f& p : strands.points) {
    const float xyz[3] = {p.x(), p.y(), p.z()};
    append_pod_array(out, xyz, 3);
  }
  return out;
}

}  // namespace hairfab::io
