// The PLY reader and the PLY helpers of ply.h (the writer is ply_write.cpp).
#include "hairfab/io/ply.h"

#include <algorithm>
#include <charconv>
#include <utility>

#include "hairfab/io/byte_reader.h"

namespace hairfab::io {
namespace {

using ply_detail::reverse_each;
using ply_detail::show;

// Text after the keyword of a comment/obj_info line.
std::string rest_of_line(std::string_view line, std::string_view keyword) {
  std::size_t i = line.find(keyword);
  i = (i == std::string_view::npos) ? line.size() : i + keyword.size();
  if (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  return std::string(line.substr(std::min(i, line.size())));
}

struct Header {
  PlyFile ply;
  std::size_t data_offset = 0;
};

// Parses the header with `lines` (left positioned on the first data line).
Header parse_header(LineReader& lines, std::span<const char> bytes) {
  Header h;
  PlyFile& ply = h.ply;
  std::string_view line;
  if (!lines.next(line) || line != "ply")
    throw IoError(lines.source(), "not a PLY file: the first line must be 'ply'", {.byte_offset = std::nullopt, .line = 1});
  bool have_format = false;
  for (;;) {
    if (!lines.next(line)) lines.fail("header has no 'end_header' line");
    std::vector<std::string_view> tok = split_tokens(line);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "end_header") {
      if (!have_format) lines.fail("header has no 'format' line");
      break;
    } else if (kw == "format") {
      if (have_format) lines.fail("second 'format' line");
      if (tok.size() != 3) lines.fail("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (tok[1] == "ascii") ply.format = PlyFormat::kAscii;
      else if (tok[1] == "binary_little_endian") ply.format = PlyFormat::kBinaryLittleEndian;
      else if (tok[1] == "binary_big_endian") ply.format = PlyFormat::kBinaryBigEndian;
      else lines.fail("unknown PLY format " + show(tok[1]));
      if (tok[2] != "1.0" && tok[2] != "1") lines.fail("unsupported PLY version " + show(tok[2]));
      have_format = true;
    } else if (kw == "comment") {
      ply.comments.push_back(rest_of_line(line, "comment"));
    } else if (kw == "obj_info") {
      ply.obj_info.push_back(rest_of_line(line, "obj_info"));
    } else if (kw == "element") {
      if (!have_format) lines.fail("'element' before the 'format' line");
      if (tok.size() != 3) lines.fail("expected 'element <name> <count>'");
      std::uint64_t count = 0;
      auto [ptr, ec] = std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), count);
      if (ec != std::errc() || ptr != tok[2].data() + tok[2].size())
        lines.fail("element " + show(tok[1]) + ": expected a non-negative row count, got " +
                   show(tok[2]));
      PlyElement e;
      e.name = std::string(tok[1]);
      e.count = count;
      ply.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (ply.elements.empty()) lines.fail("'property' before any 'element'");
      PlyProperty p;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5) lines.fail("expected 'property list <count type> <item type> <name>'");
        auto ct = parse_ply_type(tok[2]);
        auto vt = parse_ply_type(tok[3]);
        if (!ct) lines.fail("unknown list count type " + show(tok[2]));
        if (!vt) lines.fail("unknown list item type " + show(tok[3]));
        if (!ply_type_is_integer(*ct)) lines.fail("list count type " + show(tok[2]) + " is not an integer type");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *vt;
        p.name = std::string(tok[4]);
        p.list_offsets.clear();
      } else {
        if (tok.size() != 3) lines.fail("expected 'property <type> <name>'");
        auto t = parse_ply_type(tok[1]);
        if (!t) lines.fail("unknown property type " + show(tok[1]));
        p.type = *t;
        p.name = std::string(tok[2]);
      }
      ply.elements.back().properties.push_back(std::move(p));
    } else {
      lines.fail("unknown header keyword " + show(kw));
    }
  }
  h.data_offset = std::min(lines.offset(), bytes.size());
  return h;
}

// Strided copy of `count` fields of S bytes between arrays of different strides.
template <std::size_t S>
void copy_strided(unsigned char* dst, std::size_t dst_stride, const char* src,
                  std::size_t src_stride, std::size_t count) {
  for (std::size_t r = 0; r < count; ++r) std::memcpy(dst + r * dst_stride, src + r * src_stride, S);
}

void copy_field(unsigned char* dst, std::size_t dst_stride, const char* src, std::size_t src_stride,
                std::size_t count, std::size_t size) {
  switch (size) {
    case 1: copy_strided<1>(dst, dst_stride, src, src_stride, count); break;
    case 2: copy_strided<2>(dst, dst_stride, src, src_stride, count); break;
    case 4: copy_strided<4>(dst, dst_stride, src, src_stride, count); break;
    default: copy_strided<8>(dst, dst_stride, src, src_stride, count); break;
  }
}

// A list length of `type` stored at `raw` (file byte order); -1 when negative.
std::int64_t decode_count(const char* raw, PlyType type, bool swap) {
  unsigned char b[8] = {};
  const std::size_t n = ply_type_size(type);
  std::memcpy(b, raw, n);
  if (swap) std::reverse(b, b + n);
  switch (type) {
    case PlyType::kInt8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::kUint8: return b[0];
    case PlyType::kInt16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::kUint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::kInt32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::kUint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    default: return -1;  // the header parser only admits integer count types
  }
}

// Rows with lists. Pass 1 walks the rows through the ByteReader (every
// length checked against the bytes left) and learns each list's total and
// whether all its rows have the same length; then storage is allocated
// exactly once. When every list is uniform (triangle faces), the rows have
// a fixed layout and are de-interleaved with strided copies; otherwise
// pass 2 walks the validated block row by row.
void read_list_element(PlyElement& e, ByteReader& in, bool swap, const std::string& what) {
  const std::size_t count = static_cast<std::size_t>(e.count);
  struct ListInfo {
    std::uint64_t total = 0, first = 0;
    bool uniform = true;
  };
  std::vector<ListInfo> info(e.properties.size());
  const std::size_t start = in.offset();
  for (std::size_t r = 0; r < count; ++r) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const PlyProperty& p = e.properties[i];
      if (!p.is_list) {
        in.skip(ply_type_size(p.type), what);
        continue;
      }
      const std::size_t at = in.offset();
      const std::int64_t n = decode_count(in.read_bytes(ply_type_size(p.count_type), what).data(), p.count_type, swap);
      const std::size_t size = ply_type_size(p.type);
      if (n < 0)
        throw IoError(in.source(), what + " row " + std::to_string(r) + ": list '" + p.name + "' has a negative length",
                      {.byte_offset = at, .line = std::nullopt});
      const auto un = static_cast<std::uint64_t>(n);
      if (un > in.remaining() / size)
        throw IoError(in.source(),
                      what + " row " + std::to_string(r) + ": list '" + p.name + "' of " + std::to_string(un) +
                          " items needs " + std::to_string(un * size) + " bytes but only " +
                          std::to_string(in.remaining()) + " remain",
                      {.byte_offset = at, .line = std::nullopt});
      in.skip(un * size, what);
      ListInfo& li = info[i];
      if (r == 0) li.first = un;
      li.uniform = li.uniform && un == li.first;
      li.total += un;
    }
  }
  const std::size_t bytes = in.offset() - start;
  in.seek(start, what);
  const char* block = in.read_bytes(bytes, what).data();

  bool uniform = true;
  for (std::size_t i = 0; i < e.properties.size(); ++i)
    if (e.properties[i].is_list) uniform = uniform && info[i].uniform;
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    PlyProperty& p = e.properties[i];
    p.values.resize((p.is_list ? info[i].total : count) * ply_type_size(p.type));
    p.list_offsets.clear();
    p.uniform_size = 0;
    if (p.is_list && uniform) p.uniform_size = info[i].first;
    if (p.is_list && !uniform) {
      p.list_offsets.resize(count + 1);
      p.list_offsets[0] = 0;
    }
  }
  if (uniform && count > 0) {
    const std::size_t row = bytes / count;
    std::size_t field = 0;
    for (PlyProperty& p : e.properties) {
      const std::size_t size = ply_type_size(p.type);
      if (!p.is_list) {
        copy_field(p.values.data(), size, block + field, row, count, size);
        field += size;
        continue;
      }
      field += ply_type_size(p.count_type);
      const std::size_t n = static_cast<std::size_t>(p.uniform_size);
      for (std::size_t k = 0; k < n; ++k)
        copy_field(p.values.data() + k * size, n * size, block + field + k * size, row, count, size);
      field += n * size;
    }
  } else if (count > 0) {
    std::size_t pos = 0;
    std::vector<std::uint64_t> filled(e.properties.size(), 0);
    for (std::size_t r = 0; r < count; ++r) {
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        PlyProperty& p = e.properties[i];
        const std::size_t size = ply_type_size(p.type);
        if (!p.is_list) {
          std::memcpy(p.values.data() + r * size, block + pos, size);
          pos += size;
          continue;
        }
        const auto n = static_cast<std::uint64_t>(decode_count(block + pos, p.count_type, swap));
        pos += ply_type_size(p.count_type);
        std::memcpy(p.values.data() + filled[i] * size, block + pos, n * size);
        pos += n * size;
        filled[i] += n;
        p.list_offsets[r + 1] = filled[i];
      }
    }
  }
  if (swap)
    for (PlyProperty& p : e.properties) reverse_each(p.values.data(), p.num_values(), ply_type_size(p.type));
}

void read_binary(PlyFile& ply, std::span<const char> bytes, std::size_t data_offset,
                 const std::string& source) {
  const bool swap = ply.format == PlyFormat::kBinaryBigEndian;
  ByteReader in(bytes, source);
  in.seek(data_offset, "PLY data");

  // Every row needs at least its fixed part: check all counts before allocating.
  std::size_t budget = in.remaining();
  for (const PlyElement& e : ply.elements) {
    std::size_t row = e.fixed_row_size();
    if (row && e.count > budget / row)
      in.fail("element '" + e.name + "' declares " + std::to_string(e.count) +
              " rows of at least " + std::to_string(row) + " bytes, but only " +
              std::to_string(in.remaining()) + " bytes of data follow the header");
    budget -= row * static_cast<std::size_t>(e.count);
  }

  for (PlyElement& e : ply.elements) {
    e.data_offset = in.offset();
    const std::size_t count = static_cast<std::size_t>(e.count);
    const std::size_t row = e.fixed_row_size();
    if (e.properties.empty()) continue;  // rows of zero bytes
    const std::string what = "element '" + e.name + "'";
    if (!e.has_lists()) {
      in.require_elements(count, row, what);
      const char* block = in.read_bytes(count * row, what).data();
      std::size_t field = 0;
      for (PlyProperty& p : e.properties) {
        const std::size_t size = ply_type_size(p.type);
        p.values.resize(count * size);
        copy_field(p.values.data(), size, block + field, row, count, size);
        if (swap) reverse_each(p.values.data(), count, size);
        field += size;
      }
      continue;
    }
    read_list_element(e, in, swap, what);
  }
}


template <typename T>
void store(std::vector<unsigned char>& out, std::size_t index, T v) {
  std::memcpy(out.data() + index * sizeof(T), &v, sizeof(T));
}

// Parses one ascii value of `type` and stores it as value `index` of `out`
// (which must be large enough). Returns false when the token is malformed.
bool parse_ascii_value(PlyType type, std::string_view tok, std::vector<unsigned char>& out,
                       std::size_t index) {
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  return visit_ply_type(type, [&](auto tag) -> bool {
    using T = decltype(tag);
    if constexpr (std::is_integral_v<T>) {
      using Wide = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
      Wide w = 0;
      auto [ptr, ec] = std::from_chars(b, e, w);
      if (ec != std::errc() || ptr != e) return false;
      if (w < static_cast<Wide>(std::numeric_limits<T>::min()) ||
          w > static_cast<Wide>(std::numeric_limits<T>::max()))
        return false;
      store(out, index, static_cast<T>(w));
      return true;
    } else {
      T v = 0;
      auto [ptr, ec] = std::from_chars(b, e, v);
      if (ec == std::errc::result_out_of_range && ptr == e) {
        // Below the smallest subnormal or beyond the largest float: take the
        // nearest representable value (0 or inf), as strtof would.
        double d = 0;
        auto [p2, ec2] = std::from_chars(b, e, d);
        if (ec2 != std::errc() || p2 != e) return false;
        v = ply_convert<T>(d);
      } else if (ec != std::errc() || ptr != e) {
        return false;
      }
      store(out, index, v);
      return true;
    }
  });
}

void read_ascii(PlyFile& ply, LineReader& lines, std::span<const char> bytes,
                std::size_t data_offset) {
  // Each row is one line of at least one token (of >= 1 character plus a
  // separator) per property: check every count before allocating.
  std::string_view rest(bytes.data() + data_offset, bytes.size() - data_offset);
  std::uint64_t lines_left = static_cast<std::uint64_t>(std::count(rest.begin(), rest.end(), '\n'));
  if (!rest.empty() && rest.back() != '\n') ++lines_left;
  std::uint64_t rows = 0;
  std::size_t budget = rest.size() + 1;  // the last line may lack its newline
  for (const PlyElement& e : ply.elements) {
    std::size_t row = std::max<std::size_t>(1, 2 * e.properties.size());
    if (e.count > lines_left - std::min(rows, lines_left) || e.count > budget / row)
      throw IoError(lines.source(),
                    "element '" + e.name + "' declares " + std::to_string(e.count) +
                        " rows but only " + std::to_string(lines_left) + " lines (" +
                        std::to_string(rest.size()) + " bytes) follow the header",
                    {.byte_offset = std::nullopt, .line = lines.line_number()});
    rows += e.count;
    budget -= row * static_cast<std::size_t>(e.count);
  }

  for (PlyElement& e : ply.elements) {
    e.first_line = lines.line_number() + 1;
    const std::size_t count = static_cast<std::size_t>(e.count);
    for (PlyProperty& p : e.properties) {
      if (p.is_list) {
        p.list_offsets.assign(1, 0);
        p.list_offsets.reserve(count + 1);
      } else {
        p.values.resize(count * ply_type_size(p.type));
      }
    }
    std::string_view line, tok;
    for (std::size_t r = 0; r < count; ++r) {
      if (!lines.next(line))
        lines.fail("element '" + e.name + "': expected " + std::to_string(count) +
                   " rows, the file ends after " + std::to_string(r));
      Tokens t{line};
      for (PlyProperty& p : e.properties) {
        auto bad = [&](const std::string& expected) {
          lines.fail("element '" + e.name + "' row " + std::to_string(r) + ": expected " +
                     expected + " for property '" + p.name + "', got " +
                     (tok.empty() ? std::string("end of line") : show(tok)));
        };
        tok = {};
        if (!p.is_list) {
          if (!t.next(tok) || !parse_ascii_value(p.type, tok, p.values, r))
            bad(std::string("a ") + std::string(ply_type_name(p.type)));
          continue;
        }
        unsigned long long n = 0;
        if (!t.next(tok)) bad("a list length");
        auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), n);
        if (ec != std::errc() || ptr != tok.data() + tok.size() || n > ply_type_max(p.count_type))
          bad("a list length of type " + std::string(ply_type_name(p.count_type)));
        // n items need at least 2n - 1 more characters on this line.
        if (n > (line.size() - t.pos + 1) / 2)
          lines.fail("element '" + e.name + "' row " + std::to_string(r) + ": list '" + p.name +
                     "' of " + std::to_string(n) + " items does not fit on the line");
        const std::size_t first = p.num_values();
        p.values.resize((first + n) * ply_type_size(p.type));
        for (std::size_t k = 0; k < n; ++k) {
          tok = {};
          if (!t.next(tok) || !parse_ascii_value(p.type, tok, p.values, first + k))
            bad(std::string("list item ") + std::to_string(k) + " (a " +
                std::string(ply_type_name(p.type)) + ")");
        }
        p.list_offsets.push_back(p.list_offsets.back() + n);
      }
      if (t.next(tok))
        lines.fail("element '" + e.name + "' row " + std::to_string(r) +
                   ": unexpected extra value " + show(tok) + " (the header declares " +
                   std::to_string(e.properties.size()) + " properties)");
    }
    // Lists of equal length (triangle faces) need no per-row offsets.
    for (PlyProperty& p : e.properties) {
      if (!p.is_list) continue;
      const std::uint64_t n = count ? p.list_offsets[1] : 0;
      bool uniform = true;
      for (std::size_t r = 0; r < count && uniform; ++r) uniform = p.list_offsets[r + 1] - p.list_offsets[r] == n;
      if (uniform) {
        p.list_offsets.clear();
        p.list_offsets.shrink_to_fit();
        p.uniform_size = n;
      }
    }
  }
}

// Shortest decimal that reads back to the same value.
}  // namespace

std::size_t ply_type_size(PlyType type) {
  return visit_ply_type(type, [](auto tag) { return sizeof(tag); });
}

std::string_view ply_type_name(PlyType type) {
  switch (type) {
    case PlyType::kInt8: return "char";
    case PlyType::kUint8: return "uchar";
    case PlyType::kInt16: return "short";
    case PlyType::kUint16: return "ushort";
    case PlyType::kInt32: return "int";
    case PlyType::kUint32: return "uint";
    case PlyType::kFloat32: return "float";
    case PlyType::kFloat64: return "double";
  }
  return "double";
}

std::optional<PlyType> parse_ply_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::kInt8;
  if (name == "uchar" || name == "uint8") return PlyType::kUint8;
  if (name == "short" || name == "int16") return PlyType::kInt16;
  if (name == "ushort" || name == "uint16") return PlyType::kUint16;
  if (name == "int" || name == "int32") return PlyType::kInt32;
  if (name == "uint" || name == "uint32") return PlyType::kUint32;
  if (name == "float" || name == "float32") return PlyType::kFloat32;
  if (name == "double" || name == "float64") return PlyType::kFloat64;
  return std::nullopt;
}

std::uint64_t ply_type_max(PlyType type) {
  return visit_ply_type(type, [](auto tag) -> std::uint64_t {
    using T = decltype(tag);
    if constexpr (std::is_integral_v<T>) return static_cast<std::uint64_t>(std::numeric_limits<T>::max());
    else return 0;
  });
}

bool ply_type_is_integer(PlyType type) {
  return type != PlyType::kFloat32 && type != PlyType::kFloat64;
}

std::string_view ply_format_name(PlyFormat format) {
  switch (format) {
    case PlyFormat::kAscii: return "ascii";
    case PlyFormat::kBinaryLittleEndian: return "binary_little_endian";
    case PlyFormat::kBinaryBigEndian: return "binary_big_endian";
  }
  return "binary_little_endian";
}

const PlyProperty* PlyElement::find(std::string_view property) const {
  for (const PlyProperty& p : properties)
    if (p.name == property) return &p;
  return nullptr;
}
PlyProperty* PlyElement::find(std::string_view property) {
  return const_cast<PlyProperty*>(std::as_const(*this).find(property));
}

std::size_t PlyElement::fixed_row_size() const {
  std::size_t n = 0;
  for (const PlyProperty& p : properties) n += ply_type_size(p.is_list ? p.count_type : p.type);
  return n;
}

bool PlyElement::has_lists() const {
  return std::any_of(properties.begin(), properties.end(), [](const PlyProperty& p) { return p.is_list; });
}

const PlyElement* PlyFile::find(std::string_view element) const {
  for (const PlyElement& e : elements)
    if (e.name == element) return &e;
  return nullptr;
}
PlyElement* PlyFile::find(std::string_view element) {
  return const_cast<PlyElement*>(std::as_const(*this).find(element));
}

IoError::Location PlyFile::location(const PlyElement& e, std::uint64_t row) const {
  if (format == PlyFormat::kAscii) return {.byte_offset = std::nullopt, .line = e.first_line + row};
  std::uint64_t offset = e.data_offset + row * e.fixed_row_size();
  for (const PlyProperty& p : e.properties)
    if (p.is_list && (p.list_offsets.empty() || row < p.list_offsets.size()))
      offset += p.list_begin(row) * ply_type_size(p.type);
  return {.byte_offset = offset, .line = std::nullopt};
}

PlyFile parse_ply_header(std::span<const char> bytes, const std::string& source) {
  LineReader lines(bytes, source);
  return parse_header(lines, bytes).ply;
}

PlyFile parse_ply(std::span<const char> bytes, const std::string& source) {
  LineReader lines(bytes, source);
  Header h = parse_header(lines, bytes);
  if (h.ply.format == PlyFormat::kAscii) read_ascii(h.ply, lines, bytes, h.data_offset);
  else read_binary(h.ply, bytes, h.data_offset, source);
  return std::move(h.ply);
}

const PlyProperty* find_ply_scalar(const PlyElement& element, std::string_view name,
                                   const std::string& source) {
  const PlyProperty* p = element.find(name);
  if (p && p->is_list)
    throw IoError(source, "property '" + std::string(name) + "' of element '" + element.name +
                              "' is a list, expected a scalar");
  return p;
}

std::vector<float> ply_color_channel(const PlyFile& ply, const PlyElement& element,
                                     const PlyProperty& channel, const std::string& source) {
  std::vector<float> out;
  switch (channel.type) {
    case PlyType::kUint8: {
      out = channel.as<float>();
      for (float& c : out) c /= 255.f;
      return out;
    }
    case PlyType::kUint16: {
      out = channel.as<float>();
      for (float& c : out) c /= 65535.f;
      return out;
    }
    case PlyType::kFloat32:
    case PlyType::kFloat64: {
      out = channel.as<float>();
      for (std::size_t i = 0; i < out.size(); ++i)
        if (!(out[i] >= 0.f && out[i] <= 1.f))
          throw IoError(source,
                        "element '" + element.name + "' row " + std::to_string(i) + ": color '" +
                            channel.name + "' is " + std::to_string(out[i]) +
                            ", expected a value in [0, 1] for a floating-point color",
                        ply.location(element, i));
      return out;
    }
    default:
      throw IoError(source, "color property '" + channel.name + "' of element '" + element.name +
                                "' has type " + std::string(ply_type_name(channel.type)) +
                                ", expected uchar, ushort, float or double");
  }
}

LengthUnit ply_unit(const PlyFile& ply) {
  constexpr std::string_view kKey = "hairfab unit=";
  for (const std::string& c : ply.comments)
    if (c.rfind(kKey, 0) == 0)
      if (auto u = parse_unit(std::string_view(c).substr(kKey.size()))) return *u;
  return LengthUnit::kUnknown;
}

std::string ply_unit_comment(LengthUnit unit) {
  if (unit == LengthUnit::kUnknown) return {};
  return "hairfab unit=" + std::string(unit_name(unit));
}

namespace ply_detail {

// Built piecewise: GCC 12 warns spuriously (-Wrestrict) about chains of
// string operator+.
std::string show(std::string_view s) {
  std::string out = "'";
  out.append(s.substr(0, 60));
  out += s.size() > 60 ? "...'" : "'";
  return out;
}

void reverse_each(unsigned char* p, std::size_t count, std::size_t size) {
  if (size == 1) return;
  for (std::size_t i = 0; i < count; ++i) std::reverse(p + i * size, p + (i + 1) * size);
}

}  // namespace ply_detail

}  // namespace hairfab::io
