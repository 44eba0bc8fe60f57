#include "hairfab/stylize/geometry_stylization.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>

#include "hairfab/geometry/printability.h"
#include "hairfab/geometry/self_intersections.h"
#include "hairfab/geometry/surface_trace.h"
#include "hairfab/spatial/ray_caster.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Floor of |v0| in the relative change (header comment, step 2).
constexpr double kRelativeFloor = 0.1;
// Bisections that refine a boundary inside the step that crosses it.
constexpr int kBisections = 5;
// Most steps a boundary search takes each way (a pixel size far above the
// edge length would otherwise walk a flat region for very long).
constexpr int kMaxWalkSteps = 1000;
constexpr std::size_t kMaxCurveSamples = 100000;
// Share of the free distance a vertex may move (under half: two facing
// sides that both take it keep a tenth of the gap instead of touching,
// which counts as an intersection).
constexpr float kGapShare = 0.45f;

// Where a straight walk from `start` along `dir` first sees a relative change
// above `threshold` (mesh units), or max_dist / the travelled length at a
// border.
struct Walker {
  const TriMesh& mesh;
  const MeshTopology& topology;
  const std::vector<float>& v;  // normalised offsets (unclamped)
  double step;

  double sample(const SurfacePoint& sp) const {
    const Face& t = mesh.faces[sp.face];
    return double(sp.bary[0]) * v[t[0]] + double(sp.bary[1]) * v[t[1]] + double(sp.bary[2]) * v[t[2]];
  }

  double boundary(const SurfacePoint& start, const Vec3f& dir, double v0, double threshold,
                  double max_dist) const {
    const double denom = std::max(std::abs(v0), kRelativeFloor);
    auto change = [&](const SurfacePoint& sp) { return std::abs(sample(sp) - v0) / denom; };
    SurfacePoint sp = start;
    Vec3f d = dir;
    double walked = 0, prev_change = 0;
    for (int k = 0; k < kMaxWalkSteps && walked < max_dist; ++k) {
      const double len = std::min(step, max_dist - walked);
      const SurfaceStep s = trace_on_surface(mesh, topology, sp, d, float(len));
      const double c = change(s.end);
      if (c > threshold) {
        // The crossing is inside this step: bisect, then interpolate linearly.
        double lo = 0, hi = s.travelled, c_lo = prev_change, c_hi = c;
        for (int i = 0; i < kBisections; ++i) {
          const double mid = 0.5 * (lo + hi);
          const double cm = change(trace_on_surface(mesh, topology, sp, d, float(mid)).end);
          if (cm > threshold) hi = mid, c_hi = cm;
          else lo = mid, c_lo = cm;
        }
        const double t = c_hi > c_lo ? (threshold - c_lo) / (c_hi - c_lo) : 0.5;
        return walked + lo + std::clamp(t, 0.0, 1.0) * (hi - lo);
      }
      walked += s.travelled;
      // Border, non-manifold edge, degenerate face: the wisp ends there.
      if (s.stop != StopReason::kDistance || !(s.travelled > 0.f)) return walked;
      sp = s.end;
      d = s.direction;
      prev_change = c;
    }
    return std::min(walked, max_dist);
  }
};

void check_size(std::size_t size, std::size_t expected, const char* name) {
  if (size != expected)
    throw InvalidArgument(name, "has " + std::to_string(size) + " entries, expected " + std::to_string(expected) +
                                    " (one per vertex)");
}

// Vertex -> incident faces, compressed rows.
struct VertexFaces {
  std::vector<std::uint32_t> offsets, faces;
  explicit VertexFaces(const TriMesh& mesh) {
    offsets.assign(mesh.num_vertices() + 1, 0);
    for (const Face& t : mesh.faces)
      for (std::uint32_t i : t) ++offsets[i + 1];
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) offsets[v + 1] += offsets[v];
    faces.resize(offsets.back());
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t f = 0; f < mesh.num_faces(); ++f)
      for (std::uint32_t i : mesh.faces[f]) faces[fill[i]++] = f;
  }
};

}  // namespace

WispProfile wisp_profile_from_name(std::string_view name) {
  if (const auto p = parse_enum<WispProfile>(name)) return *p;
  throw InvalidArgument("wisp_profile", "must be " + enum_choices<WispProfile>() + " (a curve's samples come " +
                                            "from a file), got '" + std::string(name) + "'");
}

void GeometryStylizeOptions::validate(const std::string& path) const {
  validate_fields(*this, path);
  if (profile != WispProfile::kCurve) return;
  const std::string name = path.empty() ? "curve" : path + ".curve";
  if (curve.size() < 2 || curve.size() > kMaxCurveSamples)
    throw InvalidArgument(name, "a curve wisp profile needs 2 to " + std::to_string(kMaxCurveSamples) +
                                    " samples, got " + std::to_string(curve.size()));
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (!(curve[i] >= 0.f && curve[i] <= 1.f))  // NaN fails too
      throw InvalidArgument(name, "sample " + std::to_string(i) + " is " + std::to_string(curve[i]) +
                                      ", must be finite in [0, 1]");
}

float wisp_profile_value(const GeometryStylizeOptions& options, float x) {
  x = std::clamp(std::isfinite(x) ? x : 0.5f, 0.f, 1.f);
  switch (options.profile) {
    case WispProfile::kBox:
      return 1.f;
    case WispProfile::kSine:
      return float(std::sin(kPi * double(x)));
    case WispProfile::kCurve: {
      const std::vector<float>& c = options.curve;
      if (c.size() < 2) return 1.f;  // unreachable for validated options
      const double t = double(x) * double(c.size() - 1);
      const std::size_t i = std::min(std::size_t(t), c.size() - 2);
      const double a = t - double(i);
      return float((1 - a) * c[i] + a * c[i + 1]);
    }
  }
  return 1.f;
}

std::vector<float> wisp_displacements(const TriMesh& mesh, const MeshTopology& topology,
                                      const std::vector<float>& value_offsets,
                                      const std::vector<VertexTensor>& tensors,
                                      const std::vector<float>& pixel_size, const std::vector<char>& active,
                                      double mm_per_unit, const GeometryStylizeOptions& options) {
  options.validate();
  mesh.validate();
  const std::size_t nv = mesh.num_vertices();
  if (topology.num_vertices() != nv || topology.num_faces() != mesh.num_faces())
    throw InvalidData("wisp_displacements: the topology was not built from this mesh");
  check_size(value_offsets.size(), nv, "value_offsets");
  check_size(tensors.size(), nv, "tensors");
  check_size(pixel_size.size(), nv, "pixel_size");
  check_size(active.size(), nv, "active");
  if (!(mm_per_unit > 0) || !std::isfinite(mm_per_unit))
    throw InvalidArgument("mm_per_unit", "must be finite and > 0, got " + std::to_string(mm_per_unit));
  for (std::size_t v = 0; v < nv; ++v) {
    if (!std::isfinite(value_offsets[v]))
      throw InvalidArgument("value_offsets", "vertex " + std::to_string(v) + " is not finite");
    if (!std::isfinite(pixel_size[v]))
      throw InvalidArgument("pixel_size", "vertex " + std::to_string(v) + " is not finite");
    if (active[v] && !tensors[v].gradient.allFinite())
      throw InvalidArgument("tensors", "gradient of vertex " + std::to_string(v) + " is not finite");
  }

  std::vector<float> out(nv, 0.f);
  // Normalisation: the value_percentile-th percentile of |V_high| over the
  // active vertices maps to |v| = 1 (nearest rank); the maximum when that
  // percentile is 0 (sparse offsets).
  std::vector<float> magnitudes;
  for (std::size_t v = 0; v < nv; ++v)
    if (active[v]) magnitudes.push_back(std::abs(value_offsets[v]));
  if (magnitudes.empty()) return out;
  const std::size_t rank = std::clamp<std::size_t>(
      std::size_t(std::ceil(options.value_percentile / 100.0 * double(magnitudes.size()))), 1, magnitudes.size());
  std::nth_element(magnitudes.begin(), magnitudes.begin() + std::ptrdiff_t(rank - 1), magnitudes.end());
  double scale = magnitudes[rank - 1];
  if (!(scale > 0)) scale = *std::max_element(magnitudes.begin(), magnitudes.end());
  if (!(scale > 0)) return out;  // no offsets at all: nothing to displace

  std::vector<float> v_norm(nv);
  for (std::size_t v = 0; v < nv; ++v) v_norm[v] = float(double(value_offsets[v]) / scale);

  const double phi_units = options.phi_mm / mm_per_unit;
  const double step = mean_edge_length(mesh);
  const bool modulate = options.profile != WispProfile::kBox && step > 0;
  // A start face per vertex (the first incident one), without per-vertex
  // allocations.
  std::vector<std::uint32_t> first_face(nv, MeshTopology::kInvalid);
  std::vector<std::uint8_t> corner(nv, 0);
  for (std::uint32_t f = std::uint32_t(mesh.num_faces()); f-- > 0;)
    for (int k = 0; k < 3; ++k) first_face[mesh.faces[f][k]] = f, corner[mesh.faces[f][k]] = std::uint8_t(k);

  const Walker walker{mesh, topology, v_norm, step};
  parallel_for(0, nv, [&](std::size_t v) {
    if (!active[v]) return;
    const double vc = std::clamp(double(v_norm[v]), -1.0, 1.0);
    const double tone = (vc < 0 ? -1.0 : 1.0) * std::pow(std::abs(vc), options.gamma);
    double w = 1.0;
    const VertexTensor& tensor = tensors[v];
    if (modulate && tensor.known() && pixel_size[v] > 0.f && first_face[v] != MeshTopology::kInvalid) {
      SurfacePoint sp;
      sp.face = first_face[v];
      sp.bary = Vec3f::Zero();
      sp.bary[corner[v]] = 1.f;
      const Vec3f n = mesh.face_normal(sp.face);
      const Vec3f g = tensor.gradient.normalized();
      const float n_len = n.norm();
      // In the start face's plane? (a gradient along the face normal has no
      // direction to walk; the trace would refuse it)
      const bool walkable = n_len > 0.f && (g - g.dot(n / n_len) * (n / n_len)).norm() > 1e-3f;
      if (walkable) {
        const double max_dist = options.max_wisp_half_width_px * double(pixel_size[v]);
        try {
          const double b1 = walker.boundary(sp, -g, v_norm[v], options.discontinuity, max_dist);
          const double b2 = walker.boundary(sp, g, v_norm[v], options.discontinuity, max_dist);
          const double x = b1 + b2 > 0 ? b1 / (b1 + b2) : 0.5;
          w = wisp_profile_value(options, float(x));
        } catch (const InvalidData&) {
          // A degenerate start face: no plane to walk in; eq. 9 alone.
        }
      }
    }
    out[v] = float(phi_units * tone * w);
  });
  return out;
}

DisplacementResult displace_along_normals(const TriMesh& mesh, const std::vector<float>& displacements,
                                          const GeometryStylizeOptions& options, double min_wall) {
  if (!(min_wall >= 0.0) || !std::isfinite(min_wall))
    throw InvalidArgument("min_wall", "must be finite and >= 0, got " + std::to_string(min_wall));
  options.validate();
  mesh.validate();
  const std::size_t nv = mesh.num_vertices();
  check_size(displacements.size(), nv, "displacements");
  for (std::size_t v = 0; v < nv; ++v)
    if (!std::isfinite(displacements[v]))
      throw InvalidArgument("displacements", "vertex " + std::to_string(v) + " is not finite");

  std::vector<Vec3f> normals = mesh.normals;
  if (normals.empty()) {
    TriMesh copy;
    copy.positions = mesh.positions;
    copy.faces = mesh.faces;
    copy.compute_vertex_normals();
    normals = std::move(copy.normals);
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (!normals[v].allFinite())
      throw InvalidData("displace_along_normals: the normal of vertex " + std::to_string(v) + " is not finite");
    const float len = normals[v].norm();
    normals[v] = len > 0.f ? Vec3f(normals[v] / len) : Vec3f::Zero();  // no normal: no displacement
  }

  // The input proxy must be clean: the limiting below can only return
  // vertices to where they were.
  const SelfIntersections input = self_intersections(mesh, {}, 1);
  if (input.any())
    throw InvalidData("displace_along_normals: the input mesh self-intersects (" + std::to_string(input.count) +
                      " face pairs, e.g. faces " + std::to_string(input.pairs[0].first) + " and " +
                      std::to_string(input.pairs[0].second) + "); repair it first");
  std::vector<char> input_degenerate(mesh.num_faces(), 0);
  for (std::uint32_t f : degenerate_faces(mesh)) input_degenerate[f] = 1;
  const std::vector<char> input_thin =
      min_wall > 0.0 && mesh.num_faces() > 0 ? thin_faces(mesh, min_wall) : std::vector<char>(mesh.num_faces(), 0);

  DisplacementResult result;
  result.mesh = mesh;
  std::vector<float> scale(nv, 1.f);
  std::vector<char> limited(nv, 0);
  // Gap clamp (ours): a vertex moves at most 0.45 of the free distance along
  // its displacement (a ray along sign(d) n to the next surface), so two
  // facing sides that both move towards each other cannot pass through
  // each other even where their faces would not intersect (both sides of a
  // thin shell moved past each other form an inverted, intersection-free
  // shell that only the volume sign would reveal).
  if (mesh.num_faces() > 0) {
    const RayCaster caster(mesh);
    const float t_min = float(1e-3 * mean_edge_length(mesh));
    parallel_for(0, nv, [&](std::size_t v) {
      const float d = displacements[v];
      if (d == 0.f || normals[v] == Vec3f::Zero()) return;
      const Vec3f dir = d > 0.f ? normals[v] : Vec3f(-normals[v]);
      const auto hit = caster.intersect(mesh.positions[v], dir, t_min, 2.f * std::abs(d));
      if (!hit) return;
      scale[v] = std::min(1.f, kGapShare * hit->distance / std::abs(d));
      limited[v] = 1;
    }, 256);
    for (char l : limited) result.gap_limited_vertices += l ? 1 : 0;
  }
  std::vector<Vec3f>& positions = result.mesh.positions;
  auto moved = [&](std::uint32_t v) { return scale[v] * displacements[v] != 0.f && normals[v] != Vec3f::Zero(); };
  auto place = [&](std::uint32_t v) { positions[v] = mesh.positions[v] + (scale[v] * displacements[v]) * normals[v]; };
  parallel_for(0, nv, [&](std::size_t v) { place(std::uint32_t(v)); }, 1024);

  // Faces that self-intersect or became degenerate, restricted to those with
  // a displaced vertex (a face at its input position is not the cause).
  auto offending = [&] {
    std::vector<std::uint32_t> faces = self_intersections(result.mesh, {}, 0).faces;
    for (std::uint32_t f : degenerate_faces(result.mesh))
      if (!input_degenerate[f]) faces.push_back(f);
    // Inverted faces: a fold that turned a face over need not intersect
    // anything yet (a shell pushed through itself), but it is no surface
    // one can print.
    std::vector<char> inverted(mesh.num_faces(), 0);
    parallel_for(0, mesh.num_faces(), [&](std::size_t f) {
      if (!input_degenerate[f] && mesh.face_normal(f).dot(result.mesh.face_normal(f)) <= 0.f) inverted[f] = 1;
    }, 1024);
    for (std::uint32_t f = 0; f < mesh.num_faces(); ++f)
      if (inverted[f]) faces.push_back(f);
    // Walls thinner than the print's minimum, the check's own measure.
    if (min_wall > 0.0) {
      const std::vector<char> thin = thin_faces(result.mesh, min_wall);
      for (std::uint32_t f = 0; f < mesh.num_faces(); ++f)
        if (thin[f] && !input_thin[f]) faces.push_back(f);
    }
    std::vector<std::uint32_t> kept;
    for (std::uint32_t f : faces) {
      const Face& t = mesh.faces[f];
      if (moved(t[0]) || moved(t[1]) || moved(t[2])) kept.push_back(f);
    }
    return kept;
  };
  // The vertices of the faces and their one-ring, each once.
  const VertexFaces vertex_faces(mesh);
  std::vector<char> marked(nv, 0);
  auto mark = [&](const std::vector<std::uint32_t>& faces) {
    std::vector<std::uint32_t> out;
    auto add = [&](std::uint32_t v) {
      if (!marked[v]) marked[v] = 1, out.push_back(v);
    };
    for (std::uint32_t f : faces)
      for (std::uint32_t c : mesh.faces[f])
        for (std::uint32_t i = vertex_faces.offsets[c]; i < vertex_faces.offsets[c + 1]; ++i)
          for (std::uint32_t u : mesh.faces[vertex_faces.faces[i]]) add(u);
    for (std::uint32_t v : out) marked[v] = 0;
    return out;
  };

  std::vector<std::uint32_t> bad = offending();
  while (!bad.empty() && result.rounds < options.max_limit_rounds) {
    for (std::uint32_t v : mark(bad))
      if (moved(v)) scale[v] *= 0.5f, limited[v] = 1, place(v);
    ++result.rounds;
    bad = offending();
  }
  std::vector<char> zeroed(nv, 0);
  while (!bad.empty()) {
    for (std::uint32_t v : mark(bad))
      if (moved(v)) scale[v] = 0.f, limited[v] = 1, zeroed[v] = 1, place(v);
    ++result.zero_passes;
    bad = offending();
  }

  result.displacements.resize(nv);
  double sum = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const float d = normals[v] == Vec3f::Zero() ? 0.f : scale[v] * displacements[v];
    result.displacements[v] = d;
    result.max_displacement = std::max(result.max_displacement, double(std::abs(d)));
    sum += std::abs(d);
    result.limited_vertices += limited[v] ? 1 : 0;
    result.zeroed_vertices += zeroed[v] ? 1 : 0;
  }
  result.mean_abs_displacement = nv ? sum / double(nv) : 0.0;
  result.mesh.compute_vertex_normals();
  return result;
}

std::vector<float> parse_wisp_profile(std::string_view text, const std::string& source) {
  std::vector<float> values;
  std::uint64_t line = 1;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    if (const std::size_t hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
    std::size_t i = 0;
    auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
    while (i < l.size()) {
      while (i < l.size() && space(l[i])) ++i;
      if (i == l.size()) break;
      std::size_t j = i;
      while (j < l.size() && !space(l[j])) ++j;
      std::string_view token = l.substr(i, j - i);
      i = j;
      std::string_view digits = token;
      if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
      double value = 0;
      const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
      auto shown = [&] {
        std::string s;
        for (char c : token.substr(0, 32)) s += (c >= 32 && c < 127) ? c : '?';
        return s;
      };
      if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size())
        throw IoError(source, "'" + shown() + "' is not a number (a wisp profile is numbers in [0, 1])",
                      {.line = line});
      if (!std::isfinite(value) || value < 0 || value > 1)
        throw IoError(source, "wisp profile value " + shown() + " is not in [0, 1]", {.line = line});
      if (values.size() == kMaxCurveSamples)
        throw IoError(source, "more than " + std::to_string(kMaxCurveSamples) + " wisp profile values",
                      {.line = line});
      values.push_back(float(value));
    }
    if (end == text.size()) break;
    pos = end + 1;
    ++line;
  }
  if (values.size() < 2)
    throw IoError(source, "a wisp profile needs at least 2 values (the profile at x = 0 and x = 1), got " +
                              std::to_string(values.size()));
  return values;
}

std::vector<float> read_wisp_profile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string(), "cannot open the wisp profile file");
  // 100000 values of a few dozen characters each, with comments: far below this.
  constexpr std::streamoff kMaxBytes = 64ll << 20;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError(path.string(), "cannot read the wisp profile file");
  if (size > kMaxBytes) throw IoError(path.string(), "is larger than 64 MiB: not a wisp profile");
  in.seekg(0, std::ios::beg);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(text.data(), size)) throw IoError(path.string(), "cannot read the wisp profile file");
  return parse_wisp_profile(text, path.string());
}

std::vector<char> thin_faces(const TriMesh& mesh, double min_wall) {
  const RayCaster caster(mesh);
  const auto [lo, hi] = mesh.bounds();
  const float t_min = float(1e-6 * (hi - lo).cast<double>().norm());
  std::vector<char> thin(mesh.num_faces(), 0);
  parallel_for(0, mesh.num_faces(), [&](std::size_t f) {
    const Vec3f n = mesh.face_normal(f);
    if (!(n.squaredNorm() > 0.f)) return;
    const Face& t = mesh.faces[f];
    const Vec3f c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.f;
    thin[f] = caster.intersect(c, -n.normalized(), t_min, float(min_wall), std::uint32_t(f)).has_value();
  }, 256);
  return thin;
}

}  // namespace hairfab
