// Procedural hairstyle generator (see the header for the model).
//
// Growth integrates the droop ODE d(theta)/ds = -G(s) sin(theta) for the
// angle theta between the growth direction and gravity in closed form,
// tan(theta'/2) = tan(theta/2) exp(-G h), so any step length is stable.
// Style offsets use a rotation-minimizing (parallel transport) frame along
// the centreline (Bishop, "There is more than one way to frame a curve",
// 1975), so waves and curls do not twist with the curve's Frenet frame.
#include "hairfab/strands/hairstyle_generator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/spatial/point_index.h"
#include "hairfab/util/check.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/progress.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kBendLength = 2.5f;       // cm of strand over which full gravity turns it by ~1 rad
constexpr float kRootStiffLength = 1.0f;  // cm: the root region resists bending
constexpr float kStyleRamp = 1.5f;        // cm over which waves, curls and frizz fade in
constexpr float kStyleVariation = 0.2f;   // per-strand relative variation of wave/curl size
constexpr float kClumpExponent = 0.8f;    // clump weight profile t^kClumpExponent
constexpr float kFlowJitter = 0.35f;      // rad, spread of the combing direction
constexpr float kMinClearance = 1e-3f;    // cm, projection target when head_margin is 0
constexpr float kBoundTolerance = 1e-4f;  // cm, slack for skipping queries by the Lipschitz bound
constexpr int kMaxProjections = 8;
// Collision resolution: share of a strand's deflection by the head
// recovered per point, at most kReturnLimit times the styled segment length.
constexpr float kReturnRate = 0.25f;
constexpr float kReturnLimit = 0.5f;
// Clumping acts between strands that run close together: the pull towards
// the guide is weighted by exp(-(d / R)^2), d the distance between the two
// centrelines at that point and R = kClumpReach * length. Without it a strand
// whose guide went the other way (a parting: guide and strand roots 1 cm
// apart, tips 15-25 cm apart) was dragged through the head. The Gaussian
// keeps the pull's change per point within the clump weight times the
// change of d (|d (d e^(-d^2/R^2))/dd| <= 1), so it adds no kinks, and the
// pull itself within 0.43 R times the clump weight.
constexpr float kClumpReach = 0.4f;
constexpr std::uint64_t kRootSalt = 0x726f6f74735f5f31ull;
constexpr std::uint64_t kGuideRootSalt = 0x6775696465727431ull;
constexpr std::uint64_t kGuideSalt = 0x6775696465733031ull;
// count * points_per_strand at most (600 MB of points).
constexpr std::size_t kMaxTotalPoints = 50'000'000;

const HairStyle kStyles[] = {HairStyle::kStraight, HairStyle::kWavy, HairStyle::kCurly,
                             HairStyle::kLong, HairStyle::kShort};

Vec3f any_perpendicular(const Vec3f& t) {
  const Vec3f axis = std::abs(t.x()) < 0.6f   ? Vec3f::UnitX()
                     : std::abs(t.y()) < 0.6f ? Vec3f::UnitY()
                                              : Vec3f::UnitZ();
  return (axis - axis.dot(t) * t).normalized();
}

float smoothstep(float edge, float x) {
  if (edge <= 0) return 1.f;
  const float t = std::clamp(x / edge, 0.f, 1.f);
  return t * t * (3.f - 2.f * t);
}

// Keeps strand points out of the head. With an exact distance the last
// query bounds the next: sdf(q) >= sdf(p) - |q - p|, so most queries away
// from the head are skipped.
class Clearance {
 public:
  Clearance(const HeadModel& head, float margin)
      : head_(head),
        exact_(head.is_exact_distance()),
        margin_(margin),
        target_(std::max(margin, kMinClearance)) {}

  void reset(float distance) { bound_ = distance; }

  struct Result {
    bool projected = false;
    bool failed = false;  // still inside after projecting (broken distance field)
    Vec3f gradient = Vec3f::Zero();
  };

  // p moved by `moved` since the last call; when it is closer to the head
  // than `threshold`, it is projected out to the clearance target.
  Result keep_out(Vec3f& p, float moved, float threshold) {
    Result r;
    if (exact_ && bound_ - moved > threshold + kBoundTolerance) {
      bound_ -= moved;
      return r;
    }
    // An exact (mesh) distance yields the gradient from the same query; an
    // analytic one only pays for it near the head.
    bool have_gradient = exact_;
    float d = exact_ ? head_.signed_distance(p, r.gradient) : head_.signed_distance(p);
    if (d >= threshold) {
      bound_ = d;
      return r;
    }
    r.projected = true;
    for (int it = 0; it < kMaxProjections && d < target_; ++it) {
      if (!have_gradient) head_.signed_distance(p, r.gradient);
      p += (target_ - d) * r.gradient;
      d = head_.signed_distance(p, r.gradient);
      have_gradient = true;
    }
    r.failed = d < 0;
    bound_ = d;
    return r;
  }

  float margin() const { return margin_; }

 private:
  const HeadModel& head_;
  bool exact_;
  float margin_, target_;
  float bound_ = 0;
};

// Rotates unit dir towards unit `down` by the exact solution of the droop
// ODE over a step with G h = decay.
Vec3f droop(const Vec3f& dir, const Vec3f& down, float decay) {
  const float c = std::clamp(dir.dot(down), -1.f, 1.f);
  Vec3f perp = dir - c * down;
  const float len = perp.norm();  // sin(theta)
  if (len < 1e-6f) return dir;    // along gravity (or exactly against it): no torque
  perp /= len;
  // tan(theta/2) from whichever half-angle formula is well conditioned.
  const float tan_half = c >= 0 ? len / (1.f + c) : (1.f - c) / len;
  const float t = tan_half * std::exp(-decay), t2 = t * t;
  const float cos_next = (1.f - t2) / (1.f + t2), sin_next = 2.f * t / (1.f + t2);
  return (cos_next * down + sin_next * perp).normalized();
}

struct GrowParams {
  float gravity, root_tilt, margin;
};

// Grows the centreline of one strand: out.size() points from the root,
// consecutive points `step` apart (before projections).
void grow_centreline(const HeadModel& head, const ScalpSample& root, float length,
                     const GrowParams& gp, Rng& rng, std::span<Vec3f> out) {
  const std::size_t n = out.size();
  const float step = length / static_cast<float>(n - 1);
  Vec3f p = push_outside(head, root.position);
  Vec3f normal = root.normal;
  if (!(normal.norm() > 0.5f) || !normal.allFinite()) normal = head.gradient(p);
  normal.normalize();
  // Combing direction: the scalp tangent closest to "back and a little
  // down", so hair leaves the forehead upwards and over the crown (the face
  // stays free), runs back along the sides and down at the back; jittered.
  const Vec3f flow_ref = Vec3f(0.f, -0.2f, -1.f).normalized();
  Vec3f flow = flow_ref - flow_ref.dot(normal) * normal;
  if (flow.norm() < 1e-3f) flow = any_perpendicular(normal);
  flow.normalize();
  const Vec3f side = normal.cross(flow);
  const float beta = kFlowJitter * static_cast<float>(rng.normal());
  const float tilt = gp.root_tilt * static_cast<float>(rng.uniform(0.8, 1.2));
  const Vec3f comb = std::cos(beta) * flow + std::sin(beta) * side;
  Vec3f dir = (normal + tilt * comb).normalized();

  const Vec3f down(0.f, -1.f, 0.f);
  Clearance clearance(head, gp.margin);
  clearance.reset(head.signed_distance(p));
  out[0] = p;
  float s = 0;
  for (std::size_t k = 1; k < n; ++k) {
    s += step;
    const float g = gp.gravity / kBendLength * (1.f - std::exp(-s / kRootStiffLength));
    dir = droop(dir, down, g * step);
    Vec3f q = out[k - 1] + step * dir;
    const auto r = clearance.keep_out(q, step, gp.margin);
    if (r.failed) {
      q = out[k - 1];
      clearance.reset(std::max(head.signed_distance(q), 0.f));
    }
    if (r.projected) {
      // Slide along the head instead of into it.
      const float inward = dir.dot(r.gradient);
      if (inward < 0) dir -= inward * r.gradient;
      dir = dir.norm() > 1e-4f ? Vec3f(dir.normalized()) : r.gradient;
    }
    out[k] = q;
  }
}

// Adds waves and curls about the centreline pts (in place).
void add_waves_and_curls(std::span<Vec3f> pts, const StyleParameters& sp, Rng& rng) {
  const std::size_t n = pts.size();
  const float size = 1.f + kStyleVariation * static_cast<float>(rng.uniform(-1.0, 1.0));
  const float wave_phase = static_cast<float>(2 * kPi * rng.uniform());
  const float curl_phase = static_cast<float>(2 * kPi * rng.uniform());
  const float frame_angle = static_cast<float>(2 * kPi * rng.uniform());
  const float wave = sp.wave_amplitude * size, curl = sp.curl_radius * size;
  if (n < 2 || (wave <= 0 && curl <= 0)) return;
  std::vector<Vec3f> offsets(n, Vec3f::Zero());
  auto tangent = [&](std::size_t k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : n - 1;
    Vec3f t = pts[b] - pts[a];
    return t.norm() > 1e-9f ? Vec3f(t.normalized()) : Vec3f::Zero();
  };
  Vec3f t = tangent(0);
  if (t.isZero()) t = Vec3f::UnitY();
  Vec3f nrm = any_perpendicular(t);
  nrm = std::cos(frame_angle) * nrm + std::sin(frame_angle) * t.cross(nrm);
  float s = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      s += (pts[k] - pts[k - 1]).norm();
      const Vec3f tk = tangent(k);
      if (!tk.isZero()) {
        // Parallel transport by projection (adequate for smooth centrelines).
        Vec3f m = nrm - nrm.dot(tk) * tk;
        if (m.norm() > 1e-6f)
          nrm = m.normalized();
        else
          nrm = any_perpendicular(tk);
        t = tk;
      }
    }
    const Vec3f bin = t.cross(nrm);
    const float ramp = smoothstep(kStyleRamp, s);
    Vec3f off = Vec3f::Zero();
    if (wave > 0)
      off += wave * std::sin(static_cast<float>(2 * kPi) * s / sp.wave_length + wave_phase) * nrm;
    if (curl > 0) {
      const float a = static_cast<float>(2 * kPi) * sp.curl_frequency * s / 10.f + curl_phase;
      off += curl * (std::cos(a) * nrm + std::sin(a) * bin);
    }
    offsets[k] = ramp * off;
  }
  for (std::size_t k = 0; k < n; ++k) pts[k] += offsets[k];
}

// Final pass, point by point from the root: point k starts from resolved
// point k-1 plus the styled segment k-1 -> k (plus, once a projection has
// deflected the strand, a bounded pull back towards the styled position) and
// is projected out when closer than margin/2. Projecting each styled point
// on its own jumped across the head wherever a style offset had put points
// deep inside (the nearest surface point is discontinuous there: 17 cm
// segments); starting from a point at most one bounded segment from the
// last resolved one keeps every projection, and so every segment, short
// (about |styled segment| * (1 + kReturnLimit) + margin at most), so the
// strand slides along the head where its styled shape would enter it.
void resolve_collisions(const HeadModel& head, float margin, std::span<Vec3f> pts) {
  Clearance clearance(head, margin);
  Vec3f styled_prev = pts[0];
  pts[0] = push_outside(head, pts[0]);
  clearance.reset(head.signed_distance(pts[0]));
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const Vec3f styled = pts[k];
    const Vec3f segment = styled - styled_prev;
    const Vec3f lag = styled_prev - pts[k - 1];  // deflection so far
    Vec3f q = styled;                            // undeflected so far: the styled point
    if (!lag.isZero()) {
      Vec3f back = kReturnRate * lag;
      const float limit = kReturnLimit * segment.norm(), len = back.norm();
      if (len > limit) back *= limit / len;
      q = pts[k - 1] + segment + back;
    }
    const auto r = clearance.keep_out(q, (q - pts[k - 1]).norm(), 0.5f * margin);
    if (r.failed) {
      q = pts[k - 1];
      clearance.reset(std::max(head.signed_distance(q), 0.f));
    }
    styled_prev = styled;
    pts[k] = q;
  }
}

}  // namespace

// --- styles and options ---------------------------------------------------------

std::string_view hair_style_name(HairStyle style) { return enum_name(style); }

std::optional<HairStyle> parse_hair_style(std::string_view name) {
  return parse_enum<HairStyle>(name);
}

std::span<const HairStyle> all_hair_styles() {
  return kStyles;
}

StyleParameters style_preset(HairStyle style) {
  StyleParameters p;  // straight
  switch (style) {
    case HairStyle::kStraight:
      break;
    case HairStyle::kWavy:
      p.length = 28.f;
      p.wave_amplitude = 0.8f;
      p.wave_length = 6.f;
      p.frizz = 0.03f;
      p.clumping = 0.4f;
      break;
    case HairStyle::kCurly:
      p.length = 20.f;
      p.gravity = 0.7f;
      p.curl_radius = 0.7f;
      p.curl_frequency = 3.f;
      p.frizz = 0.04f;
      p.clumping = 0.6f;
      break;
    case HairStyle::kLong:
      p.length = 45.f;
      p.gravity = 1.f;
      p.wave_amplitude = 0.15f;
      p.wave_length = 10.f;
      break;
    case HairStyle::kShort:
      p.length = 5.f;
      p.gravity = 0.4f;
      p.frizz = 0.01f;
      p.clumping = 0.1f;
      break;
  }
  return p;
}

StyleParameters HairstyleOptions::style_parameters() const {
  StyleParameters p = style_preset(style);
  if (length) p.length = *length;
  if (gravity) p.gravity = *gravity;
  if (wave_amplitude) p.wave_amplitude = *wave_amplitude;
  if (wave_length) p.wave_length = *wave_length;
  if (curl_radius) p.curl_radius = *curl_radius;
  if (curl_frequency) p.curl_frequency = *curl_frequency;
  if (frizz) p.frizz = *frizz;
  if (clumping) p.clumping = *clumping;
  return p;
}

void HairstyleOptions::validate() const {
  validate_fields(*this, "hairstyle");
  if (count * points_per_strand > kMaxTotalPoints)
    throw InvalidArgument("hairstyle.count",
                          "times points_per_strand must be at most " +
                              std::to_string(kMaxTotalPoints) + ", got " +
                              std::to_string(count * points_per_strand),
                          InvalidArgument::kSentence);
}

// --- generation -----------------------------------------------------------------

Strands generate_hairstyle(const HairstyleOptions& options, const HeadModel& head) {
  options.validate();
  const StyleParameters sp = options.style_parameters();
  const std::size_t count = options.count, n = options.points_per_strand;
  const GrowParams gp{sp.gravity, options.root_tilt, options.head_margin};

  // Clump guides: own roots and streams, grown and styled like strands.
  const std::size_t num_guides = sp.clumping > 0 ? std::min(options.num_clumps, count) : 0;
  const std::vector<ScalpSample> guide_roots =
      head.sample_scalp(num_guides, options.seed ^ kGuideRootSalt);
  // Styled guides and their centrelines (the clump weight's distance).
  std::vector<Vec3f> guides(num_guides * n), guide_centrelines(num_guides * n);
  parallel_for(
      0, num_guides,
      [&](std::size_t c) {
        Rng rng = Rng::for_item(options.seed ^ kGuideSalt, c);
        const float length = sp.length * (1.f + options.length_variation *
                                                    static_cast<float>(rng.uniform(-1.0, 1.0)));
        std::span<Vec3f> g(guides.data() + c * n, n);
        grow_centreline(head, guide_roots[c], length, gp, rng, g);
        std::copy(g.begin(), g.end(), guide_centrelines.begin() + c * n);
        add_waves_and_curls(g, sp, rng);
      },
      8);
  // -1 / R^2 of the clump distance falloff (see kClumpReach).
  const float clump_falloff = -1.f / std::pow(kClumpReach * sp.length, 2.f);
  // Each strand follows the guide whose root is nearest to its own.
  std::optional<detail::PointIndex> guide_index;
  if (num_guides > 0) {
    std::vector<Vec3f> positions(num_guides);
    for (std::size_t c = 0; c < num_guides; ++c) positions[c] = guide_roots[c].position;
    guide_index.emplace(std::move(positions));
  }

  const std::vector<ScalpSample> roots = head.sample_scalp(count, options.seed ^ kRootSalt);
  HAIRFAB_CHECK(roots.size() == count);

  Strands out;
  out.unit = LengthUnit::kCentimeter;
  out.points.resize(count * n);
  out.offsets.resize(count + 1);
  for (std::size_t s = 0; s <= count; ++s) out.offsets[s] = static_cast<std::uint32_t>(s * n);
  out.thickness.assign(count * n, options.thickness);
  if (options.color) out.colors.resize(count * n);
  out.root_uv.resize(count);

  // Clump pull by point index: 0 at the root, sp.clumping at the tip.
  std::vector<float> clump_weight(n);
  for (std::size_t k = 0; k < n; ++k)
    clump_weight[k] =
        sp.clumping * std::pow(static_cast<float>(k) / static_cast<float>(n - 1), kClumpExponent);

  Progress progress("generate", count);
  parallel_for(
      0, count,
      [&](std::size_t s) {
        Rng rng = Rng::for_item(options.seed, s);
        const float length = sp.length * (1.f + options.length_variation *
                                                    static_cast<float>(rng.uniform(-1.0, 1.0)));
        std::span<Vec3f> pts(out.points.data() + s * n, n);
        grow_centreline(head, roots[s], length, gp, rng, pts);
        if (guide_index) {
          const std::size_t guide = guide_index->nearest(roots[s].position);
          const Vec3f* g = guides.data() + guide * n;
          const Vec3f* gc = guide_centrelines.data() + guide * n;
          // Weights from the centrelines, before the style moves pts.
          std::vector<float> weight(n);
          for (std::size_t k = 0; k < n; ++k)
            weight[k] = clump_weight[k] * std::exp(clump_falloff * (gc[k] - pts[k]).squaredNorm());
          add_waves_and_curls(pts, sp, rng);
          for (std::size_t k = 1; k < n; ++k) pts[k] += weight[k] * (g[k] - pts[k]);
        } else {
          add_waves_and_curls(pts, sp, rng);
        }
        if (sp.frizz > 0) {
          // Uniform per axis in [-frizz, frizz]: RMS length of the jitter = frizz.
          float arc = 0;
          for (std::size_t k = 1; k < n; ++k) {
            arc += length / static_cast<float>(n - 1);
            const Vec3f jitter(static_cast<float>(rng.uniform(-1.0, 1.0)),
                               static_cast<float>(rng.uniform(-1.0, 1.0)),
                               static_cast<float>(rng.uniform(-1.0, 1.0)));
            pts[k] += sp.frizz * smoothstep(kStyleRamp, arc) * jitter;
          }
        }
        resolve_collisions(head, options.head_margin, pts);
        if (options.color) {
          const float f =
              1.f + options.color_variation * static_cast<float>(rng.uniform(-1.0, 1.0));
          const Vec3f c = (*options.color * f).cwiseMax(0.f).cwiseMin(1.f);
          std::fill(out.colors.begin() + s * n, out.colors.begin() + (s + 1) * n, c);
        }
        out.root_uv[s] = roots[s].uv;
        progress.advance();
      },
      16);
  progress.finish();
  return out;
}

Strands generate_hairstyle(const HairstyleOptions& options, const TriMesh& head,
                           const MeshHeadOptions& head_options) {
  options.validate();  // before the (costlier) head set-up
  const MeshHead mesh_head(head, head_options);
  return generate_hairstyle(options, mesh_head);
}

}  // namespace hairfab
