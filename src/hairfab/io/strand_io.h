// Reading and writing strand files in every supported format. The format is
// chosen from the extension unless given explicitly (the CLI's --from/--to).
//
// Each format lives in its own file pair with a parse_X(bytes, source)
// function (used by mutation tests on in-memory buffers) and a write_X
// function; this file dispatches between them.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/io/tfx_ascii.h"
#include "hairfab/util/fields.h"

namespace hairfab::io {

enum class StrandFormat {
  kUscData,   // .data   USC-HairSalon (Hu et al. 2015), cm
  kCyHair,    // .hair   Cem Yuksel's cyHair
  kTfx,       // .tfx    AMD TressFX binary (v3, v4) or text (1.0, 2.0)
  kCt2Hair,   // .bin    CT2Hair (Shen et al. 2023)
  kPly,       // .ply    hairutil/hapPLY strand layout
  kObj,       // .obj    polylines (`l` records)
  kNpy,       // .npy    NumPy float32 array (#S, #P, 3), uniform strands
};

struct StrandWriteOptions {
  bool ascii = false;  // PLY: ascii instead of binary little-endian

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("ascii", s.ascii, {.help = "PLY: ascii instead of binary little-endian"});
  }
};

struct StrandReadOptions {
  // PLY, OBJ and .npy files without strand structure (a plain vertex element,
  // only `v` lines, an (N, 3) array): consecutive groups of this many points
  // form the strands. 0: such files are an error, as there is no telling
  // where strands begin. Ignored for files that have strand structure and for
  // the other formats. 0 or >= 2.
  std::size_t points_per_strand = 0;
  // TressFX text files (tfx_ascii.h): growing follow hairs around the guides.
  TfxAsciiReadOptions tfx_ascii;
  // Throws InvalidArgument naming the field when it is out of range.
  void validate() const;
};

// Format names as accepted by --from/--to: data, hair, tfx, bin, ply, obj, npy.
std::string_view strand_format_name(StrandFormat format);
std::optional<StrandFormat> parse_strand_format(std::string_view name);
std::optional<StrandFormat> strand_format_from_path(const std::filesystem::path& path);
std::vector<StrandFormat> all_strand_formats();

// Throws IoError (file, offset/line, reason) on any malformed input and
// InvalidArgument when the format cannot be determined or the options are
// out of range. A .tfx is read as TressFX text when it starts with the word
// `version` or `numStrands`, else as binary.
Strands read_strands(const std::filesystem::path& path,
                     std::optional<StrandFormat> format = std::nullopt,
                     const StrandReadOptions& options = {});
Strands parse_strands(std::span<const char> bytes, StrandFormat format, const std::string& source,
                      const StrandReadOptions& options = {});

// Throws IoError when the file cannot be written and InvalidData when the
// format cannot hold the strands (e.g. .npy needs equal point counts).
void write_strands(const Strands& strands, const std::filesystem::path& path,
                   std::optional<StrandFormat> format = std::nullopt,
                   const StrandWriteOptions& options = {});
// The bytes write_strands would write.
std::string serialize_strands(const Strands& strands, StrandFormat format,
                              const StrandWriteOptions& options = {});

}  // namespace hairfab::io
