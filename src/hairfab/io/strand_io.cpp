#include "hairfab/io/strand_io.h"

#include <algorithm>
#include <array>
#include <cctype>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/ct2hair.h"
#include "hairfab/io/cyhair.h"
#include "hairfab/io/npy.h"
#include "hairfab/io/obj.h"
#include "hairfab/io/ply_strands.h"
#include "hairfab/io/tfx.h"
#include "hairfab/io/tfx_ascii.h"
#include "hairfab/io/usc_data.h"
#include "hairfab/util/atomic_file.h"

namespace hairfab::io {
namespace {

struct FormatEntry {
  StrandFormat format;
  std::string_view name;
  std::string_view extension;
};

constexpr std::array<FormatEntry, 7> kFormats = {{
    {StrandFormat::kUscData, "data", ".data"},
    {StrandFormat::kCyHair, "hair", ".hair"},
    {StrandFormat::kTfx, "tfx", ".tfx"},
    {StrandFormat::kCt2Hair, "bin", ".bin"},
    {StrandFormat::kPly, "ply", ".ply"},
    {StrandFormat::kObj, "obj", ".obj"},
    {StrandFormat::kNpy, "npy", ".npy"},
}};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

StrandFormat resolve_format(const std::filesystem::path& path, std::optional<StrandFormat> format) {
  if (format) return *format;
  if (auto f = strand_format_from_path(path)) return *f;
  throw InvalidArgument(path.string(), "cannot tell the strand format from the extension '" +
                                           path.extension().string() +
                                           "' (use --from/--to: data, hair, tfx, bin, ply, obj, npy)");
}

}  // namespace

std::string_view strand_format_name(StrandFormat format) {
  for (const auto& e : kFormats)
    if (e.format == format) return e.name;
  return "?";
}

std::optional<StrandFormat> parse_strand_format(std::string_view name) {
  std::string n = lower(std::string(name));
  if (!n.empty() && n[0] == '.') n.erase(0, 1);
  for (const auto& e : kFormats)
    if (e.name == n) return e.format;
  return std::nullopt;
}

std::optional<StrandFormat> strand_format_from_path(const std::filesystem::path& path) {
  std::string ext = lower(path.extension().string());
  for (const auto& e : kFormats)
    if (e.extension == ext) return e.format;
  return std::nullopt;
}

std::vector<StrandFormat> all_strand_formats() {
  std::vector<StrandFormat> out;
  for (const auto& e : kFormats) out.push_back(e.format);
  return out;
}

void StrandReadOptions::validate() const {
  if (points_per_strand == 1)
    throw InvalidArgument("StrandReadOptions.points_per_strand",
                          "must be 0 (off) or >= 2, got 1: a strand needs two points");
  tfx_ascii.validate();
}

Strands parse_strands(std::span<const char> bytes, StrandFormat format, const std::string& source,
                      const StrandReadOptions& options) {
  options.validate();
  const std::size_t n = options.points_per_strand;
  switch (format) {
    case StrandFormat::kUscData: return parse_usc_data(bytes, source);
    case StrandFormat::kCyHair: return parse_cyhair(bytes, source);
    case StrandFormat::kTfx:
      return is_tfx_ascii(bytes) ? parse_tfx_ascii(bytes, source, options.tfx_ascii)
                                 : parse_tfx(bytes, source);
    case StrandFormat::kCt2Hair: return parse_ct2hair(bytes, source);
    case StrandFormat::kPly: return parse_ply_strands(bytes, source, n);
    case StrandFormat::kObj: return parse_obj_strands(bytes, source, n);
    case StrandFormat::kNpy: return parse_npy_strands(bytes, source, n);
  }
  throw InternalError("unhandled strand format");
}

Strands read_strands(const std::filesystem::path& path, std::optional<StrandFormat> format,
                     const StrandReadOptions& options) {
  StrandFormat f = resolve_format(path, format);
  MappedFile file(path);
  return parse_strands(file.bytes(), f, path.string(), options);
}

std::string serialize_strands(const Strands& strands, StrandFormat format,
                              const StrandWriteOptions& options) {
  // Each serializer validates the strands itself (with its format's rules).
  switch (format) {
    case StrandFormat::kUscData: return serialize_usc_data(strands);
    case StrandFormat::kCyHair: return serialize_cyhair(strands);
    case StrandFormat::kTfx: return serialize_tfx(strands);
    case StrandFormat::kCt2Hair: return serialize_ct2hair(strands);
    case StrandFormat::kPly: return serialize_ply_strands(strands, options.ascii);
    case StrandFormat::kObj: return serialize_obj_strands(strands);
    case StrandFormat::kNpy: return serialize_npy_strands(strands);
  }
  throw InternalError("unhandled strand format");
}

void write_strands(const Strands& strands, const std::filesystem::path& path,
                   std::optional<StrandFormat> format, const StrandWriteOptions& options) {
  StrandFormat f = resolve_format(path, format);
  write_bytes_atomically(path, serialize_strands(strands, f, options));
}

}  // namespace hairfab::io
