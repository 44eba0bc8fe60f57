#include "hairfab/mvs/view_groups.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Distance of two undirected angles in [0, pi), degrees in [0, 90].
double line_angle_distance_deg(double a, double b) {
  double d = std::fmod(std::abs(a - b), std::numbers::pi);
  return std::min(d, std::numbers::pi - d) * kDeg;
}

// The largest pairwise distance of a set of undirected directions: for lines
// the span is at most 90 degrees (two perpendicular directions).
double span_deg(const std::vector<double>& directions) {
  double span = 0;
  for (std::size_t i = 0; i < directions.size(); ++i)
    for (std::size_t j = i + 1; j < directions.size(); ++j)
      span = std::max(span, line_angle_distance_deg(directions[i], directions[j]));
  return span;
}

void finish(ViewGroup& group, const Scene& scene, const Eigen::Vector3d& centre, const ViewGroupOptions& options) {
  std::vector<double> dirs;
  for (int n : group.neighbours)
    dirs.push_back(epipolar_direction(scene.views[group.reference].camera, scene.views[n].camera, centre));
  group.epipolar_span_deg = span_deg(dirs);
  group.usable = !group.neighbours.empty() && group.epipolar_span_deg + 1e-9 >= options.min_epipolar_span_deg;
}

}  // namespace

void ViewGroupOptions::validate() const {
  validate_fields(*this, "groups");
  if (min_baseline_deg >= max_baseline_deg)
    throw InvalidArgument("groups.min_baseline_deg", "must be below groups.max_baseline_deg");
}

double baseline_angle_deg(const Camera& a, const Camera& b, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d u = (a.center() - centre).normalized(), v = (b.center() - centre).normalized();
  return std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * kDeg;
}

double epipolar_direction(const Camera& reference, const Camera& other, const Eigen::Vector3d& centre) {
  // The epipolar line through the centre's image joins it to the epipole
  // (the other camera's centre projected, possibly at infinity): take the
  // image-space direction in which the centre moves when it slides towards
  // the other camera's centre, which is along that line either way.
  const Eigen::Vector3d toward = other.center() - centre;
  const double step = 1e-3 * (reference.center() - centre).norm() / std::max(toward.norm(), 1e-300);
  const auto p = reference.project(centre), q = reference.project(centre + step * toward);
  if (!p || !q) return 0;
  const Eigen::Vector2d d = *q - *p;
  double angle = std::atan2(-d.y(), d.x());  // on screen: +y up
  if (angle < 0) angle += std::numbers::pi;
  if (angle >= std::numbers::pi) angle -= std::numbers::pi;
  return angle;
}

std::vector<ViewGroup> group_views(const Scene& scene, const Eigen::Vector3d& centre,
                                   const ViewGroupOptions& options) {
  options.validate();
  const int n = static_cast<int>(scene.views.size());
  if (n < 2) throw InvalidArgument("views", "multi-view stereo needs at least 2 views, got " + std::to_string(n));
  std::vector<std::vector<double>> angle(n, std::vector<double>(n, 0));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      angle[i][j] = angle[j][i] = baseline_angle_deg(scene.views[i].camera, scene.views[j].camera, centre);

  // Rule 1: components of the graph of baselines <= max_baseline_deg.
  std::vector<int> component(n, -1);
  std::vector<std::vector<int>> components;
  for (int s = 0; s < n; ++s) {
    if (component[s] >= 0) continue;
    std::vector<int> members{s};
    component[s] = static_cast<int>(components.size());
    for (std::size_t k = 0; k < members.size(); ++k)
      for (int j = 0; j < n; ++j)
        if (component[j] < 0 && angle[members[k]][j] <= options.max_baseline_deg) {
          component[j] = component[s];
          members.push_back(j);
        }
    components.push_back(members);
  }

  std::vector<ViewGroup> groups;
  std::vector<bool> clustered(n, false);
  for (const auto& members : components) {
    if (members.size() < 3 || members.size() > 5) continue;
    int best = members[0];
    double best_spread = 1e300;
    for (int m : members) {
      double spread = 0;
      for (int o : members) spread = std::max(spread, angle[m][o]);
      if (spread < best_spread) best_spread = spread, best = m;
    }
    ViewGroup group;
    group.reference = best;
    group.rig_cluster = true;
    for (int m : members)
      if (m != best && angle[best][m] >= options.min_baseline_deg) group.neighbours.push_back(m);
    for (int m : members) clustered[m] = true;
    finish(group, scene, centre, options);
    groups.push_back(group);
  }

  // Rule 2: every view outside a rig cluster is a reference of its own.
  for (int r = 0; r < n; ++r) {
    if (clustered[r]) continue;
    std::vector<int> candidates;
    for (int j = 0; j < n; ++j)
      if (j != r && angle[r][j] >= options.min_baseline_deg && angle[r][j] <= options.max_baseline_deg)
        candidates.push_back(j);
    // Nearest first, then greedily the one that widens the span most.
    std::sort(candidates.begin(), candidates.end(), [&](int a, int b) { return angle[r][a] < angle[r][b]; });
    ViewGroup group;
    group.reference = r;
    std::vector<double> dirs;
    while (!candidates.empty() && static_cast<int>(group.neighbours.size()) < options.max_neighbours) {
      std::size_t pick = 0;
      double best_gain = -1;
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        auto trial = dirs;
        trial.push_back(epipolar_direction(scene.views[r].camera, scene.views[candidates[c]].camera, centre));
        const double gain = span_deg(trial);
        if (gain > best_gain + 1e-9) best_gain = gain, pick = c;
      }
      dirs.push_back(epipolar_direction(scene.views[r].camera, scene.views[candidates[pick]].camera, centre));
      group.neighbours.push_back(candidates[pick]);
      candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(pick));
    }
    finish(group, scene, centre, options);
    groups.push_back(group);
  }
  std::sort(groups.begin(), groups.end(), [](const ViewGroup& a, const ViewGroup& b) { return a.reference < b.reference; });
  return groups;
}

}  // namespace hairfab
