#include "hairfab/io/dir_field.h"

#include <charconv>
#include <cmath>

#include "hairfab/io/byte_reader.h"
#include "hairfab/util/atomic_file.h"

namespace hairfab::io {

std::string serialize_direction_field(const std::vector<Vec3f>& directions) {
  std::string out = "1\n0 " + std::to_string(directions.size()) + "\n";
  out.reserve(out.size() + directions.size() * 36);
  char buf[32];
  for (const Vec3f& d : directions) {
    for (int k = 0; k < 3; ++k) {
      auto r = std::to_chars(buf, buf + sizeof buf, d[k]);
      out.append(buf, r.ptr);
      out.push_back(k < 2 ? ' ' : '\n');
    }
  }
  return out;
}

void write_direction_field(const std::vector<Vec3f>& directions, const std::filesystem::path& path) {
  write_bytes_atomically(path, serialize_direction_field(directions));
}

std::vector<Vec3f> parse_direction_field(std::span<const char> bytes, const std::string& source) {
  LineReader reader(bytes, source);
  std::string_view line;
  auto next_line = [&](const char* what) {
    if (!reader.next(line)) reader.fail(std::string("unexpected end of file, expected ") + what);
  };
  next_line("the header line '1'");
  std::vector<std::string_view> tok = split_tokens(line);
  if (tok.size() != 1 || tok[0] != "1") reader.fail("not a .dir file: the first line must be '1'");
  next_line("the header line '0 <numVertices>'");
  tok = split_tokens(line);
  if (tok.size() != 2 || tok[0] != "0") reader.fail("expected '0 <numVertices>'");
  const long long count = reader.parse_int(tok[1], "numVertices");
  // Every direction line holds at least 6 bytes ("0 0 0\n"): a larger count
  // than the file can hold is corrupt, and is refused before allocating.
  if (count < 0 || std::size_t(count) > bytes.size() / 6)
    reader.fail("numVertices " + std::to_string(count) + " does not fit a file of " +
                std::to_string(bytes.size()) + " bytes");
  std::vector<Vec3f> directions;
  directions.reserve(std::size_t(count));
  for (long long i = 0; i < count; ++i) {
    next_line("a direction line 'x y z'");
    Tokens t{line};
    Vec3f d;
    std::string_view v;
    for (int k = 0; k < 3; ++k) {
      if (!t.next(v)) reader.fail("expected three numbers 'x y z'");
      d[k] = reader.parse_float(v, "direction");
      if (!std::isfinite(d[k])) reader.fail("direction is not finite");
    }
    if (t.next(v)) reader.fail("expected three numbers 'x y z', got more");
    directions.push_back(d);
  }
  while (reader.next(line))
    if (!split_tokens(line).empty()) reader.fail("unexpected data after " + std::to_string(count) + " directions");
  return directions;
}

std::vector<Vec3f> read_direction_field(const std::filesystem::path& path) {
  const MappedFile file(path);
  return parse_direction_field(file.bytes(), path.string());
}

}  // namespace hairfab::io
