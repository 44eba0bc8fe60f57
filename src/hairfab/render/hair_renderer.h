// The reference hair renderer: unbiased path tracing of strands (Embree
// curves, render/hair_scene.h) with a fibre scattering model (Marschner et
// al. 2003 with Bonneel et al. 2009's fixed parameters, or Chiang et al.
// 2016) and an optional diffuse head mesh, lit by Bonneel et al.'s flash (a
// point light beside the lens), an optional directional light and a
// constant environment, in front of a constant background (the appearance
// dataset's blue). Multiple scattering between fibres is followed to
// max_bounces with next-event estimation at every vertex and Russian
// roulette; what is left out is the only bias. This is the `path`
// integrator of `hairfab render`; the fast dual-scattering one (Zinke et
// al. 2008) is validated against it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>
#include <utility>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/render/chiang_bsdf.h"
#include "hairfab/render/hair_scene.h"
#include "hairfab/render/marschner_bsdf.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class HairScatteringModel { kMarschner, kChiang };
// Which renderer render_hair runs: dual scattering (Zinke et al. 2008,
// render/dual_scattering.h, fast) or path tracing (the reference, here).
enum class HairIntegrator { kDual, kPath };

template <>
struct EnumNames<HairScatteringModel> {
  static constexpr std::array<std::pair<HairScatteringModel, std::string_view>, 2> kNames{
      {{HairScatteringModel::kMarschner, "marschner"}, {HairScatteringModel::kChiang, "chiang"}}};
};
template <>
struct EnumNames<HairIntegrator> {
  static constexpr std::array<std::pair<HairIntegrator, std::string_view>, 2> kNames{
      {{HairIntegrator::kDual, "dual"}, {HairIntegrator::kPath, "path"}}};
};

// Bump whenever a change alters the pixels render_hair gives for the same
// input and options: stored appearance databases (appearance/) record it and
// refuse to be matched against a renderer that would draw them differently.
inline constexpr int kHairRendererVersion = 2;

struct HairRenderOptions {
  // Bonneel et al. 2009 render with Marschner et al.'s model (sec. 3.1).
  HairScatteringModel model = HairScatteringModel::kMarschner;
  MarschnerOptions marschner;
  ChiangOptions chiang;
  HairIntegrator integrator = HairIntegrator::kDual;

  // Flash (Bonneel et al. sec. 4.2/4.3: a photo with the flash near the
  // lens): a point light offset from the camera centre along the image's up
  // (negative: down) so that, seen from the scene centre, it is
  // flash_elevation_deg away from the lens. Its strength is the irradiance
  // it gives at the scene centre, in units where a white diffuse surface
  // facing it there has radiance 1 (so 1 is "well exposed"); 0 = no flash.
  float flash_strength = 1.f;
  float flash_elevation_deg = 15.f;
  // The same along the image's right (an off-axis flash, or a light moved
  // sideways: the appearance database's light jitter, Bonneel sec. 4.2).
  float flash_azimuth_deg = 0.f;
  // Optional directional light: direction from the scene towards the light
  // (world), and the radiance of a white diffuse surface facing it.
  std::optional<Eigen::Vector3f> sun_direction;
  float sun_strength = 1.f;
  Rgb environment = Rgb::Zero();  // constant environment radiance
  // Seen where camera rays miss everything; Bonneel et al. render against
  // blue (sec. 4.2).
  Rgb background = Rgb(0.f, 0.f, 1.f);
  Rgb head_albedo = Rgb(0.55f, 0.40f, 0.32f);

  // Unset: samples_per_pixel_for(integrator).
  std::optional<int> samples_per_pixel;
  int max_bounces = 24;
  float exposure = 1.f;
  unsigned seed = 1;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("model", s.model,
      {.help = "Fibre scattering model",
       .ref = "Marschner et al. 2003 as Bonneel et al. 2009; Chiang et al. 2016",
       .flag = "model"});
    v("marschner", s.marschner);
    v("chiang", s.chiang);
    v("integrator", s.integrator,
      {.help = "Strands: dual (Zinke et al. 2008 dual scattering, fast) or path (unbiased path "
               "tracing, the "
               "reference)",
       .flag = "integrator"});
    v("flash_strength", s.flash_strength,
      {.min = 0,
       .help = "irradiance of the flash at the scene centre (1: well exposed), 0 = no flash"});
    v("flash_elevation_deg", s.flash_elevation_deg,
      {.min = -90,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "Flash angle above the lens seen from the subject (negative: below)",
       .ref = "Bonneel et al. 2009 sec. 4.2",
       .flag = "flash-elevation"});
    v("flash_azimuth_deg", s.flash_azimuth_deg,
      {.min = -90,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "Flash angle to the right of the lens seen from the subject (negative: left)",
       .ref = "ours: the light jitter of Bonneel et al. 2009 sec. 4.2 in both directions"});
    v("sun_direction", s.sun_direction,
      {.help = "direction towards a directional light (non-zero); auto: no such light"});
    v("sun_strength", s.sun_strength,
      {.min = 0, .help = "radiance of a white diffuse surface facing the sun"});
    v("environment", s.environment,
      {.min = 0, .help = "constant environment radiance (linear RGB)"});
    v("background", s.background,
      {.min = 0,
       .help = "radiance where camera rays miss everything (linear RGB)",
       .ref = "Bonneel et al. 2009 sec. 4.2: blue"});
    v("head_albedo", s.head_albedo,
      {.min = 0, .max = 1, .help = "diffuse albedo of the head/body mesh"});
    v("samples_per_pixel", s.samples_per_pixel,
      {.min = 1,
       .max = 65536,
       .help = "Samples per pixel; auto: 4 with dual scattering, 16 path-traced",
       .flag = "spp"});
    v("max_bounces", s.max_bounces,
      {.min = 1,
       .max = 1000,
       .help = "Path tracing: scattering events followed per path",
       .flag = "bounces"});
    v("exposure", s.exposure,
      {.min = 0,
       .min_exclusive = true,
       .help = "Scale of the linear radiance",
       .ref = "Bonneel et al. 2009: the illumination scale s",
       .flag = "exposure"});
    v("seed", s.seed,
      {.help = "Seed of the sampler (and of the noise and capture jitter)", .flag = "seed"});
  }

  // samples_per_pixel, or when auto 4 for dual scattering (its multiple
  // scattering is analytic, Zinke et al. 2008, so a few rays per pixel only
  // antialias) and 16 for path tracing.
  int samples_per_pixel_for(HairIntegrator with) const {
    return samples_per_pixel.value_or(with == HairIntegrator::kPath ? 16 : 4);
  }
  // The ranges above; a sun direction must not be zero. Both fibre models
  // are checked, whichever is used.
  void validate() const;
};

struct HairImage {
  Image color;       // linear RGB (exposure applied)
  Image hair_alpha;  // 1 channel: fraction of a pixel's camera rays that hit a fibre first
  Image head_alpha;  // 1 channel: ... that hit the mesh first
};

// Path tracing with options.samples_per_pixel_for(kPath). Throws
// InvalidArgument for bad options or camera (distorted cameras are traced as
// pinholes, with a warning).
HairImage render_hair_path(const HairScene& scene, const Camera& camera,
                           const HairRenderOptions& options = {});

// render_hair_dual or render_hair_path, as options.integrator says.
HairImage render_hair(const HairScene& scene, const Camera& camera,
                      const HairRenderOptions& options = {});

}  // namespace hairfab
