// The synthetic dataset of Bonneel et al. 2009 sec. 4.2: for one hairstyle,
// thousands of (feature, parameters) tuples D = {(F_i, P_i)}, rendered from
// the back of the head with a flash near the lens and stored without the
// images.
//
// Rendering: geometry is traced once per *configuration* and only the
// scattering changes per sample (render/dual_reshade.h re-shades the traced
// buffers). A configuration is one draw of everything that moves geometry or
// light: the view direction and the flash direction, each jittered by
// U[-2.5, 2.5] deg in both axes (sec. 4.2), and the geometric noise N_g of
// eq. 1 (a noise level moves the fibres, so it cannot be re-shaded). N_g is
// stratified over the configurations (configuration c draws from the c-th of
// C equal slices of [noise_min, noise_max]), so 24 configurations cover the
// range as evenly as 24 noise levels can. Sample i belongs to configuration
// floor(i C / N) (consecutive samples share their geometry) and draws m_hat1,
// m_hat2 and the three lobe widths from Rng::for_item(seed, i). So every
// sample is a function of (options, i) alone: a resumed build continues
// exactly where it stopped and gives the bytes of an uninterrupted one.
//
// File (".hfdb"; little-endian):
//   8 bytes   magic "HFAPPDB\n"
//   u32       header length H, then H bytes of JSON (the header below:
//             format and renderer versions, hairstyle, sampling options,
//             configurations)
//   u64       sample count N (<= the header's options.samples)
//   N records u32 configuration, 6 x f32 parameters (AppearanceParams in
//             declaration order), u32 cluster count K (1..feature.clusters),
//             K x (3 x f32 Lab centre, f32 weight)
//   optional  with thumbnails: u32 width, u32 height, then per record
//             width x height x 3 bytes of sRGB.
// The reader checks every count against the bytes left and against the
// header, every float for finiteness and range, the versions against this
// build's (kAppearanceDatabaseFormatVersion, kHairRendererVersion).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/appearance/appearance_params.h"
#include "hairfab/appearance/hair_feature.h"
#include "hairfab/core/camera.h"
#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/report.h"

namespace hairfab {

// Bump on any change of the file layout or of what a sample means.
inline constexpr int kAppearanceDatabaseFormatVersion = 1;

struct AppearanceDatabaseOptions {
  int samples = 5000;
  int configurations = 24;
  std::uint64_t seed = 1;
  int width = 640;
  int height = 480;
  int samples_per_pixel = 2;
  float illumination_scale = 1.4f;
  float jitter_deg = 2.5f;
  float flash_elevation_deg = 5.f;
  double vertical_fov_deg = 30.0;
  AppearanceRanges ranges;
  HairFeatureOptions feature;
  bool thumbnails = false;
  int thumbnail_width = 80;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("samples", s.samples,
      {.min = 1, .max = 1000000, .help = "rendered samples in the database",
       .ref = "Bonneel et al. 2009 sec. 4.2: 4000-5000 per hairstyle", .flag = "samples"});
    v("configurations", s.configurations,
      {.min = 1, .max = 4096,
       .help = "traced geometries (view and flash jitter, noise level); samples share them",
       .ref = "ours: geometry traced once per configuration, re-shaded per sample (issue 13)",
       .flag = "configurations"});
    v("seed", s.seed, {.help = "seed of every draw", .flag = "seed"});
    v("width", s.width,
      {.min = 8, .max = 8192, .unit = "px", .help = "render width",
       .ref = "Bonneel et al. 2009 sec. 4.3: 640x480"});
    v("height", s.height,
      {.min = 8, .max = 8192, .unit = "px", .help = "render height",
       .ref = "Bonneel et al. 2009 sec. 4.3: 640x480"});
    v("samples_per_pixel", s.samples_per_pixel,
      {.min = 1, .max = 64,
       .help = "camera rays per pixel: the feature depends on it (docs/appearance.md); photos "
               "must be matched against databases of one spp",
       .ref = "ours: 2 keeps 5,000 samples at 640x480 within 15 minutes on 2 cores", .flag = "spp"});
    v("illumination_scale", s.illumination_scale,
      {.min = 0, .min_exclusive = true,
       .help = "s, the exposure of every render (cross-validated over {0.6 ... 1.4})",
       .ref = "Bonneel et al. 2009 sec. 4.2: s = 1.4", .flag = "illumination-scale"});
    v("jitter_deg", s.jitter_deg,
      {.min = 0, .max = 45, .unit = "deg",
       .help = "view and light directions jittered by U[-jitter, jitter] in both axes",
       .ref = "Bonneel et al. 2009 sec. 4.2: 2.5"});
    v("flash_elevation_deg", s.flash_elevation_deg,
      {.min = -45, .max = 45, .unit = "deg",
       .help = "the flash above the lens seen from the head, before jitter",
       .ref = "ours: 'a flash near the lens' (sec. 4.2); a pop-up flash 10 cm above the "
              "lens at 1 m"});
    v("vertical_fov_deg", s.vertical_fov_deg,
      {.min = 1, .max = 120, .unit = "deg", .help = "field of view of the back view",
       .ref = "ours"});
    v("ranges", s.ranges);
    v("feature", s.feature);
    v("thumbnails", s.thumbnails,
      {.help = "store a small sRGB thumbnail of every render", .flag = "thumbnails"});
    v("thumbnail_width", s.thumbnail_width,
      {.min = 8, .max = 640, .unit = "px", .help = "thumbnail width (height keeps the aspect)"});
  }
  // The ranges above; throws InvalidArgument naming appearance_db.<field>.
  void validate() const;
};

// One traced geometry: the jittered view and flash, and the noise level.
struct AppearanceConfiguration {
  int index = 0;
  float view_yaw_deg = 0;      // about the world up, from the back view
  float view_pitch_deg = 0;    // about the camera's right
  float flash_elevation_deg = 0;
  float flash_azimuth_deg = 0;
  float noise = 0;             // N_g
  std::uint64_t noise_seed = 0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("index", s.index);
    v("view_yaw_deg", s.view_yaw_deg, {.unit = "deg"});
    v("view_pitch_deg", s.view_pitch_deg, {.unit = "deg"});
    v("flash_elevation_deg", s.flash_elevation_deg, {.unit = "deg"});
    v("flash_azimuth_deg", s.flash_azimuth_deg, {.unit = "deg"});
    v("noise", s.noise);
    v("noise_seed", s.noise_seed);
  }
};

// Configuration c of options (a function of seed and c only).
AppearanceConfiguration appearance_configuration(const AppearanceDatabaseOptions& options, int c);
// The configuration sample i belongs to: floor(i C / N).
int appearance_sample_configuration(const AppearanceDatabaseOptions& options, std::size_t i);
// Sample i's parameters (its noise is its configuration's).
AppearanceParams appearance_sample_params(const AppearanceDatabaseOptions& options,
                                          std::size_t i);

// The hairstyle a database was rendered from, as the header records it.
struct AppearanceHairstyle {
  std::string name;   // the file's stem, or the generator's style
  std::string path;   // absolute, as given to build-db ("" when built in memory)
  std::string head;   // the head mesh's path ("" = none or in memory)
  std::uint64_t strands = 0;
  std::uint64_t points = 0;
  std::uint64_t fingerprint = 0;  // appearance_fingerprint(strands)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("name", s.name);
    v("path", s.path);
    v("head", s.head);
    v("strands", s.strands);
    v("points", s.points);
    v("fingerprint", s.fingerprint);
  }
};

// A hash of the strands' points (SplitMix64 over the float bits): whether a
// hairstyle file found again is the one a database was built from.
std::uint64_t appearance_fingerprint(const Strands& strands);

struct AppearanceSample {
  int configuration = 0;
  AppearanceParams params;
  ColorSignature feature;
};

struct AppearanceDatabase {
  int format_version = kAppearanceDatabaseFormatVersion;
  int renderer_version = kHairRendererVersion;
  AppearanceHairstyle hairstyle;
  AppearanceDatabaseOptions options;
  std::vector<AppearanceSample> samples;
  // With options.thumbnails: sRGB, thumbnail_size(), one per sample.
  std::vector<std::vector<std::uint8_t>> thumbnails;

  bool complete() const { return samples.size() == std::size_t(options.samples); }
  std::pair<int, int> thumbnail_size() const;
};

// Writes atomically (util/atomic_file.h). Throws IoError.
void write_appearance_database(const AppearanceDatabase& db, const std::filesystem::path& path);
// Throws IoError naming the file and byte offset for anything malformed, and
// InvalidData for another format or renderer version ("rebuild it").
AppearanceDatabase read_appearance_database(const std::filesystem::path& path);

// The back view of configuration c: frame_box from -z (the back of the head)
// rotated by the configuration's yaw and pitch, at the options' size.
Camera appearance_camera(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                         const AppearanceDatabaseOptions& options,
                         const AppearanceConfiguration& configuration);

// The render options of a sample under a configuration: its parameters,
// blue background, the flash of the configuration, exposure s.
HairRenderOptions appearance_sample_render_options(const AppearanceDatabaseOptions& options,
                                                   const AppearanceConfiguration& configuration,
                                                   const AppearanceParams& params);

// The hair pixels of a database render: Bonneel sec. 4.2's rule (not blue,
// then a 3x3 erosion; hair_feature.h) and, ours, only where a camera ray
// hits a fibre first in at least half of the pixel's samples: the head is
// not hair. Bonneel's models (80k-120k strands) hide the head; ours are
// sparser, and a user's mask of a photo selects hair, not skin.
Image appearance_render_mask(const HairImage& image);
// The feature of a database render under that mask.
ColorSignature appearance_render_feature(const HairImage& image, const HairFeatureOptions& options);

// Called after new samples were added (with the database so far) at most
// every `checkpoint_seconds` and at the end of every configuration; the CLI
// writes the file there, so an interrupted build loses only the samples
// since the last call.
struct AppearanceBuildCallbacks {
  std::function<void(const AppearanceDatabase&)> checkpoint;
  double checkpoint_seconds = 5.0;
};

// Renders the samples of `db` that are missing (db.samples.size() to
// db.options.samples): pass a fresh database (hairstyle and options set) or a
// partial one read back from a file (resume). The strands and head must be
// the hairstyle's (the fingerprint is checked). Throws InvalidArgument for
// bad options and InvalidData when the strands are not the database's.
// Report: stage times (trace, shade, feature), counters (samples,
// configurations), events appearance.resumed (from).
void build_appearance_database(AppearanceDatabase& db, const Strands& strands,
                               const TriMesh* head, const AppearanceBuildCallbacks& callbacks = {},
                               Report* report = nullptr);

// The geometry of a database's hairstyle (for refinement and pictures).
struct AppearanceHairstyleGeometry {
  Strands strands;
  std::optional<TriMesh> head;
};
// Reads it from the paths the header records, or from hair / head when
// given. Throws InvalidArgument (naming "hair") when the file is gone and
// InvalidData when its points are not the database's (fingerprint).
AppearanceHairstyleGeometry read_appearance_hairstyle(const AppearanceDatabase& db,
                                                      const std::string& hair = "",
                                                      const std::string& head = "");

// The render of one sample of `db` (for thumbnails, tests and the
// estimate's pictures): traced afresh, linear RGB with alpha.
HairImage render_appearance_sample(const AppearanceDatabase& db, const Strands& strands,
                                   const TriMesh* head, int configuration,
                                   const AppearanceParams& params);
// The same under any configuration (held-out jitter, a moved light); its
// noise is params.noise.
HairImage render_appearance_sample(const AppearanceDatabase& db, const Strands& strands,
                                   const TriMesh* head, AppearanceConfiguration configuration,
                                   const AppearanceParams& params);

}  // namespace hairfab
