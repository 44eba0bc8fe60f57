// Strands grown from the scalp along the reconstructed orientation field
// (the algorithm is in the header comment).
#include "hairfab/mvs/grow_strands.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <string>

#include <Eigen/Eigenvalues>

#include "hairfab/spatial/point_index.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

// The options in the points' unit.
struct Lengths {
  float step, search_radius, seed_distance, stop_distance, max_length, root_length, head_margin;
  float pull_per_step;  // fraction of the depth under the surface removed per step
  float cos_max_turn;
  int max_steps;
};

// What the field says at a point.
struct FieldSample {
  bool ok = false;            // a coherent direction exists
  float nearest = 0;          // distance to the nearest point
  Vec3f direction = Vec3f::Zero();  // unit, sign-aligned with the reference
  Vec3f position = Vec3f::Zero();   // weighted mean position of the neighbours
  Vec3f normal = Vec3f::Zero();     // weighted mean normal (not normalised; zero when unknown)
};

class Field {
 public:
  Field(const std::vector<HairPoint>& points, float search_radius)
      : index_(positions(points)), radius_(search_radius) {
    weight_.resize(points.size());
    direction_.resize(points.size());
    normal_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const HairPoint& p = points[i];
      const float len = p.direction.allFinite() ? p.direction.norm() : 0.f;
      // A point without a usable direction is hair for the distances, not
      // for the field. Zero confidence still counts a little: fusion has
      // already dropped the ambiguous points, and an all-zero neighbourhood
      // would otherwise have no direction at all.
      const float c = std::isfinite(p.confidence) ? std::clamp(p.confidence, 0.f, 1.f) : 0.f;
      weight_[i] = len > 1e-12f ? std::max(c, 0.01f) : 0.f;
      direction_[i] = len > 1e-12f ? Vec3f(p.direction / len) : Vec3f::Zero();
      const float nl = p.normal.allFinite() ? p.normal.norm() : 0.f;
      normal_[i] = nl > 1e-12f ? Vec3f(p.normal / nl) : Vec3f::Zero();
    }
  }

  float nearest(const Vec3f& x) const { return index_.distance(x); }

  // The sign-aligned weighted mean direction near x (header comment). A zero
  // reference: aligned with the neighbourhood's principal direction (the
  // dominant eigenvector of sum w d d^T, which needs no sign), for a root,
  // where no previous direction exists and the head normal is often
  // perpendicular to the hair.
  FieldSample sample(const Vec3f& x, Vec3f reference) const {
    FieldSample s;
    index_.nearest(x, &s.nearest);
    if (reference.isZero()) {
      Eigen::Matrix3f tensor = Eigen::Matrix3f::Zero();
      index_.for_each_within(x, s.nearest + radius_, [&](std::uint32_t i, float d) {
        const float t = std::clamp((d - s.nearest) / radius_, 0.f, 1.f);
        tensor += weight_[i] * (1.f - t * t) * (1.f - t * t) * direction_[i] * direction_[i].transpose();
      });
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(tensor);
      reference = eig.eigenvectors().col(2);
      if (eig.info() != Eigen::Success || !reference.allFinite()) return s;
    }
    Vec3f sum_d = Vec3f::Zero(), sum_p = Vec3f::Zero(), sum_n = Vec3f::Zero();
    float sum_w = 0.f, sum_pw = 0.f;
    const float d0 = s.nearest, inv_r = 1.f / radius_;
    const auto& pts = index_.points();
    index_.for_each_within(x, d0 + radius_, [&](std::uint32_t i, float d) {
      const float t = std::clamp((d - d0) * inv_r, 0.f, 1.f);
      const float k = (1.f - t * t) * (1.f - t * t);
      // Every point within the shell places the surface; those with a
      // direction also orient it.
      sum_p += k * pts[i];
      sum_n += k * normal_[i];
      sum_pw += k;
      const float w = weight_[i] * k;
      if (w <= 0.f) return;
      const Vec3f& di = direction_[i];
      sum_d += di.dot(reference) < 0.f ? Vec3f(-w * di) : Vec3f(w * di);
      sum_w += w;
    });
    if (sum_pw > 0.f) {
      s.position = sum_p / sum_pw;
      s.normal = sum_n / sum_pw;
    } else {
      s.position = x;
    }
    // Coherence |mean| in [0, 1]: below 0.2 the aligned directions mostly
    // cancel (a whorl, crossing strands): no usable tangent.
    if (sum_w > 0.f) {
      const Vec3f mean = sum_d / sum_w;
      const float n = mean.norm();
      if (n >= 0.2f && mean.allFinite()) {
        s.direction = mean / n;
        s.ok = true;
      }
    }
    return s;
  }

 private:
  static std::vector<Vec3f> positions(const std::vector<HairPoint>& points) {
    std::vector<Vec3f> out;
    out.reserve(points.size());
    for (const HairPoint& p : points) out.push_back(p.position);
    return out;
  }
  detail::PointIndex index_;
  float radius_;
  std::vector<float> weight_;
  std::vector<Vec3f> direction_, normal_;
};

struct Grown {
  std::vector<Vec3f> points;
  double length = 0;
};

// One strand from a root (on the head, unit outward normal), with the field's
// sign first aligned with sign_reference.
Grown grow_one(const Field& field, const MeshHead& head, const Lengths& L, const Vec3f& root,
               const Vec3f& normal, const Vec3f& sign_reference) {
  Grown g;
  g.points.reserve(static_cast<std::size_t>(std::min(L.max_steps + 1, 512)));
  g.points.push_back(root);
  Vec3f x = root + L.head_margin * normal;
  Vec3f field_dir = sign_reference;
  double s = 0;  // arc length so far
  float closest = std::numeric_limits<float>::infinity();
  // Left the hair? (A root under the surface may stay as deep as it was.)
  const auto left_hair = [&](float nearest) {
    return nearest > std::max(L.stop_distance, closest + 0.25f * L.stop_distance);
  };
  // Drops the last point, which lies outside the hair.
  const auto drop_last = [&] {
    s -= (g.points.back() - g.points[g.points.size() - 2]).norm();
    g.points.pop_back();
  };
  // Head distance at a known point: the head distance is exact
  // (1-Lipschitz), so it is re-queried only when the strand may be within
  // the margin.
  Vec3f head_known_at = x;
  float head_known = head.signed_distance(x);
  bool first = true;
  const auto blend = [&](double arc, const Vec3f& f) -> Vec3f {
    // From the head normal at the root to the field over root_length
    // (linear weights; the root leaves the head before lying along it).
    if (L.root_length <= 0.f) return f;
    const float t = static_cast<float>(std::min(1.0, arc / L.root_length));
    const Vec3f b = (1.f - t) * normal + t * f;
    const float n = b.norm();
    return n > 1e-6f ? Vec3f(b / n) : f;
  };
  bool checked = true;  // whether the last point was checked to lie in the hair
  for (int k = 0; k < L.max_steps; ++k) {
    const FieldSample f1 = field.sample(x, field_dir);
    // The distance check of the point added last is this sample's (one
    // nearest-point query less per step).
    checked = true;
    if (!first && left_hair(f1.nearest)) {
      drop_last();
      break;
    }
    closest = std::min(closest, f1.nearest);
    if (!f1.ok) break;
    const Vec3f v1 = blend(s, f1.direction);
    const Vec3f xm = x + 0.5f * L.step * v1;
    const FieldSample f2 = field.sample(xm, f1.direction);
    if (!f2.ok) break;
    // A sharp turn of the field (not of the root blend) ends the strand:
    // past it the field belongs to other hair.
    if (!first && f2.direction.dot(field_dir) < L.cos_max_turn) break;
    const Vec3f v2 = blend(s + 0.5 * L.step, f2.direction);
    Vec3f next = x + L.step * v2;
    // Pull towards the surface near the step's midpoint (its local plane).
    const float nn = f2.normal.norm();
    if (L.pull_per_step > 0.f && nn > 0.5f) {
      const Vec3f n = f2.normal / nn;
      const float h = n.dot(next - f2.position);  // height above the surface
      next -= (h > 0.f ? h : L.pull_per_step * h) * n;
    }
    // Keep off the head: push out along the gradient, slide along it.
    Vec3f dir = f2.direction;
    if (head_known - (next - head_known_at).norm() < 2.f * L.head_margin) {
      Vec3f grad;
      const float d = head.signed_distance(next, grad);
      if (d < L.head_margin) {
        next += (L.head_margin - d) * grad;
        const float into = dir.dot(grad);
        if (into < 0.f) {
          const Vec3f t = dir - into * grad;
          if (t.norm() > 1e-6f) dir = t.normalized();
        }
        head_known = head.signed_distance(next);
      } else {
        head_known = d;
      }
      head_known_at = next;
    }
    if (!next.allFinite()) break;
    s += (next - g.points.back()).norm();
    g.points.push_back(next);
    checked = false;
    x = next;
    field_dir = dir;
    first = false;
    if (s >= L.max_length) break;
  }
  if (!checked && left_hair(field.nearest(x))) drop_last();
  g.length = s;
  return g;
}

TriMesh head_in_unit(const TriMesh& head, LengthUnit unit) {
  TriMesh m;
  m.faces = head.faces;
  const float scale = head.unit != LengthUnit::kUnknown && unit != LengthUnit::kUnknown
                          ? static_cast<float>(unit_scale(head.unit, unit))
                          : 1.f;
  m.positions.reserve(head.positions.size());
  for (const Vec3f& p : head.positions) m.positions.push_back(scale * p);
  // kUnknown: MeshHead keeps the positions as they are (it would convert
  // a known unit to cm).
  m.unit = LengthUnit::kUnknown;
  return m;
}

}  // namespace

void GrowStrandsOptions::validate() const {
  validate_fields(*this, "grow_strands");
  if (max_length / step > 1e6)
    throw InvalidArgument("grow_strands.step",
                          "gives more than 1e6 steps per strand (max_length / step); raise step",
                          InvalidArgument::kSentence);
}

Strands grow_strands(const std::vector<HairPoint>& points, const TriMesh& head_mesh, LengthUnit unit,
                     const GrowStrandsOptions& options, GrowStrandsReport* report) {
  options.validate();
  if (points.empty()) throw InvalidData("grow_strands: no hair points");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].position.allFinite())
      throw InvalidData("grow_strands: hair point " + std::to_string(i) + " has a non-finite position");
  if (head_mesh.faces.empty()) throw InvalidData("grow_strands: the head mesh has no face");

  std::optional<MeshHead> head_storage;
  try {
    head_storage.emplace(head_in_unit(head_mesh, unit), options.scalp);
  } catch (const InvalidArgument& e) {
    // The scalp options were validated above: what is left is the mesh's
    // fault (no face passes the heuristic).
    throw InvalidData(std::string("grow_strands: head mesh: ") + e.what());
  }
  const MeshHead& head = *head_storage;
  const TriMesh& mesh = head.mesh();

  const auto [lo, hi] = mesh.bounds();
  const float size = (hi - lo).maxCoeff();
  if (!(size > 0.f) || !std::isfinite(size)) throw InvalidData("grow_strands: the head mesh is degenerate");
  Lengths L;
  L.step = static_cast<float>(options.step) * size;
  L.search_radius = static_cast<float>(options.search_radius) * size;
  L.seed_distance = static_cast<float>(options.seed_distance) * size;
  L.stop_distance = static_cast<float>(options.stop_distance) * size;
  L.max_length = static_cast<float>(options.max_length) * size;
  L.root_length = static_cast<float>(options.root_length) * size;
  L.head_margin = static_cast<float>(options.head_margin) * size;
  L.pull_per_step = options.pull_length > 0
                        ? static_cast<float>(1.0 - std::exp(-options.step / options.pull_length))
                        : 0.f;
  L.cos_max_turn = static_cast<float>(std::cos(options.max_turn_deg * M_PI / 180.0));
  L.max_steps = static_cast<int>(std::ceil(options.max_length / options.step)) + 1;

  const Field field(points, L.search_radius);

  // Seed faces: scalp faces with hair near their centroid.
  const auto& scalp = head.scalp_faces();
  std::vector<std::uint8_t> covered(mesh.num_faces(), 0);
  parallel_for(
      0, mesh.num_faces(),
      [&](std::size_t f) {
        if (!scalp[f]) return;
        const Face& t = mesh.faces[f];
        const Vec3f c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.f;
        covered[f] = field.nearest(c) <= L.seed_distance ? 1 : 0;
      },
      256);
  std::vector<std::uint32_t> selected;
  for (std::size_t f = 0; f < covered.size(); ++f)
    if (covered[f]) selected.push_back(static_cast<std::uint32_t>(f));
  const TriangleAreaSampler sampler(mesh.positions, mesh.faces, selected);
  if (sampler.empty())
    throw InvalidData("grow_strands: no scalp face of the head has a hair point within seed_distance (" +
                      std::to_string(L.seed_distance) +
                      "): is the head in the points' frame and unit, with +y up?");

  const std::size_t n = static_cast<std::size_t>(options.max_strands);
  std::vector<Grown> grown(n);
  std::vector<std::uint8_t> two_way(n, 0);
  const Vec3f down(0.f, -1.f, 0.f);
  parallel_for(
      0, n,
      [&](std::size_t i) {
        Rng rng = Rng::for_item(options.seed, i);
        const TriangleAreaSampler::Sample smp = sampler.stratified(i, n, rng);
        const Face& t = mesh.faces[smp.face];
        const Vec3f fn = mesh.face_normal(smp.face).normalized();
        Vec3f normal = smp.barycentric[0] * mesh.normals[t[0]] + smp.barycentric[1] * mesh.normals[t[1]] +
                       smp.barycentric[2] * mesh.normals[t[2]];
        normal = normal.norm() > 1e-6f && normal.dot(fn) > 0.f ? Vec3f(normal.normalized()) : fn;
        const Vec3f root = push_outside(head, smp.point);
        const FieldSample f0 = field.sample(root + L.head_margin * normal, Vec3f::Zero());
        if (!f0.ok) return;  // no coherent field at the root: no strand
        if (std::abs(f0.direction.dot(normal)) >= 0.5f) {
          grown[i] = grow_one(field, head, L, root, normal, normal);
          return;
        }
        // Tangent field: both ways, keep the one that ends lower, less a
        // quarter of its length (header comment).
        two_way[i] = 1;
        Grown a = grow_one(field, head, L, root, normal, f0.direction);
        Grown b = grow_one(field, head, L, root, normal, -f0.direction);
        const auto score = [&](const Grown& g) {
          return static_cast<double>(down.dot(g.points.back() - root)) - 0.25 * g.length;
        };
        grown[i] = score(b) > score(a) ? std::move(b) : std::move(a);
      },
      8);

  Strands out;
  out.unit = unit;
  GrowStrandsReport r;
  r.seeds = n;
  std::size_t total_points = 0;
  for (const Grown& g : grown)
    if (static_cast<int>(g.points.size()) >= options.min_points) total_points += g.points.size();
  out.reserve(n, total_points);
  double length_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r.two_way += two_way[i];
    if (static_cast<int>(grown[i].points.size()) < options.min_points) {
      ++r.dropped_short;
      continue;
    }
    out.add_strand(grown[i].points);
    length_sum += grown[i].length;
    ++r.grown;
  }
  r.mean_length = r.grown ? length_sum / static_cast<double>(r.grown) : 0.0;
  if (report) *report = r;
  return out;
}

}  // namespace hairfab
