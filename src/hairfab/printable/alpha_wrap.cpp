// Method `wrap`: 3D alpha wrapping of the strand segments (Portaneri,
// Rouxel-Labbe, Hemmer, Cohen-Steiner, Alliez, "Alpha wrapping with an
// offset", ACM TOG 41(4), 2022), CGAL 5.5's implementation. CGAL 5.5's free
// function alpha_wrap_3() takes points or triangles only; segments go
// through the segment-soup oracle (an AABB tree of segments) handed to the
// wrapper class directly, which is what alpha_wrap_3() does internally.
#include "hairfab/printable/alpha_wrap.h"

#include <CGAL/Alpha_wrap_3/internal/Alpha_wrap_3.h>
#include <CGAL/Alpha_wrap_3/internal/Segment_soup_oracle.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/geometry/cgal_mesh.h"
#include "hairfab/geometry/mesh_boolean.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/strands/resample.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

using detail::CgalKernel;
using detail::CgalMesh;
using Segment = CgalKernel::Segment_3;
using Oracle = CGAL::Alpha_wraps_3::internal::Segment_soup_oracle<CgalKernel>;
using Wrapper = CGAL::Alpha_wraps_3::internal::Alpha_wrap_3<Oracle>;

// The wrap refines a Delaunay triangulation until every facet of the
// outside/inside boundary is smaller than alpha, so its size grows like
// (extent / alpha)^2; past this ratio a call would run for hours and
// exhaust memory instead of failing, so it is refused up front. 5000 is a
// 1 m object at alpha = 0.2 mm.
constexpr double kMaxExtentOverAlpha = 5000.0;
// Same for the offset, which bounds the size of the facets near the input.
constexpr double kMaxExtentOverOffset = 20000.0;

// Parallel wrap (WrapOptions::blocks = 2): CGAL's wrap is sequential, so the
// hairstyle is cut in two at the median x (the left and right of the head)
// and the halves are wrapped on two threads, then united (CGAL
// corefinement). Each half's wrap takes about half the time of the whole
// one (its output is half the size), the union ~0.1 s. The halves share the
// segments of a slab of +-kBlockOverlapPerAlpha x alpha around the cut:
// without it each wrap rounds off at the cut and the union keeps a groove
// of pits along it (visible on the parting); with a full alpha the two
// nearly coincident surfaces over the slab gave slivers that CGAL's
// remeshing asserted on (measured on a 10k wavy hairstyle). Below
// kMinSegmentsPerBlock segments per half the wrap is quick anyway and is
// done in one piece.
constexpr std::size_t kMinSegmentsPerBlock = 20000;
constexpr double kBlockOverlapPerAlpha = 0.5;

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

CgalKernel::Point_3 to_point(const Vec3f& p) { return {p.x(), p.y(), p.z()}; }

// The segments of every strand; a strand without a segment of positive
// length (one point, or all points equal) becomes a segment of length
// `tiny` along +y, so that it is still enclosed (a zero-length segment
// would make the oracle's projections divide by zero).
std::vector<Segment> strand_segments(const Strands& strands, double tiny) {
  std::vector<Segment> segments;
  segments.reserve(strands.num_points());
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    const std::size_t before = segments.size();
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (pts[i] != pts[i - 1]) segments.emplace_back(to_point(pts[i - 1]), to_point(pts[i]));
    if (segments.size() == before) {
      const Vec3f& p = pts[0];
      segments.emplace_back(to_point(p), CgalKernel::Point_3(p.x(), p.y() + tiny, p.z()));
    }
  }
  return segments;
}

// Per strand, the coarser of the input polyline and its resampling at
// `segment_length`: a polyline's segments are exact primitives for the
// wrap, so subdividing a coarse strand only adds work, while a finely
// sampled strand is coarsened to about segment_length.
Strands coarsened(const Strands& strands, double segment_length) {
  ResampleOptions ro;
  ro.mode = ResampleMode::kSegmentLength;
  ro.segment_length = segment_length;
  ro.spacing = ResampleSpacing::kArcLength;
  const Strands resampled = resample(strands, ro);
  Strands out;
  out.unit = strands.unit;
  out.reserve(strands.num_strands(), std::min(strands.num_points(), resampled.num_points()));
  for (std::size_t s = 0; s < strands.num_strands(); ++s)
    out.add_strand(resampled.strand_size(s) < strands.strand_size(s) ? resampled.strand(s)
                                                                     : strands.strand(s));
  return out;
}

// One wrap of a segment soup. The oracle keeps iterators into its own copy
// of the segments, so they are added in one call.
CgalMesh wrap_segments(const std::vector<Segment>& segments, double alpha, double offset) {
  Oracle oracle;
  oracle.add_segment_soup(segments);
  Wrapper wrapper(oracle);
  CgalMesh wrap;
  wrapper(alpha, offset, wrap);
  if (wrap.number_of_faces() == 0)
    throw InternalError("alpha wrap: CGAL returned an empty wrap");
  return wrap;
}

// The two halves (see kBlockOverlapPerAlpha), cut at the median x of the
// segment midpoints (x: left-right in hairfab's frame), wrapped on two
// threads and united; nullopt when the union fails.
std::optional<TriMesh> wrap_in_two_halves(const std::vector<Segment>& segments, double alpha,
                                          double offset, LengthUnit unit) {
  std::vector<double> xs(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i)
    xs[i] = 0.5 * (segments[i].source().x() + segments[i].target().x());
  std::vector<double> sorted = xs;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double overlap = kBlockOverlapPerAlpha * alpha;
  std::vector<Segment> left, right;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (xs[i] < median + overlap) left.push_back(segments[i]);
    if (xs[i] >= median - overlap) right.push_back(segments[i]);
  }
  // The future joins its thread even when the wrap below throws.
  auto left_wrap = std::async(std::launch::async, [&] { return wrap_segments(left, alpha, offset); });
  CgalMesh right_wrap = wrap_segments(right, alpha, offset);
  try {
    TriMesh united =
        mesh_union(detail::from_cgal(left_wrap.get(), unit), detail::from_cgal(std::move(right_wrap), unit));
    // The union's new vertices are rounded to floats, which can flatten a
    // sliver along the cut into a degenerate face (measured on a 2k curly
    // hairstyle); a one-piece wrap has none.
    if (!degenerate_faces(united).empty()) {
      log_debug("alpha wrap: the union of the two halves has a degenerate face; wrapping in one piece");
      return std::nullopt;
    }
    return united;
  } catch (const InvalidData& e) {
    log_warning("alpha wrap: the union of the two halves failed (", e.what(), "); wrapping in one piece");
    return std::nullopt;
  }
}

}  // namespace

void WrapOptions::validate(const std::string& path) const { validate_fields(*this, path); }

TriMesh alpha_wrap_strands(const Strands& strands, double mm_per_unit,
                           const WrapOptions& options) {
  options.validate();
  if (!finite_positive(mm_per_unit))
    throw InvalidArgument("mm_per_unit", "must be finite and > 0");
  if (strands.empty()) throw InvalidData("alpha wrap: no strands");
  strands.validate();  // NaN / Inf points, empty strands, broken offsets
  if (strands.num_points() == 0) throw InvalidData("alpha wrap: strands have no points");

  // Everything below is in strand units.
  const double offset_mm = options.offset_for_wall(PrintabilityOptions{}.min_wall_mm);
  const double alpha = options.alpha_mm / mm_per_unit;
  const double offset = offset_mm / mm_per_unit;
  const double segment_length =
      (options.segment_mm > 0.0 ? options.segment_mm : offset_mm) / mm_per_unit;

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
  for (const Vec3f& p : strands.points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const double extent = (hi - lo).norm() + 2.0 * offset;
  if (extent / alpha > kMaxExtentOverAlpha)
    throw InvalidArgument("alpha_mm", "alpha " + std::to_string(options.alpha_mm) +
                                          " mm is too small for the strands' extent of " +
                                          std::to_string(extent * mm_per_unit) +
                                          " mm (at most 1/" +
                                          std::to_string(int(kMaxExtentOverAlpha)) + " of it)");
  if (extent / offset > kMaxExtentOverOffset)
    throw InvalidArgument("offset_mm", "offset " + std::to_string(offset_mm) +
                                           " mm is too small for the strands' extent of " +
                                           std::to_string(extent * mm_per_unit) +
                                           " mm (at most 1/" +
                                           std::to_string(int(kMaxExtentOverOffset)) +
                                           " of it)");

  const std::vector<Segment> segments =
      strand_segments(coarsened(strands, segment_length), 1e-3 * offset);

  std::optional<TriMesh> halves;
  if (options.blocks >= 2 && segments.size() >= 2 * kMinSegmentsPerBlock)
    halves = wrap_in_two_halves(segments, alpha, offset, strands.unit);
  TriMesh mesh = halves ? std::move(*halves)
                        : detail::from_cgal(wrap_segments(segments, alpha, offset), strands.unit);
  // CGAL orients the wrap to bound a volume (outer shells outward, cavity
  // shells inward); flip if its convention ever disagrees with ours.
  if (mesh.signed_volume() < 0.0)
    for (Face& f : mesh.faces) std::swap(f[1], f[2]);
  return mesh;
}

}  // namespace hairfab
