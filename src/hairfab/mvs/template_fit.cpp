#include "hairfab/mvs/template_fit.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "hairfab/spatial/ray_caster.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/timer.h"

namespace hairfab {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The uniform Laplacian L = I - D^-1 A of the mesh's edge graph (rows of
// vertices used by no face are 0: they are held by eps and their data).
SparseMatrix umbrella_laplacian(const TriMesh& mesh) {
  const std::size_t n = mesh.num_vertices();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(mesh.num_faces() * 6);
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      edges.emplace_back(f[k], f[(k + 1) % 3]);
      edges.emplace_back(f[(k + 1) % 3], f[k]);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<int> degree(n, 0);
  for (const auto& e : edges) ++degree[e.first];
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(edges.size() + n);
  for (std::size_t i = 0; i < n; ++i)
    if (degree[i] > 0) t.emplace_back(int(i), int(i), 1.0);
  for (const auto& [i, j] : edges) t.emplace_back(int(i), int(j), -1.0 / degree[i]);
  SparseMatrix l{Eigen::Index(n), Eigen::Index(n)};
  l.setFromTriplets(t.begin(), t.end());
  return l;
}

double mean_edge_length(const TriMesh& mesh) {
  double sum = 0;
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) sum += (mesh.positions[f[k]] - mesh.positions[f[(k + 1) % 3]]).norm();
  return sum / (3.0 * double(mesh.num_faces()));
}

void check_views(const std::vector<TemplateFitView>& views) {
  for (std::size_t k = 0; k < views.size(); ++k) {
    const TemplateFitView& v = views[k];
    if (v.depth.empty()) continue;
    const std::string name = "template fit view " + std::to_string(k);
    v.camera.validate();
    if (v.depth.width != v.camera.width || v.depth.height != v.camera.height || v.depth.channels != 1)
      throw InvalidArgument(name, "depth map is " + std::to_string(v.depth.width) + "x" +
                                      std::to_string(v.depth.height) + "x" + std::to_string(v.depth.channels) +
                                      ", its camera " + std::to_string(v.camera.width) + "x" +
                                      std::to_string(v.camera.height) + " (1 channel)");
    for (float d : v.depth.data)
      if (!std::isfinite(d) || d < 0)
        throw InvalidArgument(name, "depth map holds " + std::to_string(d) + " (depths are finite and >= 0)");
  }
}

// Per vertex the offset along its normal to the depth maps (the median of
// the views' votes, see the header), or NaN without enough votes.
std::vector<double> normal_offsets(const TriMesh& mesh, const RayCaster& caster,
                                   const std::vector<const TemplateFitView*>& views, double reach, double skip,
                                   const TemplateFitOptions& options) {
  std::vector<Eigen::Vector3d> centres;
  for (const TemplateFitView* v : views) centres.push_back(v->camera.center());
  std::vector<double> out(mesh.num_vertices(), std::nan(""));
  const int r = options.window_px;
  parallel_for(0, mesh.num_vertices(), [&](std::size_t i) {
    const Eigen::Vector3d x = mesh.positions[i].cast<double>(), n = mesh.normals[i].cast<double>();
    std::array<double, 64> votes{};
    int count = 0;
    for (std::size_t k = 0; k < views.size() && count < int(votes.size()); ++k) {
      const Camera& cam = views[k]->camera;
      const Image& depth = views[k]->depth;
      const Eigen::Vector3d to_camera = centres[k] - x;
      const double distance = to_camera.norm();
      if (!(n.dot(to_camera) > 0)) continue;  // facing away: that view sees the other side
      const auto p = cam.project(x);
      if (!p) continue;
      const int px = int(std::floor(p->x())), py = int(std::floor(p->y()));
      double best = reach;
      Eigen::Vector3d nearest = x;
      for (int y = std::max(0, py - r); y <= std::min(cam.height - 1, py + r); ++y)
        for (int xx = std::max(0, px - r); xx <= std::min(cam.width - 1, px + r); ++xx) {
          const float d = depth.at(xx, y);
          if (d <= 0) continue;
          const Eigen::Vector3d q = cam.unproject({xx + 0.5, y + 0.5}, d);
          const double e = (q - x).norm();
          if (e < best) best = e, nearest = q;
        }
      if (best >= reach) continue;
      // Hidden behind another part of the template: that view's depth is of
      // the other part.
      if (caster.occluded(mesh.positions[i], (to_camera / distance).cast<float>(), float(skip), float(distance)))
        continue;
      votes[count++] = n.dot(nearest - x);
    }
    if (count < options.min_views) return;
    const auto mid = votes.begin() + count / 2;
    std::nth_element(votes.begin(), mid, votes.begin() + count);
    double median = *mid;
    if (count % 2 == 0) median = 0.5 * (median + *std::max_element(votes.begin(), mid));
    out[i] = median;
  });
  return out;
}

}  // namespace

void TemplateFitOptions::validate() const {
  validate_fields(*this, "template");
  if (stiffness_end > stiffness_start)
    throw InvalidArgument("template.stiffness_end",
                          "must be <= template.stiffness_start (" + std::to_string(stiffness_start) +
                              "): the fit relaxes the stiffness, got " + std::to_string(stiffness_end),
                          InvalidArgument::kSentence);
  if (distance_end > distance_start)
    throw InvalidArgument("template.distance_end",
                          "must be <= template.distance_start (" + std::to_string(distance_start) +
                              "): the fit narrows its reach, got " + std::to_string(distance_end),
                          InvalidArgument::kSentence);
}

TriMesh fit_template(const TriMesh& template_mesh, const std::vector<TemplateFitView>& views,
                     const TemplateFitOptions& options, TemplateFitStats* stats,
                     const TemplateFitProgress& progress) {
  options.validate();
  template_mesh.validate();
  if (template_mesh.faces.empty()) throw InvalidData("template fit: the template mesh has no face");
  if (std::int64_t(template_mesh.num_vertices()) > options.max_vertices)
    throw InvalidArgument("template.max_vertices",
                          "is " + std::to_string(options.max_vertices) + ", the template has " +
                              std::to_string(template_mesh.num_vertices()) + " vertices",
                          InvalidArgument::kSentence);
  check_views(views);
  const Timer timer;
  std::vector<const TemplateFitView*> data;
  for (const auto& v : views)
    if (!v.depth.empty()) data.push_back(&v);

  TriMesh mesh = template_mesh;
  const std::size_t n = mesh.num_vertices();
  const auto [lo, hi] = mesh.bounds();
  const double diagonal = double((hi - lo).norm());
  // Shadow rays start half an edge off the vertex, past its own faces.
  const double skip = 0.5 * mean_edge_length(mesh);
  const SparseMatrix laplacian = umbrella_laplacian(mesh);
  const SparseMatrix bilaplacian = SparseMatrix(laplacian.transpose()) * laplacian;
  SparseMatrix identity{Eigen::Index(n), Eigen::Index(n)};
  identity.setIdentity();
  Eigen::SimplicialLDLT<SparseMatrix> solver;
  bool analysed = false;

  TemplateFitStats s;
  s.vertices = n;
  const int rounds = options.rounds;
  for (int round = 0; round < rounds; ++round) {
    // Geometric from start to end (the only value when rounds = 1: start).
    const double f = rounds > 1 ? double(round) / (rounds - 1) : 0.0;
    TemplateFitRound tr;
    tr.stiffness = options.stiffness_start * std::pow(options.stiffness_end / options.stiffness_start, f);
    tr.distance = diagonal * options.distance_start * std::pow(options.distance_end / options.distance_start, f);
    const std::vector<Vec3f> round_start = mesh.positions;
    for (int it = 0; it < options.iterations && !data.empty(); ++it) {
      mesh.compute_vertex_normals();
      const RayCaster caster(mesh);
      const std::vector<double> offset = normal_offsets(mesh, caster, data, tr.distance, skip, options);
      // (w L^T L + C + eps I) d = C g: d the displacement of this step, g
      // the targets' offsets, C = 1 where a vertex has a target.
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(Eigen::Index(n), 3);
      SparseMatrix c{Eigen::Index(n), Eigen::Index(n)};
      std::vector<Eigen::Triplet<double>> diag;
      tr.matched = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (std::isnan(offset[i])) continue;
        ++tr.matched;
        diag.emplace_back(int(i), int(i), 1.0);
        rhs.row(Eigen::Index(i)) = (offset[i] * mesh.normals[i].cast<double>()).transpose();
      }
      if (tr.matched == 0) break;
      c.setFromTriplets(diag.begin(), diag.end());
      const SparseMatrix a = tr.stiffness * bilaplacian + c + options.regularization * identity;
      if (!analysed) solver.analyzePattern(a), analysed = true;
      solver.factorize(a);
      if (solver.info() != Eigen::Success) throw InternalError("template fit: the sparse factorisation failed");
      const Eigen::MatrixXd d = solver.solve(rhs);
      for (std::size_t i = 0; i < n; ++i) mesh.positions[i] += d.row(Eigen::Index(i)).transpose().cast<float>();
    }
    double move = 0;
    for (std::size_t i = 0; i < n; ++i) move += (mesh.positions[i] - round_start[i]).norm();
    tr.mean_move = move / double(n);
    s.matched = tr.matched;
    s.rounds.push_back(tr);
    if (progress) progress(std::size_t(round + 1), std::size_t(rounds));
  }
  double move = 0;
  for (std::size_t i = 0; i < n; ++i) move += (mesh.positions[i] - template_mesh.positions[i]).norm();
  s.mean_move = move / double(n);
  double area = 0, flipped = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Vec3f before = template_mesh.face_normal(f);
    area += before.norm();
    if (mesh.face_normal(f).dot(before) <= 0) flipped += before.norm();
  }
  s.flipped_area = area > 0 ? flipped / area : 0.0;
  if (template_mesh.normals.empty()) mesh.normals.clear();
  else mesh.compute_vertex_normals();
  s.seconds = timer.seconds();
  if (stats) *stats = std::move(s);
  return mesh;
}

Image render_mesh_depth(const RayCaster& mesh, const Camera& camera) {
  camera.validate();
  Image out(camera.width, camera.height, 1, 0.f);
  const Eigen::Vector3d centre = camera.center();
  parallel_for(0, std::size_t(camera.height), [&](std::size_t y) {
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d d = camera.ray_direction({x + 0.5, double(y) + 0.5});
      const auto hit = mesh.intersect(centre.cast<float>(), d.cast<float>());
      if (hit) out.at(x, int(y)) = float(camera.world_to_camera(centre + double(hit->distance) * d).z());
    }
  }, 1);
  return out;
}

}  // namespace hairfab
