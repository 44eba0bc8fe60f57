// Synthetic captures; see synthetic_capture.h.
#include "hairfab/render/synthetic_capture.h"

#include <array>
#include <cmath>
#include <span>
#include <string>

#include "hairfab/io/colmap.h"
#include "hairfab/io/image_io.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/render/capture_rig.h"
#include "hairfab/render/capture_studio.h"
#include "hairfab/render/dual_scattering.h"
#include "hairfab/render/hair_lighting.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/timer.h"

namespace hairfab {

void SyntheticCaptureOptions::validate() const {
  validate_fields(*this, "capture");
  render.validate();  // its cross-field rules
  if (custom_studio() && render.integrator != HairIntegrator::kDual)
    throw InvalidArgument("capture.render.integrator",
                          "must be dual with --light fixed or --backdrop textured (the path "
                          "tracer has no area light nor textures), got path",
                          InvalidArgument::kSentence);
}

std::optional<float> projected_orientation(const Camera& camera, const Eigen::Vector3d& point,
                                           const Eigen::Vector3d& tangent) {
  const Eigen::Vector3d p = camera.world_to_camera(point);
  const Eigen::Vector3d t = camera.rotation * tangent;
  if (!(p.z() > 0)) return std::nullopt;
  // d/ds of (fx X / Z, fy Y / Z) at (X, Y, Z) + s t.
  const double du = camera.fx * (t.x() * p.z() - p.x() * t.z()) / (p.z() * p.z());
  const double dv = camera.fy * (t.y() * p.z() - p.y() * t.z()) / (p.z() * p.z());
  if (!(std::hypot(du, dv) > 1e-12 * camera.fx / p.z())) return std::nullopt;
  // Counter-clockwise on screen: the image's y points down.
  double angle = std::atan2(-dv, du);
  if (angle < 0) angle += M_PI;
  if (angle >= M_PI) angle -= M_PI;
  return float(angle);
}

namespace {

// The scene's bounding sphere, the frame of the studio's light and backdrop.
std::pair<Eigen::Vector3f, float> scene_sphere(const HairScene& scene) {
  const auto [lo, hi] = scene.bounds();
  return {0.5f * (lo + hi), std::max(0.5f * (hi - lo).norm(), 1e-12f)};
}

StudioTexture studio_texture(const HairScene& scene, const SyntheticCaptureOptions& options) {
  const auto [centre, radius] = scene_sphere(scene);
  return StudioTexture::place(centre, radius, options.backdrop_radius, options.render.seed);
}

void check_inside_backdrop(const HairScene& scene, const Camera& camera,
                           const SyntheticCaptureOptions& options) {
  if (options.backdrop != CaptureBackdrop::kTextured) return;
  const StudioTexture t = studio_texture(scene, options);
  const double d = (camera.center() - t.centre.cast<double>()).norm();
  // A margin, so that the backdrop is never at the lens.
  if (!(d < 0.9 * t.radius))
    throw InvalidArgument("capture.backdrop_radius",
                          "must put the backdrop beyond every camera: a camera is " +
                              std::to_string(d / (t.radius / options.backdrop_radius)) +
                              " scene radii from the centre, the backdrop at " +
                              std::to_string(options.backdrop_radius),
                          InvalidArgument::kSentence);
}

// render_hair_dual's camera loop and per-sample code with the studio's light
// (a point drawn on the fixed disc per sample, after the jitter) and non-hair
// radiance (the backdrop where the scene is missed, the textured head).
HairImage render_studio(const HairScene& scene, const Camera& camera,
                        const SyntheticCaptureOptions& options, const HairRenderOptions& render,
                        const DualScatteringTables& tables) {
  HairRenderOptions o = render;
  o.samples_per_pixel = render.samples_per_pixel_for(HairIntegrator::kDual);
  const bool fixed = options.light == CaptureLight::kFixed;
  const bool textured = options.backdrop == CaptureBackdrop::kTextured;
  if (fixed) o.flash_strength = 0.f;
  const detail::HairLights base = detail::place_hair_lights(scene, camera, o);
  const detail::DualShading shading(o, tables);
  const auto [centre, radius] = scene_sphere(scene);
  const FixedLightOptions& f = options.fixed_light;
  const FixedAreaLight area = FixedAreaLight::place(centre, radius, f.elevation_deg, f.azimuth_deg,
                                                    f.distance, f.angular_radius_deg, f.strength);
  const StudioTexture texture = studio_texture(scene, options);
  return detail::render_pixels(
      camera, o, "capture",
      [&](const Eigen::Vector3f& eye, const Eigen::Vector3f& dir, Rng& rng, HairHitKind* first,
          bool* any) -> Rgb {
        detail::HairLights lights = base;
        if (fixed && f.strength > 0.f) {
          const double u1 = rng.uniform(), u2 = rng.uniform();
          lights.flash = detail::HairLights::Point{area.sample(u1, u2), area.intensity};
        }
        detail::DualSurfaceSample surface;
        std::array<detail::DualLightSample, detail::kMaxDualLights> samples;
        detail::trace_dual_sample(scene, lights, eye, dir, rng, &surface, samples.data());
        *any = surface.kind != detail::DualHitKind::kMiss;
        *first = surface.kind == detail::DualHitKind::kMesh ? HairHitKind::kMesh
                                                             : HairHitKind::kStrand;
        switch (surface.kind) {
          case detail::DualHitKind::kMiss: {
            if (!textured) return o.background;
            const auto p = texture.backdrop_hit(eye, dir);
            return p ? texture.backdrop_radiance(*p) : o.background;
          }
          case detail::DualHitKind::kMesh: {
            if (!textured) return detail::diffuse_direct_light(o.head_albedo,
                                                               surface.head_direct_factor);
            // trace_dual_sample keeps only the light factor of a head hit:
            // the point again, for its texture.
            const auto hit = scene.intersect(eye, dir);
            const Rgb albedo = hit ? texture.head_albedo(hit->position, o.head_albedo)
                                   : o.head_albedo;
            return detail::diffuse_direct_light(albedo, surface.head_direct_factor);
          }
          case detail::DualHitKind::kStrand:
            break;
        }
        return shading.shade(surface, std::span<const detail::DualLightSample>(
                                          samples.data(), detail::dual_light_count(lights)));
      });
}

SyntheticView render_view(const HairScene& scene, const Camera& camera,
                          const SyntheticCaptureOptions& options, std::size_t view_index,
                          const DualScatteringTables* tables) {
  camera.validate();
  if (camera.is_distorted())
    throw InvalidArgument("camera", "synthetic captures need pinhole cameras (no distortion)");
  check_inside_backdrop(scene, camera, options);
  const int w = camera.width, h = camera.height;
  SyntheticView view;
  view.mask = Image(w, h, 1);
  view.depth = Image(w, h, 1);
  view.normal = Image(w, h, 3);
  view.orientation = Image(w, h, 3);
  const Eigen::Vector3d origin = camera.center();
  const Eigen::Vector3f origin_f = origin.cast<float>();
  parallel_for(
      0, std::size_t(h),
      [&](std::size_t row) {
        const int y = int(row);
        for (int x = 0; x < w; ++x) {
          const Eigen::Vector3d ray = camera.ray_direction({x + 0.5, y + 0.5});
          const auto hit = scene.intersect(origin_f, ray.cast<float>());
          if (!hit || hit->kind != HairHitKind::kStrand) continue;
          const Eigen::Vector3d position = hit->position.cast<double>();
          view.mask.at(x, y) = 1.f;
          view.depth.at(x, y) = float(camera.world_to_camera(position).z());
          for (int c = 0; c < 3; ++c) view.normal.at(x, y, c) = hit->geometric_normal[c];
          const Eigen::Vector3d tangent = hit->tangent.cast<double>();
          const auto angle = projected_orientation(camera, position, tangent);
          view.orientation.at(x, y, 0) = angle ? *angle : 0.f;
          view.orientation.at(x, y, 1) = float((tangent - tangent.dot(ray) * ray).norm());
          view.orientation.at(x, y, 2) = 1.f;
        }
      },
      4);
  if (options.render_images) {
    HairRenderOptions ro = options.render;
    ro.seed = unsigned(ro.seed + view_index);
    HairImage image;
    if (options.custom_studio())
      image = render_studio(scene, camera, options, ro,
                            tables ? *tables : build_dual_scattering_tables(ro));
    else
      image = ro.integrator == HairIntegrator::kPath ? render_hair_path(scene, camera, ro)
              : tables ? render_hair_dual(scene, camera, ro, *tables)
                       : render_hair_dual(scene, camera, ro);
    view.color = std::move(image.color);
    view.hair_coverage = std::move(image.hair_alpha);
  }
  return view;
}

}  // namespace

SyntheticView render_synthetic_view(const HairScene& scene, const Camera& camera,
                                    const SyntheticCaptureOptions& options,
                                    std::size_t view_index) {
  options.validate();
  return render_view(scene, camera, options, view_index, nullptr);
}

void render_synthetic_capture(const HairScene& scene, const Scene& rig,
                              const SyntheticCaptureOptions& options,
                              const std::function<void(std::size_t, const SyntheticView&)>& sink) {
  options.validate();
  if (rig.views.empty()) throw InvalidArgument("rig", "has no views");
  for (const View& v : rig.views) check_inside_backdrop(scene, v.camera, options);  // fail early
  // The fibre material is the same in every view: one set of tables.
  std::optional<DualScatteringTables> tables;
  if (options.render_images && options.render.integrator == HairIntegrator::kDual)
    tables = build_dual_scattering_tables(options.render);
  for (std::size_t i = 0; i < rig.views.size(); ++i) {
    Timer timer;
    const SyntheticView view = render_view(scene, rig.views[i].camera, options, i,
                                           tables ? &*tables : nullptr);
    log_info("capture: view ", i + 1, "/", rig.views.size(), " (", rig.views[i].image_name, ", ",
             rig.views[i].camera.width, "x", rig.views[i].camera.height, ") rendered in ",
             timer.seconds(), " s");
    sink(i, view);
  }
}

void write_synthetic_capture(const HairScene& scene, const Strands& strands, const TriMesh* head,
                             const Scene& rig, const SyntheticCaptureOptions& options,
                             const std::filesystem::path& dir) {
  for (const char* sub : {"images", "masks", "depth", "normals", "orientation"})
    std::filesystem::create_directories(dir / sub);
  io::write_colmap_text(rig, dir / "sparse" / "0");
  io::write_strands(strands, dir / "strands.data");
  if (head) io::write_mesh(*head, dir / "head.obj");
  render_synthetic_capture(scene, rig, options, [&](std::size_t i, const SyntheticView& view) {
    const std::string png = capture_view_name(i, ".png");
    const std::string exr = capture_view_name(i, ".exr");
    if (!view.color.empty()) io::write_linear_image(view.color, dir / "images" / png);
    io::write_image(view.mask, dir / "masks" / png);
    io::write_image(view.depth, dir / "depth" / exr);
    io::write_image(view.normal, dir / "normals" / exr);
    io::write_image(view.orientation, dir / "orientation" / exr);
  });
}

}  // namespace hairfab
