// Appearance from one flash photo; see appearance_estimate.h.
#include "hairfab/appearance/appearance_estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "hairfab/core/color_space.h"

#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/appearance/signature_search.h"
#include "hairfab/render/dual_reshade.h"
#include "hairfab/render/hair_scene.h"
#include "hairfab/strands/geometric_noise.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/progress.h"
#include "hairfab/util/timer.h"

namespace hairfab {
namespace {

std::string rect_text(const PixelRect& r) {
  return std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.width) + "," +
         std::to_string(r.height);
}

void check_rect(const PixelRect& r, const Image& photo, const std::string& option) {
  if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || r.x + r.width > photo.width ||
      r.y + r.height > photo.height)
    throw InvalidArgument(option,
                          "rectangle " + rect_text(r) + " is not inside the " +
                              std::to_string(photo.width) + "x" + std::to_string(photo.height) +
                              " photo",
                          InvalidArgument::kSentence);
}

// GrabCut's smoothness term keeps the background seen between strands at
// the fringe of the hair. Ours: a foreground pixel whose Lab colour is
// nearer one of the background's k-means centres than any of the
// foreground's is dropped (k = `clusters` each, on at most 20,000 pixels).
void drop_background_coloured(const Image& rgb, cv::Mat& hair, int clusters) {
  const auto lab_rows = [&](bool foreground) {
    std::vector<cv::Vec3f> rows;
    const std::size_t n = std::size_t(rgb.width) * rgb.height;
    std::size_t count = 0;
    for (std::size_t p = 0; p < n; ++p) count += (hair.data[p] != 0) == foreground;
    const std::size_t stride = std::max<std::size_t>(1, count / 20000);
    for (std::size_t p = 0, k = 0; p < n; ++p)
      if ((hair.data[p] != 0) == foreground && k++ % stride == 0) {
        const Eigen::Vector3f lab = linear_rgb_to_lab(
            Eigen::Vector3f(rgb.data[3 * p], rgb.data[3 * p + 1], rgb.data[3 * p + 2]).cwiseMin(1.f));
        rows.emplace_back(lab[0], lab[1], lab[2]);
      }
    return rows;
  };
  const auto centres = [&](std::vector<cv::Vec3f> rows) {
    cv::Mat labels, c;
    if (int(rows.size()) < clusters) return c;
    cv::setRNGSeed(1);  // deterministic k-means++ draws
    cv::kmeans(cv::Mat(rows).reshape(1), clusters, labels,
               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.1), 1,
               cv::KMEANS_PP_CENTERS, c);
    return c;
  };
  const cv::Mat fg = centres(lab_rows(true)), bg = centres(lab_rows(false));
  if (fg.empty() || bg.empty()) return;
  const auto nearest = [](const cv::Mat& c, const Eigen::Vector3f& lab) {
    float best = INFINITY;
    for (int k = 0; k < c.rows; ++k)
      best = std::min(best, float(std::pow(c.at<float>(k, 0) - lab[0], 2) +
                                  std::pow(c.at<float>(k, 1) - lab[1], 2) +
                                  std::pow(c.at<float>(k, 2) - lab[2], 2)));
    return best;
  };
  for (std::size_t p = 0, n = std::size_t(rgb.width) * rgb.height; p < n; ++p) {
    if (!hair.data[p]) continue;
    const Eigen::Vector3f lab = linear_rgb_to_lab(
        Eigen::Vector3f(rgb.data[3 * p], rgb.data[3 * p + 1], rgb.data[3 * p + 2]).cwiseMin(1.f));
    if (nearest(bg, lab) < nearest(fg, lab)) hair.data[p] = 0;
  }
}

cv::Mat as_mat(Image& image) {
  return cv::Mat(image.height, image.width, CV_32FC(image.channels), image.data.data());
}

}  // namespace

void PhotoPreprocessOptions::validate() const { validate_fields(*this, "photo"); }
void AppearanceRefineOptions::validate() const { validate_fields(*this, "refine"); }

PreparedPhoto prepare_appearance_photo(const Image& photo, PhotoEncoding encoding,
                                       const Image* mask,
                                       const std::optional<PixelRect>& mask_rect,
                                       const std::optional<PixelRect>& gray_card, int width,
                                       int height, std::size_t min_mask_pixels,
                                       const PhotoPreprocessOptions& options) {
  options.validate();
  if (photo.empty() || (photo.channels != 3 && photo.channels != 4))
    throw InvalidArgument("photo", "must be an RGB image", InvalidArgument::kSentence);
  for (float v : photo.data)
    if (!std::isfinite(v))
      throw InvalidArgument("photo", "has NaN or infinite pixels", InvalidArgument::kSentence);
  if (!mask && !mask_rect)
    throw InvalidArgument("mask", "a hair mask or a --mask-rect is required",
                          InvalidArgument::kSentence);
  if (mask && mask_rect)
    throw InvalidArgument("mask", "give a mask image or a mask rectangle, not both",
                          InvalidArgument::kSentence);
  if (mask && (mask->width != photo.width || mask->height != photo.height))
    throw InvalidArgument("mask",
                          "is " + std::to_string(mask->width) + "x" + std::to_string(mask->height) +
                              ", the photo " + std::to_string(photo.width) + "x" +
                              std::to_string(photo.height) + ": they must be the same size",
                          InvalidArgument::kSentence);
  if (mask_rect) check_rect(*mask_rect, photo, "mask_rect");

  // Linear RGB of the photo at its own size.
  Image linear(photo.width, photo.height, 3);
  for (std::size_t p = 0, n = std::size_t(photo.width) * photo.height; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const float v = std::clamp(photo.data[p * photo.channels + c], 0.f, 1.f);
      linear.data[p * 3 + c] = encoding == PhotoEncoding::kSrgb ? srgb_to_linear(v) : v;
    }

  PreparedPhoto out;
  // Sec. 4.3: white balance from the card, then the card's luminance to 12%:
  // one gain per channel takes the card's mean to gray_card_target.
  if (gray_card) {
    check_rect(*gray_card, photo, "gray_card");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t clipped = 0;
    for (int y = gray_card->y; y < gray_card->y + gray_card->height; ++y)
      for (int x = gray_card->x; x < gray_card->x + gray_card->width; ++x) {
        bool clip = false;
        for (int c = 0; c < 3; ++c) {
          sum[c] += linear.at(x, y, c);
          clip |= std::min(photo.at(x, y, c), 1.f) >= options.saturated_level;
        }
        clipped += clip;
      }
    const double n = double(gray_card->width) * gray_card->height;
    if (double(clipped) > options.max_saturated_fraction * n)
      throw InvalidArgument("gray_card",
                            "rectangle " + rect_text(*gray_card) + " is saturated (" +
                                std::to_string(int(std::lround(100.0 * clipped / n))) +
                                "% of its pixels clipped): its colour is lost; take the photo "
                                "darker or move the rectangle",
                            InvalidArgument::kSentence);
    out.card_rgb = (sum / n).cast<float>();
    if (!(out.card_rgb.minCoeff() > 1e-4f))
      throw InvalidArgument("gray_card",
                            "rectangle " + rect_text(*gray_card) +
                                " is black in a channel: it is not a gray card",
                            InvalidArgument::kSentence);
    for (std::size_t p = 0; p < linear.data.size(); p += 3)
      for (int c = 0; c < 3; ++c) linear.data[p + c] *= options.gray_card_target / out.card_rgb[c];
    out.gray_card = true;
  }

  // Sec. 4.3: bicubic resize to the database's size.
  out.rgb = Image(width, height, 3);
  cv::Mat resized(height, width, CV_32FC3, out.rgb.data.data());
  cv::resize(as_mat(linear), resized, resized.size(), 0, 0, cv::INTER_CUBIC);
  for (float& v : out.rgb.data) v = std::max(v, 0.f);  // bicubic overshoot

  out.mask = Image(width, height, 1);
  if (mask) {
    Image m = *mask;
    if (m.channels != 1) {
      Image gray(m.width, m.height, 1);
      for (std::size_t p = 0; p < gray.data.size(); ++p) gray.data[p] = m.data[p * m.channels];
      m = std::move(gray);
    }
    cv::Mat dst(height, width, CV_32F, out.mask.data.data());
    cv::resize(as_mat(m), dst, dst.size(), 0, 0, cv::INTER_NEAREST);
  } else {
    // GrabCut (8-bit sRGB BGR, as OpenCV expects) seeded by the rectangle,
    // everything outside it background, on the photo shrunk so that its
    // longer side is at most grabcut_max_side (its time grows with the
    // pixels); the labels are scaled back up and eroded 3x3 like the
    // database's mask, which drops the fringe where hair and background mix.
    const double shrink = std::min(
        1.0, double(options.grabcut_max_side) / double(std::max(width, height)));
    const int gw = std::max(8, int(std::lround(width * shrink)));
    const int gh = std::max(8, int(std::lround(height * shrink)));
    cv::Mat srgb(height, width, CV_8UC3), small;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        for (int c = 0; c < 3; ++c)
          srgb.at<cv::Vec3b>(y, x)[2 - c] = cv::saturate_cast<std::uint8_t>(
              255.f * linear_to_srgb(std::min(out.rgb.at(x, y, c), 1.f)));
    cv::resize(srgb, small, cv::Size(gw, gh), 0, 0, cv::INTER_AREA);
    const double sx = double(gw) / photo.width, sy = double(gh) / photo.height;
    cv::Rect rect(int(std::floor(mask_rect->x * sx)), int(std::floor(mask_rect->y * sy)),
                  std::max(1, int(std::lround(mask_rect->width * sx))),
                  std::max(1, int(std::lround(mask_rect->height * sy))));
    rect &= cv::Rect(0, 0, gw, gh);
    cv::Mat labels(gh, gw, CV_8U, cv::Scalar(cv::GC_BGD)), bgd, fgd;
    cv::grabCut(small, labels, rect, bgd, fgd, options.grabcut_iterations, cv::GC_INIT_WITH_RECT);
    cv::Mat hair = (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD), full;
    cv::resize(hair, full, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
    cv::erode(full, full, cv::Mat::ones(3, 3, CV_8U));
    drop_background_coloured(out.rgb, full, options.background_clusters);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) out.mask.at(x, y) = full.at<std::uint8_t>(y, x) ? 1.f : 0.f;
  }
  for (float& v : out.mask.data) {
    v = v > 0.5f ? 1.f : 0.f;
    out.mask_pixels += v > 0.f;
  }
  if (out.mask_pixels < min_mask_pixels)
    throw InvalidArgument("mask",
                          "selects " + std::to_string(out.mask_pixels) + " hair pixels at " +
                              std::to_string(width) + "x" + std::to_string(height) +
                              ", fewer than " + std::to_string(min_mask_pixels) +
                              ": the mask must cover the hair",
                          InvalidArgument::kSentence);
  return out;
}

// --- matching ----------------------------------------------------------------

AppearanceMatcher::AppearanceMatcher(std::span<const AppearanceDatabase> databases)
    : databases_(databases) {
  if (databases.empty())
    throw InvalidArgument("databases", "at least one appearance database is needed",
                          InvalidArgument::kSentence);
  for (const AppearanceDatabase& db : databases) {
    if (db.samples.empty())
      throw InvalidArgument("database",
                            "'" + db.hairstyle.name + "' holds no samples (an empty or "
                            "just-started build-db)",
                            InvalidArgument::kSentence);
    std::vector<ColorSignature> s;
    s.reserve(db.samples.size());
    for (const AppearanceSample& sample : db.samples) s.push_back(sample.feature);
    indexes_.emplace_back(std::move(s));
  }
}

AppearanceMatches AppearanceMatcher::match(const ColorSignature& photo, std::size_t k) const {
  if (k == 0) throw InvalidArgument("top_k", "must be at least 1");
  AppearanceMatches out;
  for (std::size_t d = 0; d < databases_.size(); ++d) {
    const auto nearest = indexes_[d].nearest(photo, std::max<std::size_t>(k, 2));
    out.per_database.push_back({d, nearest.front().index, nearest.front().distance});
    for (const SignatureMatch& m : nearest) out.overall.push_back({d, m.index, m.distance});
  }
  std::stable_sort(out.overall.begin(), out.overall.end(),
                   [](const AppearanceMatch& a, const AppearanceMatch& b) {
                     return a.distance < b.distance;
                   });
  out.neighbour_ratio = std::numeric_limits<double>::quiet_NaN();
  if (out.overall.size() >= 2 && out.overall[0].distance > 0) {
    const auto& a = out.overall[0];
    const auto& b = out.overall[1];
    out.neighbour_ratio = earth_movers_distance(indexes_[a.database].signature(a.sample),
                                                indexes_[b.database].signature(b.sample)) /
                          a.distance;
  }
  if (out.overall.size() > k) out.overall.resize(k);
  return out;
}

// --- refinement ----------------------------------------------------------------

namespace {

// The five continuous parameters scaled to [0, 1] by the database's ranges.
using Point5 = std::array<double, 5>;

Point5 to_unit(const AppearanceParams& p, const AppearanceRanges& r) {
  const double span = r.lobe_max_deg - r.lobe_min_deg;
  const auto lobe = [&](float a) { return span > 0 ? (a - r.lobe_min_deg) / span : 0.0; };
  return {p.eumelanin_hat, p.pheomelanin_hat, lobe(p.alpha_r_deg), lobe(p.alpha_tt_deg),
          lobe(p.alpha_trt_deg)};
}

AppearanceParams from_unit(Point5 u, const AppearanceRanges& r, float noise) {
  for (double& v : u) v = std::clamp(v, 0.0, 1.0);
  const double span = r.lobe_max_deg - r.lobe_min_deg;
  AppearanceParams p;
  p.eumelanin_hat = float(u[0]);
  p.pheomelanin_hat = float(u[1]);
  p.alpha_r_deg = float(r.lobe_min_deg + span * u[2]);
  p.alpha_tt_deg = float(r.lobe_min_deg + span * u[3]);
  p.alpha_trt_deg = float(r.lobe_min_deg + span * u[4]);
  p.noise = noise;
  return p;
}

}  // namespace

AppearanceRefinement refine_appearance(const AppearanceDatabase& db, const Strands& strands,
                                       const TriMesh* head, std::size_t start,
                                       const ColorSignature& photo,
                                       const AppearanceRefineOptions& options, Report* report) {
  options.validate();
  db.options.validate();
  validate_signature(photo, "photo");
  if (start >= db.samples.size())
    throw InvalidArgument("start", "is not a sample of the database", InvalidArgument::kSentence);
  if (db.hairstyle.fingerprint != 0 && appearance_fingerprint(strands) != db.hairstyle.fingerprint)
    throw InvalidData("the strands given are not the hairstyle the appearance database '" +
                      db.hairstyle.name + "' was built from");
  Timer total;
  const AppearanceSample& seed_sample = db.samples[start];
  AppearanceConfiguration configuration =
      appearance_configuration(db.options, seed_sample.configuration);
  GeometricNoiseOptions noise;
  noise.amplitude = configuration.noise;
  noise.seed = configuration.noise_seed;
  const HairScene scene(add_geometric_noise(strands, noise), head);
  const auto [lo, hi] = scene.bounds();
  const Camera camera =
      appearance_camera(lo.cast<double>(), hi.cast<double>(), db.options, configuration);
  const DualReshader reshader(
      scene, camera,
      appearance_sample_render_options(db.options, configuration, seed_sample.params));
  const double trace_s = total.seconds();

  AppearanceRefinement out;
  const AppearanceRanges& ranges = db.options.ranges;
  const float ng = seed_sample.params.noise;
  // Every evaluation is a re-shade, the feature and the EMD; the best
  // parameters seen are kept (so the start itself is returned when nothing
  // beats it, bit for bit).
  out.distance = std::numeric_limits<double>::infinity();
  const auto distance_of_params = [&](const AppearanceParams& p) {
    const HairImage image =
        reshader.shade(appearance_sample_render_options(db.options, configuration, p));
    ++out.evaluations;
    const double d =
        earth_movers_distance(appearance_render_feature(image, db.options.feature), photo);
    if (d < out.distance) out.distance = d, out.params = p;
    return d;
  };
  const auto distance_of = [&](const Point5& u) {
    return distance_of_params(from_unit(u, ranges, ng));
  };

  // Nelder-Mead (Lagarias et al. 1998's standard coefficients: reflection 1,
  // expansion 2, contraction 1/2, shrink 1/2) on the unit box, clamped.
  constexpr int kN = 5;
  std::array<Point5, kN + 1> simplex;
  std::array<double, kN + 1> value;
  simplex[0] = to_unit(seed_sample.params, ranges);
  value[0] = distance_of_params(seed_sample.params);
  out.start_distance = value[0];
  for (int i = 0; i < kN; ++i) {
    simplex[i + 1] = simplex[0];
    // Step inwards when the start lies at the upper end of the range.
    simplex[i + 1][i] += simplex[0][i] + options.initial_step <= 1 ? options.initial_step
                                                                   : -options.initial_step;
    value[i + 1] = distance_of(simplex[i + 1]);
  }
  Progress progress("refine", std::uint64_t(options.max_evaluations));
  progress.advance(kN + 1);
  const auto clamp01 = [](Point5 p) {
    for (double& v : p) v = std::clamp(v, 0.0, 1.0);
    return p;
  };
  const auto blend = [&](const Point5& a, const Point5& b, double t) {  // a + t (b - a)
    Point5 p;
    for (int d = 0; d < kN; ++d) p[d] = a[d] + t * (b[d] - a[d]);
    return clamp01(p);
  };
  while (out.evaluations < options.max_evaluations && total.seconds() < options.max_seconds) {
    std::array<int, kN + 1> order;
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return value[a] < value[b]; });
    const int best = order[0], worst = order[kN], second = order[kN - 1];
    if (value[worst] - value[best] < options.tolerance) break;
    Point5 centroid{};
    for (int i : order)
      if (i != worst)
        for (int d = 0; d < kN; ++d) centroid[d] += simplex[i][d] / kN;
    const Point5 reflected = blend(centroid, simplex[worst], -1.0);
    const double fr = distance_of(reflected);
    progress.advance();
    if (fr < value[best]) {
      const Point5 expanded = blend(centroid, simplex[worst], -2.0);
      const double fe = distance_of(expanded);
      progress.advance();
      if (fe < fr) simplex[worst] = expanded, value[worst] = fe;
      else simplex[worst] = reflected, value[worst] = fr;
    } else if (fr < value[second]) {
      simplex[worst] = reflected, value[worst] = fr;
    } else {
      const bool outside = fr < value[worst];
      const Point5 contracted = blend(centroid, outside ? reflected : simplex[worst], 0.5);
      const double fc = distance_of(contracted);
      progress.advance();
      if (fc < std::min(fr, value[worst])) {
        simplex[worst] = contracted, value[worst] = fc;
      } else {
        for (int i : order) {
          if (i == best) continue;
          simplex[i] = blend(simplex[best], simplex[i], 0.5);
          value[i] = distance_of(simplex[i]);
          progress.advance();
        }
      }
    }
  }
  out.seconds = total.seconds();
  if (report) {
    report->add_stage("refine.trace", trace_s);
    report->add_stage("refine.search", out.seconds - trace_s);
    report->set_counter("refine.evaluations", out.evaluations);
  }
  return out;
}

// --- the whole estimate ---------------------------------------------------------

AppearanceEstimate estimate_appearance(std::span<const AppearanceDatabase> databases,
                                       const AppearanceEstimateRequest& request) {
  if (databases.empty())
    throw InvalidArgument("databases", "at least one appearance database is needed",
                          InvalidArgument::kSentence);
  if (!request.photo) throw InvalidArgument("photo", "is required", InvalidArgument::kSentence);
  const AppearanceDatabaseOptions& first = databases.front().options;
  for (const AppearanceDatabase& db : databases)
    if (db.options.width != first.width || db.options.height != first.height ||
        db.options.feature.clusters != first.feature.clusters)
      throw InvalidArgument("databases",
                            "'" + db.hairstyle.name + "' is rendered at " +
                                std::to_string(db.options.width) + "x" +
                                std::to_string(db.options.height) + " with " +
                                std::to_string(db.options.feature.clusters) +
                                " clusters, the first database differs: match one kind at a time",
                            InvalidArgument::kSentence);
  AppearanceEstimate out;
  Timer t;
  out.photo = prepare_appearance_photo(*request.photo, request.encoding, request.mask,
                                       request.mask_rect, request.gray_card, first.width,
                                       first.height, std::size_t(first.feature.min_pixels),
                                       request.photo_options);
  out.report.add_stage("prepare", t.seconds());
  t.reset();
  out.feature = hair_color_signature(out.photo.rgb, out.photo.mask, first.feature);
  out.report.add_stage("feature", t.seconds());
  t.reset();
  const AppearanceMatcher matcher(databases);
  out.matches = matcher.match(out.feature, request.top_k);
  out.report.add_stage("search", t.seconds());
  const AppearanceMatch& best = out.matches.overall.front();
  const AppearanceDatabase& db = databases[best.database];
  out.params = db.samples[best.sample].params;
  if (request.refine) {
    if (!request.hairstyle)
      throw InvalidArgument("refine", "needs the hairstyle's geometry", InvalidArgument::kSentence);
    out.hairstyle = request.hairstyle(db);
    out.refined = refine_appearance(db, out.hairstyle->strands,
                                    out.hairstyle->head ? &*out.hairstyle->head : nullptr,
                                    best.sample, out.feature, request.refine_options, &out.report);
    out.params = out.refined->params;
  }
  return out;
}

namespace {

Json params_json(const AppearanceParams& p, float illumination_scale) {
  Json j = to_json(p);
  j["eumelanin"] = p.eumelanin();
  j["pheomelanin"] = p.pheomelanin();
  j["illumination_scale"] = illumination_scale;
  return j;
}

}  // namespace

Json appearance_estimate_json(const AppearanceEstimate& e,
                              std::span<const AppearanceDatabase> databases,
                              std::span<const std::string> names, const std::string& hair_path,
                              const std::string& head_path) {
  const auto match_json = [&](const AppearanceMatch& m) {
    const AppearanceDatabase& d = databases[m.database];
    return Json{{"database", names[m.database]},
                {"hairstyle", d.hairstyle.name},
                {"sample", m.sample},
                {"distance", m.distance},
                {"params", params_json(d.samples[m.sample].params, d.options.illumination_scale)}};
  };
  const AppearanceMatch& best = e.matches.overall.front();
  const AppearanceDatabase& db = databases[best.database];
  const float s = db.options.illumination_scale;
  Json j;
  j["gray_card"] = e.photo.gray_card;
  if (e.photo.gray_card)
    j["gray_card_rgb"] = {e.photo.card_rgb[0], e.photo.card_rgb[1], e.photo.card_rgb[2]};
  else
    j["note"] = "no gray card: white balance and exposure were not corrected";
  j["hair_pixels"] = e.photo.mask_pixels;
  j["hairstyle"] = db.hairstyle.name;
  j["database"] = names[best.database];
  j["sample"] = best.sample;
  j["distance"] = best.distance;
  j["estimate"] = params_json(db.samples[best.sample].params, s);
  j["neighbour_ratio"] = e.matches.neighbour_ratio;
  if (e.refined) {
    j["refined"] = params_json(e.refined->params, s);
    j["refined"]["distance"] = e.refined->distance;
    j["refined"]["start_distance"] = e.refined->start_distance;
    j["refined"]["evaluations"] = e.refined->evaluations;
  }
  Json per = Json::array(), top = Json::array();
  for (const AppearanceMatch& m : e.matches.per_database) per.push_back(match_json(m));
  for (const AppearanceMatch& m : e.matches.overall) top.push_back(match_json(m));
  j["per_hairstyle"] = per;
  j["top_k"] = top;
  const std::string hair = !hair_path.empty()          ? hair_path
                           : !db.hairstyle.path.empty() ? db.hairstyle.path
                                                        : "HAIR";
  const std::string head = !head_path.empty() ? head_path : db.hairstyle.head;
  j["render_command"] = "hairfab render " + hair + (head.empty() ? "" : " --head " + head) +
                        " --view back --res " + std::to_string(db.options.width) + "x" +
                        std::to_string(db.options.height) + " " +
                        appearance_render_flags(e.params, s) + " -o render.png";
  j["report"] = to_json(e.report);
  return j;
}

}  // namespace hairfab
