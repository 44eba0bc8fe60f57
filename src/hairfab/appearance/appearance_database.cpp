// Bonneel et al. 2009's synthetic dataset; see appearance_database.h.
#include "hairfab/appearance/appearance_database.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/render/dual_reshade.h"
#include "hairfab/render/framing.h"
#include "hairfab/render/hair_scene.h"
#include "hairfab/strands/geometric_noise.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"
#include "hairfab/util/json.h"
#include "hairfab/util/options.h"
#include "hairfab/util/progress.h"
#include "hairfab/util/timer.h"

namespace hairfab {
namespace {

constexpr char kMagic[8] = {'H', 'F', 'A', 'P', 'P', 'D', 'B', '\n'};
// Separate random streams for the configurations and the samples.
constexpr std::uint64_t kConfigurationStream = 0x6a09e667f3bcc909ull;
constexpr std::uint64_t kNoiseSeedStream = 0xbb67ae8584caa73bull;
// A JSON header larger than this is not ours (the real one is ~3 kB).
constexpr std::uint32_t kMaxHeaderBytes = 1u << 20;

float uniform_symmetric(Rng& rng, float half_width) {
  return float(rng.uniform(-half_width, half_width));
}

Json header_json(const AppearanceDatabase& db) {
  Json j;
  j["format"] = "hairfab appearance database";
  j["format_version"] = db.format_version;
  j["renderer_version"] = db.renderer_version;
  j["hairstyle"] = to_json(db.hairstyle);
  j["options"] = to_json(db.options);
  return j;
}

// sRGB bytes of a box-filtered thumbnail of a linear image.
std::vector<std::uint8_t> make_thumbnail(const Image& color, int tw, int th) {
  std::vector<std::uint8_t> out(std::size_t(tw) * th * 3);
  for (int ty = 0; ty < th; ++ty)
    for (int tx = 0; tx < tw; ++tx) {
      const int x0 = tx * color.width / tw, x1 = std::max(x0 + 1, (tx + 1) * color.width / tw);
      const int y0 = ty * color.height / th, y1 = std::max(y0 + 1, (ty + 1) * color.height / th);
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) sum += std::clamp(color.at(x, y, c), 0.f, 1.f);
        const double linear = sum / double((x1 - x0) * (y1 - y0));
        const double srgb =
            linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
        out[(std::size_t(ty) * tw + tx) * 3 + c] = std::uint8_t(std::lround(255 * srgb));
      }
    }
  return out;
}

}  // namespace

void AppearanceDatabaseOptions::validate() const {
  validate_fields(*this, "appearance_db");
  ranges.validate("appearance_db.ranges");
  if (configurations > samples)
    throw InvalidArgument("appearance_db.configurations",
                          "must not exceed samples (" + std::to_string(samples) + ")");
}

std::pair<int, int> AppearanceDatabase::thumbnail_size() const {
  const int w = std::min(options.thumbnail_width, options.width);
  return {w, std::max(1, int(std::lround(double(w) * options.height / options.width)))};
}

AppearanceConfiguration appearance_configuration(const AppearanceDatabaseOptions& options,
                                                 int c) {
  Rng rng = Rng::for_item(options.seed ^ kConfigurationStream, std::uint64_t(c));
  AppearanceConfiguration out;
  out.index = c;
  out.view_yaw_deg = uniform_symmetric(rng, options.jitter_deg);
  out.view_pitch_deg = uniform_symmetric(rng, options.jitter_deg);
  out.flash_elevation_deg = options.flash_elevation_deg + uniform_symmetric(rng, options.jitter_deg);
  out.flash_azimuth_deg = uniform_symmetric(rng, options.jitter_deg);
  // Stratified: configuration c draws from the c-th slice of the range.
  const double slice = (options.ranges.noise_max - options.ranges.noise_min) /
                       double(options.configurations);
  out.noise = float(options.ranges.noise_min + slice * (c + rng.uniform()));
  out.noise_seed = splitmix64(options.seed ^ kNoiseSeedStream ^ std::uint64_t(c));
  return out;
}

int appearance_sample_configuration(const AppearanceDatabaseOptions& options, std::size_t i) {
  return int(i * std::size_t(options.configurations) / std::size_t(options.samples));
}

AppearanceParams appearance_sample_params(const AppearanceDatabaseOptions& options,
                                          std::size_t i) {
  Rng rng = Rng::for_item(options.seed, i);
  const int c = appearance_sample_configuration(options, i);
  return sample_appearance_params(rng, options.ranges, appearance_configuration(options, c).noise);
}

std::uint64_t appearance_fingerprint(const Strands& strands) {
  std::uint64_t h = splitmix64(strands.num_strands());
  for (const auto& p : strands.points)
    for (int k = 0; k < 3; ++k) h = splitmix64(h ^ std::bit_cast<std::uint32_t>(p[k]));
  return h;
}

Camera appearance_camera(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                         const AppearanceDatabaseOptions& options,
                         const AppearanceConfiguration& configuration) {
  constexpr double kDeg = M_PI / 180.0;
  // From the head towards the eye: the back (-z), yawed about +y, then
  // pitched about the view's right (x for the back view).
  const Eigen::Vector3d back = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d direction =
      Eigen::AngleAxisd(configuration.view_yaw_deg * kDeg, Eigen::Vector3d::UnitY()) *
      (Eigen::AngleAxisd(configuration.view_pitch_deg * kDeg, Eigen::Vector3d::UnitX()) * back);
  FramingOptions framing;
  framing.vertical_fov_deg = options.vertical_fov_deg;
  return frame_box(lo, hi, direction, options.width, options.height, framing);
}

HairRenderOptions appearance_sample_render_options(const AppearanceDatabaseOptions& options,
                                                   const AppearanceConfiguration& configuration,
                                                   const AppearanceParams& params) {
  HairRenderOptions base;
  base.integrator = HairIntegrator::kDual;  // Bonneel sec. 3.1: Zinke et al.'s dual scattering
  base.samples_per_pixel = options.samples_per_pixel;
  base.flash_elevation_deg = configuration.flash_elevation_deg;
  base.flash_azimuth_deg = configuration.flash_azimuth_deg;
  base.background = Rgb(0.f, 0.f, 1.f);  // sec. 4.2: rendered against blue
  base.exposure = options.illumination_scale;
  return appearance_render_options(params, base);
}

namespace {

// The strands of a configuration: eq. 1 noise at its level and seed.
Strands configuration_strands(const Strands& strands, const AppearanceConfiguration& c) {
  GeometricNoiseOptions noise;
  noise.amplitude = c.noise;
  noise.seed = c.noise_seed;
  return add_geometric_noise(strands, noise);
}

void check_hairstyle(const AppearanceDatabase& db, const Strands& strands) {
  if (db.hairstyle.fingerprint != 0 && appearance_fingerprint(strands) != db.hairstyle.fingerprint)
    throw InvalidData("the strands given are not the hairstyle the appearance database was "
                      "built from ('" +
                      db.hairstyle.name + "', " + std::to_string(db.hairstyle.strands) +
                      " strands)");
}

}  // namespace

Image appearance_render_mask(const HairImage& image) {
  Image mask = blue_background_mask(image.color);
  for (std::size_t i = 0; i < mask.data.size(); ++i)
    if (!(image.hair_alpha.data[i] >= 0.5f)) mask.data[i] = 0.f;
  return mask;
}

ColorSignature appearance_render_feature(const HairImage& image, const HairFeatureOptions& options) {
  return hair_color_signature(image.color, appearance_render_mask(image), options);
}

AppearanceHairstyleGeometry read_appearance_hairstyle(const AppearanceDatabase& db,
                                                      const std::string& hair,
                                                      const std::string& head) {
  const std::string hair_path = !hair.empty() ? hair : db.hairstyle.path;
  const std::string head_path = !head.empty() ? head : db.hairstyle.head;
  if (hair_path.empty() || !std::filesystem::exists(hair_path))
    throw InvalidArgument("hair",
                          "the hairstyle '" + db.hairstyle.name + "' of the database is needed" +
                              (hair_path.empty() ? std::string() : " (" + hair_path + " is gone)") +
                              ": give its file (--hair)",
                          InvalidArgument::kSentence);
  AppearanceHairstyleGeometry out{io::read_strands(hair_path), std::nullopt};
  if (appearance_fingerprint(out.strands) != db.hairstyle.fingerprint)
    throw InvalidData(hair_path + " is not the hairstyle the appearance database '" +
                      db.hairstyle.name + "' was built from (its points differ)");
  if (!head_path.empty()) out.head = io::read_mesh(head_path);
  return out;
}

HairImage render_appearance_sample(const AppearanceDatabase& db, const Strands& strands,
                                   const TriMesh* head, int configuration,
                                   const AppearanceParams& params) {
  db.options.validate();
  return render_appearance_sample(db, strands, head,
                                  appearance_configuration(db.options, configuration), params);
}

HairImage render_appearance_sample(const AppearanceDatabase& db, const Strands& strands,
                                   const TriMesh* head, AppearanceConfiguration configuration,
                                   const AppearanceParams& params) {
  db.options.validate();
  params.validate();
  check_hairstyle(db, strands);
  configuration.noise = params.noise;
  const HairScene scene(configuration_strands(strands, configuration), head);
  const auto [lo, hi] = scene.bounds();
  const Camera camera =
      appearance_camera(lo.cast<double>(), hi.cast<double>(), db.options, configuration);
  return render_hair(scene, camera,
                     appearance_sample_render_options(db.options, configuration, params));
}

void build_appearance_database(AppearanceDatabase& db, const Strands& strands,
                               const TriMesh* head, const AppearanceBuildCallbacks& callbacks,
                               Report* report) {
  const AppearanceDatabaseOptions& options = db.options;
  options.validate();
  check_hairstyle(db, strands);
  const std::size_t total = std::size_t(options.samples);
  if (db.samples.size() > total)
    throw InvalidData("the appearance database holds " + std::to_string(db.samples.size()) +
                      " samples, more than its " + std::to_string(total));
  Report local;
  Report& r = report ? *report : local;
  if (!db.samples.empty() && db.samples.size() < total)
    r.add_event("appearance.resumed", {{"from", std::int64_t(db.samples.size())}});
  const auto [tw, th] = db.thumbnail_size();
  Progress progress("appearance database", total - db.samples.size());
  Timer since_checkpoint;
  std::size_t checkpointed = db.samples.size();
  const auto checkpoint = [&] {
    if (!callbacks.checkpoint || db.samples.size() == checkpointed) return;
    callbacks.checkpoint(db);
    checkpointed = db.samples.size();
    since_checkpoint.reset();
  };
  double trace_s = 0, shade_s = 0, feature_s = 0;
  int configurations_traced = 0;
  while (db.samples.size() < total) {
    const std::size_t first = db.samples.size();
    const int ci = appearance_sample_configuration(options, first);
    const AppearanceConfiguration configuration = appearance_configuration(options, ci);
    Timer trace;
    const HairScene scene(configuration_strands(strands, configuration), head);
    const auto [lo, hi] = scene.bounds();
    const Camera camera =
        appearance_camera(lo.cast<double>(), hi.cast<double>(), options, configuration);
    const DualReshader reshader(
        scene, camera,
        appearance_sample_render_options(options, configuration,
                                         appearance_sample_params(options, first)));
    trace_s += trace.seconds();
    ++configurations_traced;
    for (std::size_t i = first; i < total && appearance_sample_configuration(options, i) == ci;
         ++i) {
      AppearanceSample sample;
      sample.configuration = ci;
      sample.params = appearance_sample_params(options, i);
      Timer shade;
      const HairImage image =
          reshader.shade(appearance_sample_render_options(options, configuration, sample.params));
      shade_s += shade.seconds();
      Timer feature;
      try {
        sample.feature = appearance_render_feature(image, options.feature);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument("appearance_db",
                              "the render of sample " + std::to_string(i) + " (configuration " +
                                  std::to_string(ci) + ") has too little hair in view (" +
                                  e.what() + "): render larger or frame the hair",
                              InvalidArgument::kSentence);
      }
      feature_s += feature.seconds();
      db.samples.push_back(std::move(sample));
      if (options.thumbnails) db.thumbnails.push_back(make_thumbnail(image.color, tw, th));
      progress.advance();
      if (since_checkpoint.seconds() >= callbacks.checkpoint_seconds) checkpoint();
    }
    checkpoint();  // every configuration's end
  }
  r.add_stage("trace", trace_s);
  r.add_stage("shade", shade_s);
  r.add_stage("feature", feature_s);
  r.set_counter("samples", std::int64_t(db.samples.size()));
  r.set_counter("configurations_traced", configurations_traced);
}

// --- file ------------------------------------------------------------------

void write_appearance_database(const AppearanceDatabase& db, const std::filesystem::path& path) {
  std::string out(kMagic, sizeof kMagic);
  const std::string header = header_json(db).dump();
  io::append_pod(out, std::uint32_t(header.size()));
  out += header;
  io::append_pod(out, std::uint64_t(db.samples.size()));
  for (const AppearanceSample& s : db.samples) {
    io::append_pod(out, std::uint32_t(s.configuration));
    for (float v : {s.params.eumelanin_hat, s.params.pheomelanin_hat, s.params.alpha_r_deg,
                    s.params.alpha_tt_deg, s.params.alpha_trt_deg, s.params.noise})
      io::append_pod(out, v);
    io::append_pod(out, std::uint32_t(s.feature.size()));
    for (std::size_t k = 0; k < s.feature.size(); ++k) {
      io::append_pod_array(out, s.feature.colors[k].data(), 3);
      io::append_pod(out, s.feature.weights[k]);
    }
  }
  if (db.options.thumbnails) {
    if (db.thumbnails.size() != db.samples.size())
      throw InternalError("appearance database: one thumbnail per sample expected");
    const auto [tw, th] = db.thumbnail_size();
    io::append_pod(out, std::uint32_t(tw));
    io::append_pod(out, std::uint32_t(th));
    for (const auto& t : db.thumbnails) out.append(reinterpret_cast<const char*>(t.data()), t.size());
  }
  write_bytes_atomically(path, out);
}

AppearanceDatabase read_appearance_database(const std::filesystem::path& path) {
  const io::MappedFile file(path);
  io::ByteReader in(file.bytes(), path.string());
  const auto magic = in.read_bytes(sizeof kMagic, "the magic bytes");
  if (std::memcmp(magic.data(), kMagic, sizeof kMagic) != 0)
    in.fail_at(0, "not a hairfab appearance database (expected the magic bytes \"HFAPPDB\")");
  const std::size_t header_at = in.offset();
  const auto header_bytes = in.read<std::uint32_t>("the header length");
  if (header_bytes > kMaxHeaderBytes)
    in.fail_at(header_at, "header length " + std::to_string(header_bytes) + " is absurd");
  const auto header_text = in.read_bytes(header_bytes, "the JSON header");
  AppearanceDatabase db;
  Json header;
  try {
    header = Json::parse(header_text.begin(), header_text.end());
  } catch (const Json::exception& e) {
    in.fail_at(header_at + 4, std::string("the JSON header does not parse: ") + e.what());
  }
  const auto integer = [&](const char* key) {
    if (!header.contains(key) || !header[key].is_number_integer())
      in.fail_at(header_at + 4, std::string("the JSON header has no integer \"") + key + "\"");
    return header[key].get<long long>();
  };
  db.format_version = int(integer("format_version"));
  db.renderer_version = int(integer("renderer_version"));
  if (db.format_version != kAppearanceDatabaseFormatVersion)
    throw InvalidData(path.string() + ": appearance database format version " +
                      std::to_string(db.format_version) + ", this hairfab reads version " +
                      std::to_string(kAppearanceDatabaseFormatVersion) + " (rebuild it with "
                      "`hairfab appearance build-db`)");
  if (db.renderer_version != kHairRendererVersion)
    throw InvalidData(path.string() + ": rendered by renderer version " +
                      std::to_string(db.renderer_version) + ", this hairfab renders version " +
                      std::to_string(kHairRendererVersion) +
                      ": its renders would differ (rebuild it with `hairfab appearance build-db`)");
  try {
    if (!header.contains("options") || !header.contains("hairstyle"))
      throw InvalidArgument("header", "needs \"options\" and \"hairstyle\"");
    options_from_json(db.options, header["options"]);
    db.options.validate();
    const Json& h = header["hairstyle"];
    db.hairstyle.name = h.value("name", "");
    db.hairstyle.path = h.value("path", "");
    db.hairstyle.head = h.value("head", "");
    db.hairstyle.strands = h.value("strands", std::uint64_t(0));
    db.hairstyle.points = h.value("points", std::uint64_t(0));
    db.hairstyle.fingerprint = h.value("fingerprint", std::uint64_t(0));
  } catch (const Error& e) {
    in.fail_at(header_at + 4, std::string("bad JSON header: ") + e.what());
  } catch (const Json::exception& e) {
    in.fail_at(header_at + 4, std::string("bad JSON header: ") + e.what());
  }
  const std::size_t count_at = in.offset();
  const auto count = in.read<std::uint64_t>("the sample count");
  if (count > std::uint64_t(db.options.samples))
    in.fail_at(count_at, "sample count " + std::to_string(count) + " exceeds the header's " +
                             std::to_string(db.options.samples));
  // The smallest record: configuration, 6 parameters, a count and one cluster.
  in.require_elements(count, 4 + 24 + 4 + 16, "samples");
  db.samples.resize(count);
  const std::size_t max_clusters = std::size_t(db.options.feature.clusters);
  for (std::size_t i = 0; i < count; ++i) {
    AppearanceSample& s = db.samples[i];
    const std::size_t at = in.offset();
    const auto configuration = in.read<std::uint32_t>("a sample's configuration");
    if (configuration != std::uint32_t(appearance_sample_configuration(db.options, i)))
      in.fail_at(at, "sample " + std::to_string(i) + " names configuration " +
                         std::to_string(configuration) + ", expected " +
                         std::to_string(appearance_sample_configuration(db.options, i)));
    s.configuration = int(configuration);
    for (float* v : {&s.params.eumelanin_hat, &s.params.pheomelanin_hat, &s.params.alpha_r_deg,
                     &s.params.alpha_tt_deg, &s.params.alpha_trt_deg, &s.params.noise})
      *v = in.read<float>("a sample's parameters");
    try {
      s.params.validate("sample " + std::to_string(i));
    } catch (const InvalidArgument& e) {
      in.fail_at(at + 4, e.what());
    }
    const std::size_t clusters_at = in.offset();
    const auto clusters = in.read<std::uint32_t>("a sample's cluster count");
    if (clusters == 0 || clusters > max_clusters)
      in.fail_at(clusters_at, "sample " + std::to_string(i) + " has " + std::to_string(clusters) +
                                  " clusters, expected 1 to " + std::to_string(max_clusters));
    in.require_elements(clusters, 16, "a sample's clusters");
    s.feature.colors.resize(clusters);
    s.feature.weights.resize(clusters);
    for (std::size_t k = 0; k < clusters; ++k) {
      for (int c = 0; c < 3; ++c) s.feature.colors[k][c] = in.read<float>("a cluster's Lab");
      s.feature.weights[k] = in.read<float>("a cluster's weight");
    }
    try {
      validate_signature(s.feature, "sample " + std::to_string(i));
    } catch (const Error& e) {
      in.fail_at(clusters_at, e.what());
    }
  }
  if (db.options.thumbnails && !in.at_end()) {
    const auto [tw, th] = db.thumbnail_size();
    const std::size_t at = in.offset();
    const auto w = in.read<std::uint32_t>("the thumbnail width");
    const auto h = in.read<std::uint32_t>("the thumbnail height");
    if (w != std::uint32_t(tw) || h != std::uint32_t(th))
      in.fail_at(at, "thumbnails of " + std::to_string(w) + "x" + std::to_string(h) +
                         ", the header implies " + std::to_string(tw) + "x" + std::to_string(th));
    db.thumbnails.resize(count);
    for (auto& t : db.thumbnails) in.read_array(t, std::size_t(tw) * th * 3, "a thumbnail");
  } else if (db.options.thumbnails && count > 0) {
    in.fail("the header promises thumbnails, the file has none");
  }
  if (!in.at_end())
    in.fail(std::to_string(in.remaining()) + " bytes after the last record");
  return db;
}

}  // namespace hairfab
