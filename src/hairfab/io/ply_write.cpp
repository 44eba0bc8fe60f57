// serialize_ply, the PLY writer (declared in ply.h; the reader is ply.cpp).
#include <algorithm>
#include <charconv>

#include "hairfab/io/ply.h"

namespace hairfab::io {
namespace {

using ply_detail::reverse_each;
using ply_detail::show;

template <typename T>
void append_number(std::string& out, T v) {
  char buf[64];
  std::to_chars_result r;
  if constexpr (sizeof(T) == 1 && std::is_integral_v<T>) r = std::to_chars(buf, buf + sizeof buf, int(v));
  else r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

bool is_token(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\0') return false;
  return true;
}

void check_writable(const PlyFile& ply) {
  for (const std::string& c : ply.comments)
    if (c.find_first_of("\r\n") != std::string::npos)
      throw InvalidData("PLY: a comment contains a line break");
  for (const std::string& c : ply.obj_info)
    if (c.find_first_of("\r\n") != std::string::npos)
      throw InvalidData("PLY: an obj_info line contains a line break");
  for (const PlyElement& e : ply.elements) {
    if (!is_token(e.name)) throw InvalidData("PLY: element name " + show(e.name) + " is not a single word");
    for (const PlyProperty& p : e.properties) {
      const std::string where = "PLY element '" + e.name + "' property " + show(p.name);
      if (!is_token(p.name)) throw InvalidData(where + ": the name is not a single word");
      if (p.values.size() % ply_type_size(p.type))
        throw InvalidData(where + ": value bytes are not a multiple of the type size");
      if (!p.is_list) {
        if (p.num_values() != e.count)
          throw InvalidData(where + " has " + std::to_string(p.num_values()) + " values for " +
                            std::to_string(e.count) + " rows");
        continue;
      }
      if (!ply_type_is_integer(p.count_type)) throw InvalidData(where + ": list count type is not an integer");
      const std::uint64_t cap = ply_type_max(p.count_type);
      if (p.list_offsets.empty()) {
        if (p.uniform_size > cap)
          throw InvalidData(where + ": lists of " + std::to_string(p.uniform_size) + " items do not fit the count type " +
                            std::string(ply_type_name(p.count_type)));
        if (p.uniform_size != 0 && e.count > p.num_values() / p.uniform_size)
          throw InvalidData(where + ": fewer items than rows x uniform_size");
        if (p.num_values() != e.count * p.uniform_size)
          throw InvalidData(where + " has " + std::to_string(p.num_values()) + " items, expected " +
                            std::to_string(e.count) + " rows x " + std::to_string(p.uniform_size));
        continue;
      }
      if (p.list_offsets.size() != e.count + 1 || p.list_offsets.front() != 0 ||
          p.list_offsets.back() != p.num_values())
        throw InvalidData(where + ": list offsets do not match the rows and items");
      for (std::size_t r = 0; r < e.count; ++r) {
        if (p.list_offsets[r + 1] < p.list_offsets[r])
          throw InvalidData(where + ": list offsets decrease at row " + std::to_string(r));
        if (p.list_offsets[r + 1] - p.list_offsets[r] > cap)
          throw InvalidData(where + ": row " + std::to_string(r) + " has a list of " +
                            std::to_string(p.list_offsets[r + 1] - p.list_offsets[r]) +
                            " items, more than its count type " +
                            std::string(ply_type_name(p.count_type)) + " can hold");
      }
    }
  }
}

void append_count(std::string& out, PlyType type, std::uint64_t n, bool swap) {
  visit_ply_type(type, [&](auto tag) {
    using T = decltype(tag);
    T v = static_cast<T>(n);
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    if (swap) std::reverse(raw, raw + sizeof(T));
    out.append(raw, sizeof(T));
  });
}

template <std::size_t S>
void scatter(char* dst, const unsigned char* src, std::size_t count, std::size_t row) {
  for (std::size_t r = 0; r < count; ++r) std::memcpy(dst + r * row, src + r * S, S);
}

void write_binary(const PlyFile& ply, std::string& out) {
  const bool swap = ply.format == PlyFormat::kBinaryBigEndian;
  std::size_t total = out.size();
  for (const PlyElement& e : ply.elements) {
    total += e.fixed_row_size() * static_cast<std::size_t>(e.count);
    for (const PlyProperty& p : e.properties)
      if (p.is_list) total += p.values.size();
  }
  out.reserve(total);
  for (const PlyElement& e : ply.elements) {
    const std::size_t count = static_cast<std::size_t>(e.count);
    if (e.properties.empty()) continue;
    if (!e.has_lists()) {
      const std::size_t row = e.fixed_row_size();
      const std::size_t base = out.size();
      out.resize(base + row * count);
      std::size_t field = 0;
      for (const PlyProperty& p : e.properties) {
        const std::size_t size = ply_type_size(p.type);
        char* dst = out.data() + base + field;
        const unsigned char* src = p.values.data();
        switch (size) {
          case 1: scatter<1>(dst, src, count, row); break;
          case 2: scatter<2>(dst, src, count, row); break;
          case 4: scatter<4>(dst, src, count, row); break;
          default: scatter<8>(dst, src, count, row); break;
        }
        if (swap)
          for (std::size_t r = 0; r < count; ++r) std::reverse(dst + r * row, dst + r * row + size);
        field += size;
      }
      continue;
    }
    for (std::size_t r = 0; r < count; ++r) {
      for (const PlyProperty& p : e.properties) {
        const std::size_t size = ply_type_size(p.type);
        std::size_t first = r, n = 1;
        if (p.is_list) {
          first = p.list_begin(r);
          n = p.list_size(r);
          append_count(out, p.count_type, n, swap);
        }
        const std::size_t at = out.size();
        out.append(reinterpret_cast<const char*>(p.values.data()) + first * size, n * size);
        if (swap) reverse_each(reinterpret_cast<unsigned char*>(out.data()) + at, n, size);
      }
    }
  }
}

void write_ascii(const PlyFile& ply, std::string& out) {
  for (const PlyElement& e : ply.elements) {
    const std::size_t count = static_cast<std::size_t>(e.count);
    for (std::size_t r = 0; r < count; ++r) {
      bool first_token = true;
      for (const PlyProperty& p : e.properties) {
        std::size_t first = r, n = 1;
        if (p.is_list) {
          first = p.list_begin(r);
          n = p.list_size(r);
          if (!first_token) out += ' ';
          append_number(out, static_cast<unsigned long long>(n));
          first_token = false;
        }
        visit_ply_type(p.type, [&](auto tag) {
          using T = decltype(tag);
          for (std::size_t k = 0; k < n; ++k) {
            T v;
            std::memcpy(&v, p.values.data() + (first + k) * sizeof(T), sizeof(T));
            if (!first_token) out += ' ';
            append_number(out, v);
            first_token = false;
          }
        });
      }
      out += '\n';
    }
  }
}

}  // namespace

std::string serialize_ply(const PlyFile& ply) {
  check_writable(ply);
  std::string out = "ply\nformat ";
  out += ply_format_name(ply.format);
  out += " 1.0\n";
  for (const std::string& c : ply.comments) out += "comment " + c + "\n";
  for (const std::string& c : ply.obj_info) out += "obj_info " + c + "\n";
  for (const PlyElement& e : ply.elements) {
    out += "element " + e.name + " " + std::to_string(e.count) + "\n";
    for (const PlyProperty& p : e.properties) {
      out += "property ";
      if (p.is_list) {
        out += "list ";
        out += ply_type_name(p.count_type);
        out += ' ';
      }
      out += ply_type_name(p.type);
      out += ' ';
      out += p.name;
      out += '\n';
    }
  }
  out += "end_header\n";
  if (ply.format == PlyFormat::kAscii) write_ascii(ply, out);
  else write_binary(ply, out);
  return out;
}

}  // namespace hairfab::io
