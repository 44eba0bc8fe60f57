// Calibration into the canonical frame (+y up, +z front); see calibration.h.
#include "hairfab/printable/calibration.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/strands/transform.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

constexpr std::array<const char*, 6> kAxisNames = {"+x", "-x", "+y", "-y", "+z", "-z"};

// Index into kAxisNames (axis = index / 2, negative = index % 2), or nullopt.
std::optional<int> parse_axis(const std::string& name) {
  for (int i = 0; i < 6; ++i)
    if (name == kAxisNames[i]) return i;
  return std::nullopt;
}

Vec3d axis_vector(int index) {
  Vec3d v = Vec3d::Zero();
  v[index / 2] = index % 2 ? -1.0 : 1.0;
  return v;
}

// The signed axis nearest to d among the axes not equal to `exclude_axis`
// (0..2, or -1 for none): largest |d_k|, sign of d_k. Ties go to the lower
// axis, a zero vector to +x (or the first allowed axis).
int snap_to_axis(const Vec3d& d, int exclude_axis = -1) {
  int best = -1;
  double best_abs = -1;
  for (int k = 0; k < 3; ++k) {
    if (k == exclude_axis) continue;
    if (std::abs(d[k]) > best_abs) {
      best_abs = std::abs(d[k]);
      best = k;
    }
  }
  return 2 * best + (d[best] < 0 ? 1 : 0);
}

struct Cues {
  std::vector<Vec3d> roots;  // roots of the non-degenerate strands
  Vec3d root_mean = Vec3d::Zero();
  Vec3d root_to_tip = Vec3d::Zero();  // mean of tip - root
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity());  // all points' bounds
  Vec3d hi = -lo;
};

Cues gather(const Strands& strands) {
  Cues c;
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    if (pts.size() < 2) continue;
    bool finite = true;
    double length = 0;
    for (std::size_t i = 0; i < pts.size() && finite; ++i) {
      finite = pts[i].allFinite();
      if (finite && i > 0) length += (pts[i] - pts[i - 1]).cast<double>().norm();
    }
    if (!finite || !(length > 0)) continue;
    c.roots.push_back(pts[0].cast<double>());
    c.root_mean += pts[0].cast<double>();
    c.root_to_tip += (pts.back() - pts[0]).cast<double>();
    for (const Vec3f& p : pts) {
      c.lo = c.lo.cwiseMin(p.cast<double>());
      c.hi = c.hi.cwiseMax(p.cast<double>());
    }
  }
  if (!c.roots.empty()) {
    c.root_mean /= static_cast<double>(c.roots.size());
    c.root_to_tip /= static_cast<double>(c.roots.size());
  }
  return c;
}

// Algebraic least-squares sphere through the roots: |p|^2 = 2 c.p + d, in
// coordinates centred on the roots' mean for conditioning. nullopt unless
// the roots look like a scalp cap: they determine a sphere (not all on a
// plane or a line), lie on it (RMS residual below 10% of the radius) and
// are off-centre (their mean at least 10% of the radius from the centre;
// roots all over a sphere have no "up").
std::optional<Vec3d> fit_scalp_sphere(const Cues& c) {
  double scale2 = 0;
  for (const Vec3d& r : c.roots) scale2 += (r - c.root_mean).squaredNorm();
  scale2 /= static_cast<double>(c.roots.size());
  if (!(scale2 > 0)) return std::nullopt;
  const double scale = std::sqrt(scale2);
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  for (const Vec3d& r : c.roots) {
    const Vec3d p = (r - c.root_mean) / scale;
    const Eigen::Vector4d row(2 * p.x(), 2 * p.y(), 2 * p.z(), 1.0);
    ata += row * row.transpose();
    atb += row * p.squaredNorm();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(ata);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(lo > 1e-6 * hi)) return std::nullopt;
  const Eigen::Vector4d x = ata.ldlt().solve(atb);
  const Vec3d centre = x.head<3>();
  const double radius2 = x[3] + centre.squaredNorm();
  if (!centre.allFinite() || !(radius2 > 0)) return std::nullopt;
  const double radius = std::sqrt(radius2);
  double residual2 = 0;
  for (const Vec3d& r : c.roots) {
    const double e = ((r - c.root_mean) / scale - centre).norm() - radius;
    residual2 += e * e;
  }
  const double rms = std::sqrt(residual2 / static_cast<double>(c.roots.size()));
  if (!(rms < 0.1 * radius) || !(centre.norm() > 0.1 * radius)) return std::nullopt;
  return c.root_mean + scale * centre;
}

// Up (unnormalised), from the first cue that applies:
//  1. Ground: assets placed in a scene (TressFX, film) stand on the ground
//     plane through the origin, so all points lie on one side of it along
//     up while the two horizontal ranges straddle 0.
//  2. Scalp cap: from the centre of the sphere fitted to the roots to the
//     roots' mean.
//  3. Gravity: strands hang from their roots, so tips are below on average.
Vec3d detect_up(const Cues& c, const std::optional<Vec3d>& centre, int exclude_axis) {
  int ground = -1, straddling = 0;
  for (int k = 0; k < 3; ++k) {
    if (c.lo[k] <= 0 && c.hi[k] >= 0)
      ++straddling;
    else if (k != exclude_axis)
      ground = k;
  }
  if (ground >= 0 && straddling == 2) {
    Vec3d up = Vec3d::Zero();
    up[ground] = c.lo[ground] > 0 ? 1.0 : -1.0;
    return up;
  }
  if (centre) return c.root_mean - *centre;
  return -c.root_to_tip;
}

// Front (unnormalised; its component along up is ignored by the snapping).
// The face has no roots, so the scalp's edge is higher at the forehead than
// at the nape: the horizontal root coordinates correlate with the height
// along up, positively towards the front. When that says nothing (a
// symmetric cap), the roots' mean is displaced away from the face, behind
// the fitted sphere's centre.
Vec3d detect_front(const Cues& c, const std::optional<Vec3d>& centre, const Vec3d& up) {
  Vec3d tilt = Vec3d::Zero();
  double spread = 0;
  for (const Vec3d& r : c.roots) {
    const Vec3d d = r - c.root_mean;
    const double h = d.dot(up);
    tilt += (d - h * up) * h;
    spread += d.squaredNorm();
  }
  if (tilt.norm() > 1e-3 * spread) return tilt;
  if (centre) return *centre - c.root_mean;
  return tilt;
}

}  // namespace

void CalibrationOptions::validate(const std::string& path) const {
  validate_fields(*this, path);
  std::optional<int> u, f;
  if (!up.empty()) {
    u = parse_axis(up);
    if (!u) throw InvalidArgument(path + ".up", "'" + up + "' is not one of +x, -x, +y, -y, +z, -z");
  }
  if (!front.empty()) {
    f = parse_axis(front);
    if (!f)
      throw InvalidArgument(path + ".front", "'" + front + "' is not one of +x, -x, +y, -y, +z, -z");
  }
  if (u && f && *u / 2 == *f / 2)
    throw InvalidArgument(path + ".front", "'" + front + "' is not perpendicular to up '" + up + "'");
}

Calibration calibrate(const Strands& strands, const CalibrationOptions& options) {
  options.validate();
  // Axis indices into kAxisNames; -1 = not given.
  int up = options.up.empty() ? -1 : *parse_axis(options.up);
  int front = options.front.empty() ? -1 : *parse_axis(options.front);
  Calibration result;

  if (options.assume_canonical) {
    if (up < 0) up = (front >= 0 && front / 2 == 1) ? 4 : 2;  // +y, or +z when front is along y
    // The canonical front +z unless up is along z; then z-up files mostly
    // face -y (Blender, 3ds Max), or +y when upside down.
    if (front < 0) front = up / 2 != 2 ? 4 : (up == 4 ? 3 : 2);
  } else if (up < 0 || front < 0) {
    const Cues cues = gather(strands);
    if (cues.roots.size() < 4)
      throw InvalidData(
          "strands: calibration needs at least 4 strands with two distinct points, got " +
          std::to_string(cues.roots.size()));
    const std::optional<Vec3d> centre = fit_scalp_sphere(cues);
    const int exclude = front >= 0 ? front / 2 : -1;
    if (up < 0) up = snap_to_axis(detect_up(cues, centre, exclude), exclude);
    if (front < 0) front = snap_to_axis(detect_front(cues, centre, axis_vector(up)), up / 2);
    result.detected = true;
  }

  const Vec3d u = axis_vector(up), f = axis_vector(front);
  const Vec3d r = u.cross(f);  // canonical +x = y cross z
  Eigen::Matrix3d rot;
  rot.row(0) = r.transpose();
  rot.row(1) = u.transpose();
  rot.row(2) = f.transpose();
  result.rotation = rot.cast<float>();
  result.up = kAxisNames[up];
  result.front = kAxisNames[front];
  return result;
}

Strands rotate_strands(const Strands& strands, const Eigen::Matrix3f& rotation) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation.cast<double>();
  return transform_strands(strands, m);
}

}  // namespace hairfab
