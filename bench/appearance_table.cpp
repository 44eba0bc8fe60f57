// The evaluation of docs/appearance.md (Bonneel et al. 2009 on known
// answers; not a Google Benchmark program). It builds a database of a
// generated straight hairstyle on the parametric head, times the build, and
// estimates held-out synthetic photos rendered with parameters not in the
// database:
//   seeds     other parameter draws and other view / flash jitter
//   light     as seeds, the flash moved by up to +-15 deg in both axes
//   hairstyle a similar straight hairstyle (other generator seed and count)
//   jpeg      as seeds, sensor noise (sigma 2/255 in sRGB) and a JPEG (q 85)
// and prints the recovered-parameter errors (median and 90th percentile),
// delta with and without --refine, Bonneel's r = delta_12 / delta_1P, the
// timings, and the sensitivity curves of Fig. 8 (CSV, plotted by
// bench/plot_appearance_sensitivity.py).
//
//   appearance_table [--samples N] [--res WxH] [--held-out K] [--refine K]
//                    [--db PATH] [--csv FILE] [--json FILE]
// --db reuses (or writes) the database file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hairfab/appearance/appearance_database.h"
#include "hairfab/appearance/appearance_estimate.h"
#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/io/image_io.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/util/json.h"
#include "hairfab/util/log.h"
#include "hairfab/util/progress.h"
#include "hairfab/util/timer.h"

using namespace hairfab;

namespace {

struct Args {
  int samples = 1000;
  int width = 640, height = 480;
  int held_out = 12;
  int refine = 4;
  std::string db, csv, json;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", k.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--samples") a.samples = std::atoi(next().c_str());
    else if (k == "--res") {
      const std::string v = next();
      if (std::sscanf(v.c_str(), "%dx%d", &a.width, &a.height) != 2) std::exit(2);
    } else if (k == "--held-out") a.held_out = std::atoi(next().c_str());
    else if (k == "--refine") a.refine = std::atoi(next().c_str());
    else if (k == "--db") a.db = next();
    else if (k == "--csv") a.csv = next();
    else if (k == "--json") a.json = next();
    else {
      std::fprintf(stderr, "unknown argument %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double x = q * double(v.size() - 1);
  const std::size_t i = std::size_t(x);
  return i + 1 < v.size() ? v[i] + (x - double(i)) * (v[i + 1] - v[i]) : v[i];
}

Strands straight(std::uint64_t seed, std::size_t count, const ParametricHead& head) {
  HairstyleOptions o;
  o.style = HairStyle::kStraight;
  o.count = count;
  o.points_per_strand = 32;
  o.seed = seed;
  return generate_hairstyle(o, head);
}

// The errors of one estimate against the truth.
struct Errors {
  double melanin = 0;  // |(m_hat1, m_hat2) - truth| (Euclidean)
  double colour = 0;   // mean |exp(-A) - truth's| over RGB: the fibre colour the melanins give
  double lobes = 0;    // mean |alpha - truth| over R, TT, TRT (deg)
  double noise = 0;    // |N_g - truth|
};
double fibre_colour_error(const AppearanceParams& a, const AppearanceParams& b) {
  return double((fibre_transmittance(a) - fibre_transmittance(b)).cwiseAbs().mean());
}
Errors errors(const AppearanceParams& e, const AppearanceParams& t) {
  return {std::hypot(e.eumelanin_hat - t.eumelanin_hat, e.pheomelanin_hat - t.pheomelanin_hat),
          fibre_colour_error(e, t),
          (std::abs(e.alpha_r_deg - t.alpha_r_deg) + std::abs(e.alpha_tt_deg - t.alpha_tt_deg) +
           std::abs(e.alpha_trt_deg - t.alpha_trt_deg)) /
              3.0,
          std::abs(e.noise - t.noise)};
}

// Sensor noise in sRGB and a JPEG round trip of a linear render.
Image degrade(const Image& linear, std::uint64_t seed) {
  Image srgb(linear.width, linear.height, 3);
  Rng rng(seed);
  for (std::size_t i = 0; i < srgb.data.size(); ++i)
    srgb.data[i] = std::clamp(
        linear_to_srgb(std::clamp(linear.data[i], 0.f, 1.f)) + float(rng.normal() * 2.0 / 255), 0.f,
        1.f);
  const std::filesystem::path jpg =
      std::filesystem::temp_directory_path() / ("hairfab_appearance_" + std::to_string(seed) + ".jpg");
  io::write_image(srgb, jpg);  // OpenCV's default JPEG quality, 95
  Image back = io::read_image(jpg);
  std::filesystem::remove(jpg);
  return back;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  set_log_level(LogLevel::kWarning);
  const ParametricHead head_model;
  const TriMesh head = head_model.mesh(24);
  const Strands hair = straight(1, 10000, head_model);
  const Strands similar = straight(2, 8000, head_model);

  // --- the database and its build time --------------------------------------
  AppearanceDatabase db;
  double build_seconds = NAN;
  if (!args.db.empty() && std::filesystem::exists(args.db)) {
    db = read_appearance_database(args.db);
  } else {
    db.options.samples = args.samples;
    db.options.width = args.width;
    db.options.height = args.height;
    db.hairstyle.name = "straight-10k";
    db.hairstyle.strands = hair.num_strands();
    db.hairstyle.points = hair.num_points();
    db.hairstyle.fingerprint = appearance_fingerprint(hair);
    Report report;
    Timer t;
    build_appearance_database(db, hair, &head, {}, &report);
    build_seconds = t.seconds();
    // 5,000 samples: the traces of 24 configurations and 5,000 shades and features.
    const double per_trace = report.stage_seconds("trace") / double(report.counter("configurations_traced"));
    const double per_sample =
        (report.stage_seconds("shade") + report.stage_seconds("feature")) / db.options.samples;
    std::printf("build: %d samples, %lld configurations in %.1f s (trace %.2f s per configuration, "
                "shade + feature %.1f ms per sample): 5000 samples, 24 configurations in %.1f min\n",
                db.options.samples, (long long)report.counter("configurations_traced"), build_seconds,
                per_trace, 1e3 * per_sample, (24 * per_trace + 5000 * per_sample) / 60);
    if (!args.db.empty()) write_appearance_database(db, args.db);
  }
  const std::vector<AppearanceDatabase> dbs{db};
  const AppearanceMatcher matcher(dbs);
  AppearanceDatabase unchecked = db;  // renders another hairstyle with db's settings
  unchecked.hairstyle.fingerprint = 0;

  // --- held-out photos ---------------------------------------------------------
  struct Case {
    const char* name;
    const char* what;
  };
  const Case cases[] = {{"seeds", "other parameters and jitter"},
                        {"light", "flash moved up to +-15 deg"},
                        {"hairstyle", "similar straight hairstyle, not in the database"},
                        {"jpeg", "sensor noise + JPEG"}};
  AppearanceDatabaseOptions held_options = db.options;
  held_options.seed = 424242;  // other jitter, noise seeds and parameters
  Json out = Json::object();
  std::vector<double> ratios, search_ms, refine_s;
  std::printf("\n| held-out case | photos | melanin (m_hat) error median / p90 | fibre colour error "
              "median / p90 | lobe error median / p90 (deg) | noise error median / p90 | delta NN "
              "median | refined: colour median, lobes median, delta median (NN delta of the same "
              "photos) |\n|---|---|---|---|---|---|---|---|\n");
  Image first_photo;
  ColorSignature first_feature;
  AppearanceMatch first_match;
  Progress progress("held-out photos", std::uint64_t(4 * args.held_out));
  for (int ci = 0; ci < 4 && args.held_out > 0; ++ci) {
    std::vector<double> mel, col, lob, noi, delta, rcol, rlob, rdelta;
    for (int j = 0; j < args.held_out; ++j) {
      const std::size_t item = std::size_t(1000 * (ci + 1) + j);
      const int c = int(Rng::for_item(77, item).uniform() * db.options.configurations);
      AppearanceConfiguration conf = appearance_configuration(held_options, c);
      AppearanceParams truth = appearance_sample_params(held_options, item % std::size_t(held_options.samples));
      truth.noise = conf.noise;
      if (ci == 1) {
        Rng rng = Rng::for_item(99, item);
        conf.flash_elevation_deg += float(rng.uniform(-15, 15));
        conf.flash_azimuth_deg += float(rng.uniform(-15, 15));
      }
      const HairImage render = render_appearance_sample(unchecked, ci == 2 ? similar : hair, &head,
                                                         conf, truth);
      const Image mask = appearance_render_mask(render);
      Image photo = render.color;
      PhotoEncoding encoding = PhotoEncoding::kLinear;
      if (ci == 3) photo = degrade(render.color, item), encoding = PhotoEncoding::kSrgb;
      const PreparedPhoto prepared = prepare_appearance_photo(photo, encoding, &mask, std::nullopt,
                                                              std::nullopt, db.options.width,
                                                              db.options.height,
                                                              std::size_t(db.options.feature.min_pixels));
      const ColorSignature feature = hair_color_signature(prepared.rgb, prepared.mask, db.options.feature);
      Timer search;
      const AppearanceMatches m = matcher.match(feature, 2);
      search_ms.push_back(1e3 * search.seconds());
      ratios.push_back(m.neighbour_ratio);
      const AppearanceParams& est = db.samples[m.overall[0].sample].params;
      const Errors e = errors(est, truth);
      mel.push_back(e.melanin), col.push_back(e.colour), lob.push_back(e.lobes),
          noi.push_back(e.noise);
      delta.push_back(m.overall[0].distance);
      if (ci == 0 && j == 0) first_photo = prepared.rgb, first_feature = feature, first_match = m.overall[0];
      if (j < args.refine) {
        const AppearanceRefinement r =
            refine_appearance(db, hair, &head, m.overall[0].sample, feature);
        const Errors re = errors(r.params, truth);
        rcol.push_back(re.colour), rlob.push_back(re.lobes), rdelta.push_back(r.distance);
        refine_s.push_back(r.seconds);
      }
      progress.advance();
    }
    const std::vector<double> nn_of_refined(delta.begin(), delta.begin() + long(rdelta.size()));
    std::printf("| %s (%s) | %d | %.3f / %.3f | %.3f / %.3f | %.1f / %.1f | %.2f / %.2f | %.2f | "
                "%.3f, %.1f, %.2f (%.2f) |\n",
                cases[ci].name, cases[ci].what, args.held_out, quantile(mel, 0.5), quantile(mel, 0.9),
                quantile(col, 0.5), quantile(col, 0.9), quantile(lob, 0.5), quantile(lob, 0.9),
                quantile(noi, 0.5), quantile(noi, 0.9), quantile(delta, 0.5), quantile(rcol, 0.5),
                quantile(rlob, 0.5), quantile(rdelta, 0.5), quantile(nn_of_refined, 0.5));
    out[cases[ci].name] = {{"melanin", {quantile(mel, 0.5), quantile(mel, 0.9)}},
                           {"colour", {quantile(col, 0.5), quantile(col, 0.9)}},
                           {"lobes_deg", {quantile(lob, 0.5), quantile(lob, 0.9)}},
                           {"noise", {quantile(noi, 0.5), quantile(noi, 0.9)}},
                           {"delta_nn_median", quantile(delta, 0.5)},
                           {"refined_colour_median", quantile(rcol, 0.5)},
                           {"refined_lobes_median", quantile(rlob, 0.5)},
                           {"refined_delta_median", quantile(rdelta, 0.5)},
                           {"nn_delta_of_refined_median", quantile(nn_of_refined, 0.5)}};
  }
  progress.finish();
  std::vector<double> finite;
  for (double r : ratios)
    if (std::isfinite(r)) finite.push_back(r);
  double mean = 0;
  for (double r : finite) mean += r / double(finite.size());
  std::printf("\nr = delta_12 / delta_1P over %zu photos: min %.2f, median %.2f, mean %.2f, max %.2f "
              "(Bonneel et al.: 0.22-1.08, mean 0.62)\n",
              finite.size(), quantile(finite, 0), quantile(finite, 0.5), mean, quantile(finite, 1));
  std::printf("search over %zu samples: median %.1f ms; refine: median %.1f s (max %.1f s)\n",
              db.samples.size(), quantile(search_ms, 0.5), quantile(refine_s, 0.5), quantile(refine_s, 1));
  out["r"] = {{"min", quantile(finite, 0)}, {"median", quantile(finite, 0.5)}, {"mean", mean},
              {"max", quantile(finite, 1)}};
  out["search_ms_median"] = quantile(search_ms, 0.5);
  out["refine_s_median"] = quantile(refine_s, 0.5);
  out["build_seconds"] = build_seconds;
  out["samples"] = db.samples.size();

  // --- Fig. 8: delta as one parameter varies around the estimate -----------------
  if (!args.csv.empty()) {
    std::ofstream csv(args.csv);
    csv << "parameter,value,delta,estimate\n";
    const AppearanceSample& nn = db.samples[first_match.sample];
    const AppearanceRanges& r = db.options.ranges;
    struct Axis { const char* name; float lo, hi; float AppearanceParams::*field; };
    const Axis axes[] = {{"eumelanin_hat", 0.f, 1.f, &AppearanceParams::eumelanin_hat},
                         {"pheomelanin_hat", 0.f, 1.f, &AppearanceParams::pheomelanin_hat},
                         {"alpha_r_deg", r.lobe_min_deg, r.lobe_max_deg, &AppearanceParams::alpha_r_deg},
                         {"alpha_tt_deg", r.lobe_min_deg, r.lobe_max_deg, &AppearanceParams::alpha_tt_deg},
                         {"alpha_trt_deg", r.lobe_min_deg, r.lobe_max_deg, &AppearanceParams::alpha_trt_deg},
                         {"noise", r.noise_min, r.noise_max, &AppearanceParams::noise}};
    constexpr int kSteps = 21;
    Progress sweep("sensitivity", 6 * kSteps);
    for (const Axis& axis : axes)
      for (int k = 0; k < kSteps; ++k) {
        AppearanceParams p = nn.params;
        p.*axis.field = axis.lo + (axis.hi - axis.lo) * float(k) / float(kSteps - 1);
        const HairImage image = render_appearance_sample(db, hair, &head, nn.configuration, p);
        const double d =
            earth_movers_distance(appearance_render_feature(image, db.options.feature), first_feature);
        csv << axis.name << "," << p.*axis.field << "," << d << "," << nn.params.*axis.field << "\n";
        sweep.advance();
      }
  }
  if (!args.json.empty()) write_json_file(out, args.json);
  return 0;
}
