#include "hairfab/mvs/depth_fusion.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

Eigen::Vector3d direction_from_views(const Eigen::Vector3d& x, const std::vector<FusionView>& views,
                                     double min_view_confidence, double* confidence) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  int votes = 0;
  for (const auto& v : views) {
    const Eigen::Vector3d pc = v.camera.world_to_camera(x);
    if (pc.z() <= 0) continue;
    const auto q = v.camera.project(x);
    if (!q || q->x() < 0 || q->y() < 0 || q->x() >= v.orientation.width || q->y() >= v.orientation.height) continue;
    float s[3];
    sample_bilinear(v.orientation, float(q->x() - 0.5), float(q->y() - 0.5), s);
    if (s[2] < 0.5f) continue;
    const double c = std::hypot(s[0], s[1]) / s[2];
    if (c < min_view_confidence) continue;
    const double theta = 0.5 * std::atan2(double(s[1]), double(s[0]));
    const Eigen::Vector2d step(std::cos(theta), -std::sin(theta));
    const Eigen::Vector3d a = v.camera.ray_direction(*q), b = v.camera.ray_direction(*q + step);
    const Eigen::Vector3d n = a.cross(b);
    if (n.norm() < 1e-12) continue;
    m += c * n.normalized() * n.normalized().transpose();
    ++votes;
  }
  *confidence = 0;
  if (votes < 2) return Eigen::Vector3d::UnitY();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const Eigen::Vector3d values = eig.eigenvalues();  // ascending
  // Gap between the plane normals' smallest spread and the next, relative
  // to the total: 0 when the planes coincide (no direction), 1 for two
  // perpendicular planes of equal weight.
  *confidence = values(2) > 0 ? std::clamp((values(1) - values(0)) / values(2), 0.0, 1.0) : 0.0;
  return eig.eigenvectors().col(0);
}

std::vector<HairPoint> fuse_depth_maps(const std::vector<FusionView>& views, const FusionOptions& options,
                                       FusionStats* stats) {
  validate_fields(options, "fusion");
  std::vector<HairPoint> all;
  FusionStats total;
  for (std::size_t r = 0; r < views.size(); ++r) {
    const auto& ref = views[r];
    if (ref.depth.empty()) continue;
    const int w = ref.depth.width, h = ref.depth.height;
    std::vector<std::vector<HairPoint>> rows(h);
    std::vector<FusionStats> row_stats(h);
    parallel_for(0, std::size_t(h), [&](std::size_t yy) {
      const int y = int(yy);
      auto lift = [&](int x, int yv) {
        return ref.camera.unproject(Eigen::Vector2d(x + 0.5, yv + 0.5), ref.depth.at(x, yv));
      };
      for (int x = 0; x < w; ++x) {
        const float z = ref.depth.at(x, y);
        if (z <= 0) continue;
        FusionStats& st = row_stats[y];
        ++st.candidates;
        const Eigen::Vector3d X = lift(x, y);
        int agree = 0, conflict = 0, covered = 0;
        for (std::size_t s = 0; s < views.size(); ++s) {
          if (s == r || views[s].depth.empty()) continue;
          const auto& other = views[s];
          const Eigen::Vector3d pc = other.camera.world_to_camera(X);
          if (pc.z() <= 0) continue;
          const auto q = other.camera.project(X);
          if (!q) continue;
          const int qx = int(q->x()), qy = int(q->y());
          if (qx < 0 || qy < 0 || qx >= other.depth.width || qy >= other.depth.height) continue;
          const float d = other.depth.at(qx, qy);
          if (d <= 0) continue;
          ++covered;
          const double tol = options.depth_tolerance * pc.z();
          if (std::abs(pc.z() - d) <= tol) ++agree;
          else if (pc.z() < d - tol) ++conflict;
        }
        const bool verified = agree >= options.min_agreeing && conflict <= agree;
        if (!verified && !(covered == 0 && options.keep_unverified)) {
          ++st.conflicting;
          continue;
        }
        if (covered == 0) ++st.unverified;
        double confidence = 0;
        const Eigen::Vector3d dir = direction_from_views(X, views, options.min_view_confidence, &confidence);
        if (confidence < options.min_direction_confidence) {
          ++st.ambiguous;
          continue;
        }
        // Normal from central differences where the neighbours have depth.
        Eigen::Vector3d normal = -ref.camera.ray_direction(Eigen::Vector2d(x + 0.5, y + 0.5));
        if (x > 0 && x + 1 < w && y > 0 && y + 1 < h && ref.depth.at(x - 1, y) > 0 && ref.depth.at(x + 1, y) > 0 &&
            ref.depth.at(x, y - 1) > 0 && ref.depth.at(x, y + 1) > 0) {
          const Eigen::Vector3d n = (lift(x + 1, y) - lift(x - 1, y)).cross(lift(x, y + 1) - lift(x, y - 1));
          if (n.norm() > 0) {
            const Eigen::Vector3d nn = n.normalized();
            normal = nn.dot(normal) >= 0 ? nn : Eigen::Vector3d(-nn);
          }
        }
        ++st.kept;
        rows[y].push_back({X.cast<float>(), normal.cast<float>(), dir.cast<float>(), float(confidence), int(r), y * w + x});
      }
    });
    for (int y = 0; y < h; ++y) {
      all.insert(all.end(), rows[y].begin(), rows[y].end());
      total.candidates += row_stats[y].candidates;
      total.kept += row_stats[y].kept;
      total.conflicting += row_stats[y].conflicting;
      total.unverified += row_stats[y].unverified;
      total.ambiguous += row_stats[y].ambiguous;
    }
  }
  if (stats) *stats = total;
  return all;
}

}  // namespace hairfab
