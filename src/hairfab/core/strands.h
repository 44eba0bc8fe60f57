// Strands: a set of hair polylines stored contiguously (CSR layout).
//
//   points   #P list of 3D points, strand after strand, root first
//   offsets  #S+1 list; strand s owns points [offsets[s], offsets[s+1])
//
// Optional attributes are either empty or sized exactly as stated:
//   thickness     #P   fibre diameter per point, in `unit`
//   transparency  #P   in [0, 1] (cyHair)
//   colors        #P   linear RGB in [0, 1]
//   root_uv       #S   scalp texture coordinate of each root
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "hairfab/core/units.h"
#include "hairfab/util/fields.h"

namespace hairfab {

using Vec3f = Eigen::Vector3f;
using Vec2f = Eigen::Vector2f;

struct StrandsValidateOptions {
  bool allow_empty_strands = false;
  bool allow_single_point = true;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("allow_empty_strands", s.allow_empty_strands, {.help = "accept strands with zero points"});
    v("allow_single_point", s.allow_single_point,
      {.help = "accept strands with one point (no segment)"});
  }
};

class Strands {
 public:
  std::vector<Vec3f> points;
  std::vector<std::uint32_t> offsets{0};
  std::vector<float> thickness;
  std::vector<float> transparency;
  std::vector<Vec3f> colors;
  std::vector<Vec2f> root_uv;
  LengthUnit unit = LengthUnit::kUnknown;

  std::size_t num_strands() const { return offsets.size() - 1; }
  std::size_t num_points() const { return points.size(); }
  bool empty() const { return num_strands() == 0; }

  // Points of strand s (root first).
  std::span<const Vec3f> strand(std::size_t s) const {
    return {points.data() + offsets[s], offsets[s + 1] - offsets[s]};
  }
  std::span<Vec3f> strand(std::size_t s) {
    return {points.data() + offsets[s], offsets[s + 1] - offsets[s]};
  }
  std::size_t strand_size(std::size_t s) const { return offsets[s + 1] - offsets[s]; }
  std::uint32_t begin(std::size_t s) const { return offsets[s]; }
  std::uint32_t end(std::size_t s) const { return offsets[s + 1]; }

  // Appends a strand; returns its index. Attribute arrays that are in use must
  // be extended by the caller (or use the overload with attributes).
  std::size_t add_strand(std::span<const Vec3f> strand_points);

  void reserve(std::size_t strands, std::size_t points);
  void clear();

  // Throws InvalidData naming the first offending strand/point: offsets not
  // monotone or not matching #P, attribute sizes wrong, NaN/Inf coordinates,
  // empty strands (unless allowed), thickness < 0, colors outside [0, 1].
  void validate(const StrandsValidateOptions& options = {}) const;

  // Keeps only the strands for which keep[s] is true (attributes follow).
  Strands select(const std::vector<bool>& keep) const;

  // Bitwise equality of geometry and attributes (used by round-trip tests).
  bool operator==(const Strands& other) const = default;
};

}  // namespace hairfab
