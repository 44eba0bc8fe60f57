#include "hairfab/io/tfx_ascii.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/tfx_follow_hairs.h"

namespace hairfab::io {
namespace {

// The shortest strand, "strand 0 numVerts 0\n": bounds a reservation by numStrands.
constexpr std::size_t kMinStrandBytes = 20;

// The header keys, in the order TressFX 2.0 writes them.
enum Key { kScale, kRotation, kTranslation, kBothEnds, kMaxVertices, kFollowHairs, kMaxRadius, kNumKeys };
constexpr std::array<std::string_view, kNumKeys> kKeys = {
    "scale", "rotation", "translation", "bothEndsImmovable", "maxNumVerticesInStrand",
    "numFollowHairsPerGuideHair", "maxRadiusAroundGuideHair"};

std::string quoted(std::string_view s) { return "'" + std::string(s.substr(0, 40)) + "'"; }

// A pass over the file's records: non-blank lines, each a first word and the
// tokens after it; every error names the line.
class Records {
 public:
  Records(std::span<const char> bytes, const std::string& source)
      : lines_(bytes, source), size_(bytes.size()) {}

  // Moves to the next non-blank line; false at the end of the file.
  bool next() {
    std::string_view line;
    while (lines_.next(line)) {
      tokens_ = Tokens{line};
      if (tokens_.next(word_)) return true;
    }
    return false;
  }
  std::string_view word() const { return word_; }
  std::uint64_t line() const { return lines_.line_number(); }
  std::size_t bytes_left() const { return size_ - std::min(size_, lines_.offset()); }
  [[noreturn]] void fail(const std::string& reason) const { lines_.fail(reason); }

  // The next token of the current line, if any.
  bool more(std::string_view& tok) { return tokens_.next(tok); }
  // The next token, which must exist.
  std::string_view token(std::string_view what) {
    std::string_view tok;
    if (!more(tok)) fail("expected " + std::string(what) + " after " + quoted(word_));
    return tok;
  }
  // A float, possibly infinite (beyond float range, or "inf").
  float parse(std::string_view tok, std::string_view what) const {
    // "x, y, z": converters that copy OBJ output leave a comma after a number.
    if (tok.size() > 1 && tok.back() == ',') tok.remove_suffix(1);
    return lines_.parse_float(tok, what);
  }
  // The next token as a finite float.
  float number(std::string_view what) {
    const std::string_view tok = token(what);
    const float v = parse(tok, what);
    if (!std::isfinite(v)) fail(std::string(what) + " " + quoted(tok) + " is not finite");
    return v;
  }
  Vec3f number3(std::string_view what) {
    const float x = number(what), y = number(what), z = number(what);
    return {x, y, z};
  }
  long long integer(std::string_view what, long long lo, long long hi) {
    const long long v = lines_.parse_int(token(what), what);
    if (v < lo || v > hi)
      fail(std::string(what) + " " + std::to_string(v) + " is outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]");
    return v;
  }
  void keyword(std::string_view expected) {
    const std::string_view tok = token(quoted(expected));
    if (tok != expected) fail("expected " + quoted(expected) + ", got " + quoted(tok));
  }
  // Nothing may follow on the current line.
  void end_of_line() {
    std::string_view tok;
    if (more(tok)) fail("unexpected " + quoted(tok) + " at the end of the line");
  }

 private:
  LineReader lines_;
  std::size_t size_;
  Tokens tokens_;
  std::string_view word_;
};

// Reads the header keys up to numStrands into info; returns the line of
// numFollowHairsPerGuideHair (0 when absent) for errors found later.
std::uint64_t read_header(Records& r, TfxAsciiInfo& info) {
  std::array<bool, kKeys.size()> seen{};
  std::uint64_t follow_line = 0;
  while (r.word() != "numStrands") {
    std::size_t key = 0;
    while (key < kNumKeys && kKeys[key] != r.word()) ++key;
    if (key == kNumKeys)
      r.fail("unknown header key " + quoted(r.word()) +
             " (expected scale, rotation, translation, bothEndsImmovable, maxNumVerticesInStrand, "
             "numFollowHairsPerGuideHair, maxRadiusAroundGuideHair or numStrands)");
    if (seen[key]) r.fail("header key " + quoted(r.word()) + " appears twice");
    seen[key] = true;
    constexpr long long kIntMax = std::numeric_limits<int>::max();
    switch (static_cast<Key>(key)) {
      case kScale:
        info.scale = r.number("scale");
        if (!(info.scale > 0)) r.fail("scale " + std::to_string(info.scale) + " must be > 0");
        break;
      case kRotation: info.rotation = r.number3("rotation angle"); break;
      case kTranslation: info.translation = r.number3("translation"); break;
      case kBothEnds: info.both_ends_immovable = r.integer("bothEndsImmovable", 0, kIntMax) != 0; break;
      case kMaxVertices:
        info.max_vertices_in_strand = r.integer("maxNumVerticesInStrand", 0, kIntMax);
        break;
      case kFollowHairs:
        info.follow_hairs_per_guide = r.integer("numFollowHairsPerGuideHair", 0, kIntMax);
        follow_line = r.line();
        break;
      case kMaxRadius:
        info.max_radius_around_guide = r.number("maxRadiusAroundGuideHair");
        if (info.max_radius_around_guide < 0)
          r.fail("maxRadiusAroundGuideHair " + std::to_string(info.max_radius_around_guide) +
                 " must be >= 0");
        break;
      case kNumKeys: break;
    }
    r.end_of_line();
    if (!r.next()) r.fail("the file ends in the header (expected 'numStrands')");
  }
  return follow_line;
}

// p' = Ry(y) Rx(x) Rz(z) (scale p) + translation (see the header comment).
// Returns false, leaving the strands partly moved, when a point would leave
// float range (a huge scale or translation).
bool apply_header_transform(const TfxAsciiInfo& info, Strands& strands) {
  if (info.scale == 1.f && info.rotation.isZero() && info.translation.isZero()) return true;
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(info.rotation.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(info.rotation.x(), Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(info.rotation.z(), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  const Eigen::Vector3d t = info.translation.cast<double>();
  for (Vec3f& p : strands.points) {
    const Eigen::Vector3d q = rotation * (double(info.scale) * p.cast<double>()) + t;
    if (!(q.cwiseAbs().maxCoeff() <= std::numeric_limits<float>::max())) return false;
    p = q.cast<float>();
  }
  return true;
}

}  // namespace

void TfxAsciiReadOptions::validate() const {
  if (!std::isfinite(tip_separation) || tip_separation < 0)
    throw InvalidArgument("TfxAsciiReadOptions.tip_separation",
                          "must be finite and >= 0, got " + std::to_string(tip_separation));
}

bool is_tfx_ascii(std::span<const char> bytes) {
  std::string_view s(bytes.data(), std::min<std::size_t>(bytes.size(), 256));
  const std::size_t start = s.find_first_not_of(" \t\r\n");
  if (start == std::string_view::npos) return false;
  s.remove_prefix(start);
  return s.starts_with("version") || s.starts_with("numStrands");
}

Strands parse_tfx_ascii(std::span<const char> bytes, const std::string& source,
                        const TfxAsciiReadOptions& options, TfxAsciiInfo* info_out) {
  options.validate();
  Records r(bytes, source);
  TfxAsciiInfo info;
  if (!r.next())
    throw IoError(source, "empty file (expected 'version' or 'numStrands')", {.line = 1});
  if (r.word() == "version") {
    info.version = r.number("version");
    if (!(info.version >= 1.f && info.version < 3.f))
      r.fail("unsupported TressFX text version " + std::to_string(info.version) +
             " (expected 1.x or 2.x; binary 3.x and 4.x files start with a float)");
    r.end_of_line();
    if (!r.next()) r.fail("the file ends after the version (expected 'numStrands')");
  }
  const std::uint64_t follow_line = read_header(r, info);
  constexpr long long kMaxCount = std::numeric_limits<std::uint32_t>::max();
  const auto num_strands = static_cast<std::size_t>(r.integer("numStrands", 0, kMaxCount));
  r.end_of_line();
  const std::uint64_t header_end_line = r.line();
  info.guide_strands = num_strands;

  Strands strands;
  // Reserve no more than the rest of the file can hold, whatever the counts
  // say; points grow as they are read.
  strands.reserve(std::min(num_strands, r.bytes_left() / kMinStrandBytes), 0);
  bool have_record = r.next();
  if (have_record && r.word() == "is") {  // "is sorted 1": no meaning for a reader
    r.keyword("sorted");
    r.integer("is sorted", 0, 1);
    r.end_of_line();
    have_record = r.next();
  }
  bool with_uv = false;
  for (std::size_t s = 0; s < num_strands; ++s) {
    const std::string strand = "strand " + std::to_string(s);
    if (!have_record)
      r.fail("the file ends after " + std::to_string(s) + " of the " + std::to_string(num_strands) +
             " strands numStrands announced");
    if (r.word() != "strand")
      r.fail("expected '" + strand + " numVerts N', got " + quoted(r.word()));
    r.integer("the strand number", 0, std::numeric_limits<long long>::max());
    r.keyword("numVerts");
    const auto num_verts = static_cast<std::size_t>(r.integer("numVerts", 0, kMaxCount));
    // `texcoord u v`: optional, but on every strand or on none.
    std::string_view tok;
    const bool has_uv = r.more(tok);
    if (s == 0) with_uv = has_uv;
    if (has_uv != with_uv)
      r.fail(strand + (has_uv ? " has a texcoord but strand 0 has none"
                              : " has no texcoord but strand 0 has one"));
    if (has_uv) {
      if (tok != "texcoord")
        r.fail("expected 'texcoord u v' or the end of the line, got " + quoted(tok));
      const float u = r.number("texcoord u"), v = r.number("texcoord v");
      strands.root_uv.emplace_back(u, v);
      r.end_of_line();
    }
    if (std::uint64_t(strands.points.size()) + num_verts > kMaxCount)
      r.fail(strand + ": more than 2^32 - 1 points in all");
    for (std::size_t k = 0; k < num_verts; ++k) {
      if (!r.next())
        r.fail("the file ends in " + strand + " after " + std::to_string(k) + " of its " +
               std::to_string(num_verts) + " points");
      if (r.word() == "strand")
        r.fail(strand + " has " + std::to_string(k) + " points, but its numVerts says " +
               std::to_string(num_verts));
      const float x = r.parse(r.word(), "x");
      const float y = r.parse(r.token("y"), "y");
      const float z = r.parse(r.token("z"), "z");
      r.end_of_line();
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        r.fail(strand + " point " + std::to_string(k) + " is not finite");
      strands.points.emplace_back(x, y, z);
    }
    strands.offsets.push_back(static_cast<std::uint32_t>(strands.points.size()));
    have_record = r.next();
  }
  if (have_record)
    r.fail("unexpected " + quoted(r.word()) + " after the last of the " +
           std::to_string(num_strands) + " strands numStrands announced");

  if (options.grow_follow_hairs) {
    // Checked here, not in the header: a file read without growing may carry
    // any count, as TressFX only uses it when it grows hairs.
    auto fail_follow = [&](const std::string& why) -> void {
      throw IoError(source, why, {.line = follow_line ? follow_line : 1});
    };
    if (info.follow_hairs_per_guide > kMaxTfxFollowHairsPerGuide)
      fail_follow("numFollowHairsPerGuideHair " + std::to_string(info.follow_hairs_per_guide) +
                  " exceeds " + std::to_string(kMaxTfxFollowHairsPerGuide) + " follow hairs per guide");
    const std::uint64_t grown =
        std::uint64_t(strands.num_points()) * (std::uint64_t(info.follow_hairs_per_guide) + 1);
    if (grown > std::uint64_t(kMaxCount))
      fail_follow(std::to_string(strands.num_points()) + " guide points with " +
                  std::to_string(info.follow_hairs_per_guide) +
                  " follow hairs each exceed 2^32 - 1 points");
    const std::size_t guides = strands.num_strands();
    strands = grow_tfx_follow_hairs(
        strands, {.per_guide = static_cast<int>(info.follow_hairs_per_guide),
                  .max_radius = info.max_radius_around_guide,
                  .tip_separation = options.tip_separation,
                  .seed = options.seed});
    info.strands_grown = strands.num_strands() - guides;
  }
  // A huge scale, translation or follow-hair radius can push finite points
  // beyond float range.
  bool finite = apply_header_transform(info, strands);
  for (std::size_t i = 0; finite && i < strands.num_points(); ++i)
    finite = strands.points[i].allFinite();
  if (!finite)
    throw IoError(source,
                  "the points are not finite after the header's scale, rotation, translation "
                  "and follow-hair radius",
                  {.line = header_end_line});
  if (info_out) *info_out = info;
  return strands;
}

}  // namespace hairfab::io
