#include "hairfab/mvs/reconstruct_hair.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/io/capture_folder.h"
#include "hairfab/io/image_io.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/timer.h"

namespace hairfab {
namespace {

Image threshold(const Image& mask, float at) {
  Image out(mask.width, mask.height, 1, 0.f);
  for (std::size_t i = 0; i < out.data.size(); ++i) out.data[i] = mask.data[i * mask.channels] > at ? 1.f : 0.f;
  return out;
}

// The level sizes of orient/'s pyramid: ceil(w / 2^l).
int level_size(int n, int level) { return (n + (1 << level) - 1) >> level; }

ViewPyramid make_pyramid(const Camera& camera, const Image& mask, const std::vector<Image>& fields) {
  ViewPyramid p;
  for (std::size_t l = 0; l < fields.size(); ++l) {
    const int w = fields[l].width, h = fields[l].height;
    p.levels.push_back({camera.resized(w, h), complex_orientation(fields[l])});
    // A coarse pixel is hair where a quarter of it is (so that the coarse
    // data term covers the fine mask's thin borders).
    p.masks.push_back(l == 0 ? threshold(mask, 0.5f) : threshold(resize_area(mask, w, h), 0.25f));
  }
  return p;
}

// Given full-size (angle, confidence, valid) maps as a pyramid: the complex
// field averaged down, converted back.
std::vector<Image> given_pyramid(const Image& field, int levels) {
  std::vector<Image> out{field};
  const Image complex = complex_orientation(field);
  for (int l = 1; l < levels; ++l) {
    const Image small = resize_area(complex, level_size(field.width, l), level_size(field.height, l));
    Image f(small.width, small.height, 3, 0.f);
    for (std::size_t i = 0; i < std::size_t(small.width) * small.height; ++i) {
      const float a = small.data[i * 3], b = small.data[i * 3 + 1], v = small.data[i * 3 + 2];
      if (v < 0.5f) continue;
      double angle = 0.5 * std::atan2(double(b), double(a));
      if (angle < 0) angle += 3.14159265358979323846;
      f.data[i * 3] = float(angle);
      f.data[i * 3 + 1] = std::min(1.f, std::hypot(a, b) / v);
      f.data[i * 3 + 2] = 1.f;
    }
    out.push_back(f);
  }
  return out;
}

Image grey_of(const Image& image) { return orientation_luminance(image); }

Image crop(const Image& image, int x0, int y0, int w, int h) {
  Image out(w, h, image.channels, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < image.channels; ++c) out.at(x, y, c) = image.at(x0 + x, y0 + y, c);
  return out;
}

// The reference's pyramid cut to its mask's bounding box (plus a margin for
// the aggregation windows), aligned to the coarsest level so that every
// level is cut at whole pixels: the cost volumes (labels x pixels) then hold
// the hair's box, not the whole photo (a quarter of it or less).
// (x0, y0) is the box's corner at level 0.
ViewPyramid crop_to_mask(const ViewPyramid& p, int margin, int& x0, int& y0) {
  const Image& m = p.masks[0];
  int lo_x = m.width, lo_y = m.height, hi_x = -1, hi_y = -1;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.at(x, y) > 0.5f) lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  const int top = int(p.levels.size()) - 1, align = 1 << top;
  x0 = std::max(0, (lo_x - margin) / align * align);
  y0 = std::max(0, (lo_y - margin) / align * align);
  ViewPyramid out;
  for (int l = 0; l <= top; ++l) {
    const Image& f = p.levels[l].field;
    const int lx = x0 >> l, ly = y0 >> l;
    const int w = std::min(f.width - lx, ((hi_x + margin + 1) >> l) - lx + 1);
    const int h = std::min(f.height - ly, ((hi_y + margin + 1) >> l) - ly + 1);
    Camera c = p.levels[l].camera;
    c.width = w, c.height = h, c.cx -= lx, c.cy -= ly;
    out.levels.push_back({c, crop(f, lx, ly, w, h)});
    out.masks.push_back(crop(p.masks[l], lx, ly, w, h));
  }
  return out;
}

Image paste(const Image& part, int x0, int y0, int width, int height) {
  Image out(width, height, part.channels, 0.f);
  for (int y = 0; y < part.height; ++y)
    for (int x = 0; x < part.width; ++x)
      for (int c = 0; c < part.channels; ++c) out.at(x0 + x, y0 + y, c) = part.at(x, y, c);
  return out;
}

void check_input(const MvsInput& in, const MvsOptions& options) {
  const std::size_t n = in.scene.views.size();
  if (n < 2) throw InvalidArgument("capture", "multi-view stereo needs at least 2 views, got " + std::to_string(n));
  if (in.masks.size() != n)
    throw InvalidArgument("masks", "need one hair mask per view: " + std::to_string(in.masks.size()) + " masks for " +
                                       std::to_string(n) + " views");
  const bool given = !in.orientations.empty();
  if (given && in.orientations.size() != n)
    throw InvalidArgument("orientations", std::to_string(in.orientations.size()) + " orientation maps for " +
                                              std::to_string(n) + " views");
  if (!given && in.images.size() != n)
    throw InvalidArgument("images", std::to_string(in.images.size()) + " images for " + std::to_string(n) + " views");
  for (std::size_t i = 0; i < n; ++i) {
    const auto& v = in.scene.views[i];
    const std::string name = v.image_name.empty() ? "view " + std::to_string(i) : v.image_name;
    v.camera.validate();
    if (v.camera.is_distorted())
      throw InvalidArgument("camera", name + ": distorted camera (" + std::string(camera_model_name(v.camera.model)) +
                                          "): undistort the capture first (colmap image_undistorter)");
    auto same = [&](const Image& im, const char* what) {
      if (im.width != v.camera.width || im.height != v.camera.height)
        throw InvalidArgument(what, name + " is " + std::to_string(im.width) + "x" + std::to_string(im.height) +
                                        ", its camera " + std::to_string(v.camera.width) + "x" +
                                        std::to_string(v.camera.height));
    };
    same(in.masks[i], "mask");
    if (given) same(in.orientations[i], "orientation");
    else same(in.images[i], "image");
    const double pixels = double(v.camera.width) * v.camera.height * options.scale * options.scale;
    if (pixels > double(options.max_pixels))
      throw InvalidArgument("image", name + " is " + std::to_string(v.camera.width) + "x" +
                                         std::to_string(v.camera.height) + ": above the memory cap of " +
                                         std::to_string(options.max_pixels) + " pixels; pass --scale");
  }
  if ((options.near > 0 || options.far > 0) && !(options.near > 0 && options.far > options.near))
    throw InvalidArgument("depth range", "needs 0 < NEAR < FAR, got " + std::to_string(options.near) + "," +
                                             std::to_string(options.far));
}

}  // namespace

void MvsOptions::validate() const {
  validate_fields(*this, "mvs");
  groups.validate();
  orientation.validate();
  patchmatch.validate();
  poisson.validate("mvs.poisson");
  template_fit.validate();
  strands.validate();
}

MvsInput read_mvs_capture(const std::filesystem::path& dir, const std::filesystem::path& masks_dir,
                          const std::vector<int>& views, const std::filesystem::path& oracle) {
  io::CaptureFolderOptions co;
  co.masks_dir = masks_dir;
  io::CaptureFolder capture = io::read_capture_folder(dir, co);
  if (capture.num_masks() != capture.scene.views.size())
    throw InvalidArgument("masks", dir.string() + ": mvs needs a hair mask per view (masks/), found " +
                                       std::to_string(capture.num_masks()) + " of " +
                                       std::to_string(capture.scene.views.size()));
  MvsInput input;
  if (std::filesystem::exists(dir / "strands.data")) input.unit = LengthUnit::kCentimeter;
  for (std::size_t k = 0; k < (views.empty() ? capture.scene.views.size() : views.size()); ++k) {
    const int v = views.empty() ? int(k) : views[k];
    if (v < 0 || std::size_t(v) >= capture.scene.views.size())
      throw InvalidArgument("views", std::to_string(v) + " is not a view index in [0, " +
                                         std::to_string(capture.scene.views.size()) + ")");
    input.scene.views.push_back(capture.scene.views[v]);
    input.images.push_back(std::move(capture.images[v]));
    input.masks.push_back(std::move(capture.masks[v]));
  }
  for (const auto& view : input.scene.views)
    if (!oracle.empty())
      input.orientations.push_back(io::read_image(
          oracle / "orientation" / (std::filesystem::path(view.image_name).stem().string() + ".exr")));
  return input;
}

MvsResult reconstruct_hair(const MvsInput& in, const MvsOptions& options, const MvsProgress& progress) {
  options.validate();
  check_input(in, options);
  const std::size_t n = in.scene.views.size();
  MvsResult result;
  Report& report = result.report;
  report.set_counter("views", std::int64_t(n));

  // Working size.
  result.scene = in.scene;
  std::vector<Image> masks(n), greys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Camera& c = in.scene.views[i].camera;
    const int w = std::max(8, int(std::lround(c.width * options.scale)));
    const int h = std::max(8, int(std::lround(c.height * options.scale)));
    result.scene.views[i].camera = c.resized(w, h);
    masks[i] = threshold(w == c.width && h == c.height ? in.masks[i] : resize_area(in.masks[i], w, h), 0.5f);
    if (in.orientations.empty() || options.method == MvsMethod::kNcc) {
      const Image& im = in.images.at(i);
      greys[i] = grey_of(w == c.width ? im : resize_area(im, w, h));
    }
  }

  // 1. Orientation pyramids.
  Timer timer;
  // The NCC baseline uses orientations only in fusion, which reads level 0:
  // the coarser levels would be computed for nothing.
  OrientationFieldOptions orientation = options.orientation;
  if (options.method == MvsMethod::kNcc) orientation.levels = 1;
  const int levels = orientation.levels;
  std::vector<ViewPyramid> pyramids(n);
  result.orientations.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Camera& c = result.scene.views[i].camera;
    std::vector<Image> fields;
    if (!in.orientations.empty()) {
      const Image& o = in.orientations[i];
      fields = given_pyramid(o.width == c.width ? o : resize_area(o, c.width, c.height), levels);
    } else {
      fields = orientation_pyramid(greys[i], &masks[i], orientation);
    }
    // Outside the (working) mask nothing is valid.
    for (std::size_t k = 0; k < fields[0].data.size() / 3; ++k)
      if (masks[i].data[k] < 0.5f) fields[0].data[k * 3 + 1] = fields[0].data[k * 3 + 2] = 0.f;
    result.orientations[i] = fields[0];
    pyramids[i] = make_pyramid(c, masks[i], fields);
    if (progress) progress("orientation", i + 1, n);
  }
  report.add_stage("orientation", timer.seconds());

  // 2. Visual hull and 3. groups.
  timer = Timer();
  if (std::all_of(masks.begin(), masks.end(), [](const Image& m) {
        return std::none_of(m.data.begin(), m.data.end(), [](float v) { return v > 0.5f; });
      }))
    throw InvalidData("every hair mask is empty: nothing to reconstruct");
  const VisualHull hull = carve_visual_hull(result.scene, masks, options.hull);
  report.add_stage("hull", timer.seconds());
  report.set_counter("hull_voxels", std::int64_t(hull.centres.size()));
  timer = Timer();
  const std::vector<ViewGroup> groups = group_views(result.scene, hull.centre(), options.groups);
  report.add_stage("groups", timer.seconds());

  // 4. Partial depth maps.
  result.depths.assign(n, Image());
  result.costs.assign(n, Image());
  std::size_t usable = 0;
  for (const auto& g : groups) usable += g.usable;
  std::size_t done = 0, flat_references = 0;
  for (const auto& g : groups) {
    const auto& name = result.scene.views[g.reference].image_name;
    if (!g.usable) {
      const char* reason = g.neighbours.empty() ? "no_neighbours" : "narrow_span";
      report.add_event("group.skipped", {{"reference", std::int64_t(g.reference)}, {"reason", std::string(reason)}});
      log_warning("mvs: view ", name, " skipped as a reference: ",
                  g.neighbours.empty() ? "no neighbour within the baseline range"
                                       : "its neighbours' epipolar directions span too little");
      continue;
    }
    MvsGroupResult gr;
    gr.group = g;
    std::size_t hair = 0;
    for (float m : masks[g.reference].data) hair += m > 0.5f;
    gr.pixels = hair;
    if (hair == 0) {
      report.add_event("group.skipped", {{"reference", std::int64_t(g.reference)}, {"reason", std::string("empty_mask")}});
      log_warning("mvs: view ", name, " skipped as a reference: its mask is empty");
      continue;
    }
    // A flat photo (no texture in the hair) has no orientation to match.
    std::size_t confident = 0;
    const Image& field = result.orientations[g.reference];
    for (std::size_t k = 0; k < field.data.size() / 3; ++k) confident += field.data[k * 3 + 2] > 0.5f && field.data[k * 3 + 1] > 0.1f;
    if (confident < std::max<std::size_t>(10, hair / 100)) {
      ++flat_references;
      report.add_event("group.skipped", {{"reference", std::int64_t(g.reference)}, {"reason", std::string("flat")}});
      log_warning("mvs: view ", name, " skipped as a reference: its hair has no orientation confidence (a flat image?)");
      continue;
    }
    if (options.near > 0) gr.near = options.near, gr.far = options.far;
    else std::tie(gr.near, gr.far) = hull_depth_range(hull, result.scene.views[g.reference].camera, masks[g.reference], options.hull);
    if (!(gr.near > 0 && gr.far > gr.near)) {
      report.add_event("group.skipped", {{"reference", std::int64_t(g.reference)}, {"reason", std::string("empty_mask")}});
      continue;
    }
    timer = Timer();
    if (options.method == MvsMethod::kLuo) {
      std::vector<const ViewPyramid*> nb;
      for (int v : g.neighbours) nb.push_back(&pyramids[v]);
      int x0 = 0, y0 = 0;
      const ViewPyramid box = crop_to_mask(pyramids[g.reference], 2 * options.depth.aggregation.radius + 2, x0, y0);
      const Camera& rc = result.scene.views[g.reference].camera;
      // Per pixel, where the hull lets hair be (with a voxel of slack the
      // ray-march below starts half a voxel before near).
      const Camera& bc = box.levels[0].camera;
      std::vector<std::pair<double, double>> intervals(std::size_t(bc.width) * bc.height, {0.0, 0.0});
      parallel_for(0, intervals.size(), [&](std::size_t k) {
        if (box.masks[0].data[k] > 0.5f)
          intervals[k] = hull_ray_interval(hull, bc, Eigen::Vector2d(k % bc.width + 0.5, k / bc.width + 0.5),
                                           gr.near, gr.far);
      });
      PartialDepth d = partial_depth(box, nb, gr.near, gr.far, options.depth, &intervals);
      result.depths[g.reference] = paste(d.depth, x0, y0, rc.width, rc.height);
      result.costs[g.reference] = paste(d.cost, x0, y0, rc.width, rc.height);
      report.add_stage("depth.sweep", d.sweep_seconds);
      report.add_stage("depth.expansion", d.expansion_seconds);
      report.add_stage("depth.refine", d.refine_seconds);
    } else {
      std::vector<Camera> cams;
      std::vector<const Image*> src;
      for (int v : g.neighbours) cams.push_back(result.scene.views[v].camera), src.push_back(&greys[v]);
      DepthNormalMap d = patchmatch_stereo(result.scene.views[g.reference].camera, greys[g.reference],
                                           masks[g.reference], cams, src, gr.near, gr.far, options.patchmatch);
      result.depths[g.reference] = std::move(d.depth);
      result.costs[g.reference] = std::move(d.cost);
      report.add_stage("depth.patchmatch", timer.seconds());
    }
    gr.seconds = timer.seconds();
    report.add_event("group.depth", {{"reference", std::int64_t(g.reference)},
                                     {"near", gr.near},
                                     {"far", gr.far},
                                     {"pixels", std::int64_t(gr.pixels)},
                                     {"seconds", gr.seconds}});
    result.groups.push_back(gr);
    if (progress) progress("depth", ++done, usable);
  }
  report.set_counter("references", std::int64_t(result.groups.size()));
  report.set_counter("skipped_groups", std::int64_t(groups.size() - result.groups.size()));
  if (result.groups.empty()) {
    if (flat_references > 0)
      throw InvalidData("no usable reference view: the photos' hair has no orientation confidence (flat or "
                        "textureless images)");
    throw InvalidData("no view group is usable: every reference lacks neighbours at " +
                      std::to_string(options.groups.min_baseline_deg) + "-" +
                      std::to_string(options.groups.max_baseline_deg) +
                      " deg whose epipolar directions span enough (see --set groups.*)");
  }

  // 5. Fusion and the mesh.
  timer = Timer();
  {
    std::vector<FusionView> fv(n);
    for (std::size_t i = 0; i < n; ++i)
      fv[i] = {result.scene.views[i].camera, pyramids[i].levels[0].field, result.depths[i], result.costs[i]};
    result.points = fuse_depth_maps(fv, options.fusion, &result.fusion);
  }
  // What the views' stereo needed goes before the template fit's factor
  // comes (at 1296x864 the pyramids and photos are about 0.9 GB).
  std::vector<ViewPyramid>().swap(pyramids);
  std::vector<Image>().swap(greys);
  std::vector<Image>().swap(masks);
  // The depth maps keep what fusion kept (COLMAP's geometric filtering of
  // its depth maps, in spirit); the raw ones stay for evaluation.
  result.raw_depths = result.depths;
  for (std::size_t i = 0; i < n; ++i)
    if (!result.depths[i].empty()) std::fill(result.depths[i].data.begin(), result.depths[i].data.end(), 0.f);
  for (const HairPoint& p : result.points)
    result.depths[p.view].data[p.pixel] = result.raw_depths[p.view].data[p.pixel];
  report.add_stage("fusion", timer.seconds());
  report.set_counter("points", std::int64_t(result.points.size()));
  report.set_counter("points.conflicting", std::int64_t(result.fusion.conflicting));
  report.set_counter("points.ambiguous", std::int64_t(result.fusion.ambiguous));
  report.set_counter("points.unverified", std::int64_t(result.fusion.unverified));
  if (options.mesh && result.points.size() >= 10) {
    timer = Timer();
    OrientedPoints op;
    for (const auto& p : result.points) op.points.push_back(p.position), op.normals.push_back(p.normal);
    result.mesh = screened_poisson(op, in.unit, options.poisson);
    report.add_stage("mesh", timer.seconds());
    const bool too_large = std::int64_t(result.mesh.num_vertices()) > options.template_fit.max_vertices;
    if (options.template_fit.enabled && too_large) {
      report.add_event("template.skipped", {{"vertices", std::int64_t(result.mesh.num_vertices())},
                                            {"max_vertices", options.template_fit.max_vertices}});
      log_warning("mvs: the Poisson template has ", result.mesh.num_vertices(),
                  " vertices, above template.max_vertices: not fitted (lower --poisson-depth)");
    } else if (options.template_fit.enabled) {
      std::vector<TemplateFitView> views;
      for (std::size_t i = 0; i < n; ++i)
        if (!result.depths[i].empty())
          views.push_back({result.scene.views[i].camera,
                           options.template_fit.raw_depths ? result.raw_depths[i] : result.depths[i]});
      TemplateFitStats stats;
      result.poisson = std::move(result.mesh);
      result.mesh = fit_template(result.poisson, views, options.template_fit, &stats,
                                 [&](std::size_t done, std::size_t total) {
                                   if (progress) progress("template", done, total);
                                 });
      report.add_stage("template", stats.seconds);
      report.set_counter("template.vertices", std::int64_t(stats.vertices));
      report.set_counter("template.matched", std::int64_t(stats.matched));
      report.set_metric("template.mean_move", stats.mean_move);
      report.set_metric("template.flipped_area", stats.flipped_area);
      for (std::size_t r = 0; r < stats.rounds.size(); ++r)
        report.add_event("template.round", {{"round", std::int64_t(r)},
                                            {"stiffness", stats.rounds[r].stiffness},
                                            {"distance", stats.rounds[r].distance},
                                            {"matched", std::int64_t(stats.rounds[r].matched)},
                                            {"mean_move", stats.rounds[r].mean_move}});
    }
  }
  return result;
}

}  // namespace hairfab
