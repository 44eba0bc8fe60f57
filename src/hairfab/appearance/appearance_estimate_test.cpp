#include "hairfab/appearance/appearance_estimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

struct Fixture {
  Strands strands = testing::generated_hairstyle(HairStyle::kStraight, 2000, 12);
  TriMesh head = ParametricHead().mesh(12);

  AppearanceDatabase build(int samples, int configurations, std::uint64_t seed = 1,
                           int width = 64, int height = 48) const {
    AppearanceDatabase db;
    db.options.samples = samples;
    db.options.configurations = configurations;
    db.options.seed = seed;
    db.options.width = width;
    db.options.height = height;
    db.options.samples_per_pixel = 1;
    db.options.feature.clusters = 16;
    db.options.feature.min_pixels = 100;  // 64x48 renders
    db.hairstyle.name = "straight";
    db.hairstyle.fingerprint = appearance_fingerprint(strands);
    build_appearance_database(db, strands, &head);
    return db;
  }
};

// The test renders are small: masks of 100 pixels are enough.
constexpr std::size_t kMinMaskPixels = 100;

// A render as a photo: linear radiance and the database's mask rule.
PreparedPhoto as_photo(const HairImage& image, int width, int height) {
  const Image mask = appearance_render_mask(image);
  return prepare_appearance_photo(image.color, PhotoEncoding::kLinear, &mask, std::nullopt,
                                  std::nullopt, width, height, kMinMaskPixels);
}

// Issue 13: estimation on a render made with database parameters returns
// them exactly.
TEST(AppearanceEstimate, ADatabaseRenderReturnsItsOwnParameters) {
  const Fixture f;
  const AppearanceDatabase db = f.build(24, 4);
  const std::vector<AppearanceDatabase> dbs{db};
  const AppearanceMatcher matcher(dbs);
  for (std::size_t i : {std::size_t(0), std::size_t(7), std::size_t(23)}) {
    const AppearanceSample& s = db.samples[i];
    const HairImage image = render_appearance_sample(db, f.strands, &f.head, s.configuration, s.params);
    const PreparedPhoto photo = as_photo(image, 64, 48);
    const AppearanceMatches m =
        matcher.match(hair_color_signature(photo.rgb, photo.mask, db.options.feature), 3);
    ASSERT_EQ(m.overall.size(), 3u);
    EXPECT_EQ(m.overall[0].sample, i);
    EXPECT_EQ(m.overall[0].distance, 0.0);
    EXPECT_EQ(db.samples[m.overall[0].sample].params.eumelanin_hat, s.params.eumelanin_hat);
    EXPECT_LT(m.overall[0].distance, m.overall[1].distance);
    EXPECT_TRUE(std::isnan(m.neighbour_ratio));  // delta_1P = 0
  }
}

// Two databases: per-database bests and the overall order equal brute force.
TEST(AppearanceEstimate, MatchingSeveralDatabasesEqualsBruteForce) {
  const Fixture f;
  const std::vector<AppearanceDatabase> dbs{f.build(16, 2, 1), f.build(16, 2, 2)};
  const AppearanceMatcher matcher(dbs);
  const AppearanceDatabase held_out = f.build(3, 1, 77);
  for (const AppearanceSample& q : held_out.samples) {
    const AppearanceMatches m = matcher.match(q.feature, 4);
    std::vector<AppearanceMatch> all;
    for (std::size_t d = 0; d < dbs.size(); ++d)
      for (std::size_t i = 0; i < dbs[d].samples.size(); ++i)
        all.push_back({d, i, earth_movers_distance(q.feature, dbs[d].samples[i].feature)});
    std::stable_sort(all.begin(), all.end(),
                     [](const auto& a, const auto& b) { return a.distance < b.distance; });
    ASSERT_EQ(m.overall.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(m.overall[k].distance, all[k].distance, 1e-9);
      EXPECT_EQ(m.overall[k].database, all[k].database);
      EXPECT_EQ(m.overall[k].sample, all[k].sample);
    }
    ASSERT_EQ(m.per_database.size(), 2u);
    for (std::size_t d = 0; d < 2; ++d) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& a : all)
        if (a.database == d) best = std::min(best, a.distance);
      EXPECT_NEAR(m.per_database[d].distance, best, 1e-9);
    }
    // r = delta_12 / delta_1P (sec. 7).
    const auto& a = m.overall[0];
    const auto& b = m.overall[1];
    EXPECT_NEAR(m.neighbour_ratio,
                earth_movers_distance(dbs[a.database].samples[a.sample].feature,
                                      dbs[b.database].samples[b.sample].feature) /
                    a.distance,
                1e-9);
  }
}

// Beyond the paper: Nelder-Mead from the nearest neighbour lowers the
// distance to a held-out render (parameters and jitter not in the database).
TEST(AppearanceEstimate, RefinementLowersTheDistanceOfAHeldOutRender) {
  const Fixture f;
  const AppearanceDatabase db = f.build(24, 2);
  AppearanceDatabase other = f.build(1, 1, 99);
  const AppearanceParams truth{0.35f, 0.6f, 9.f, 14.f, 6.f, db.samples[0].params.noise};
  const HairImage image = render_appearance_sample(other, f.strands, &f.head, 0, truth);
  const PreparedPhoto photo = as_photo(image, 64, 48);
  const ColorSignature feature = hair_color_signature(photo.rgb, photo.mask, db.options.feature);
  const std::vector<AppearanceDatabase> dbs{db};
  const AppearanceMatches m = AppearanceMatcher(dbs).match(feature, 1);
  AppearanceRefineOptions ro;
  ro.max_evaluations = 60;
  Report report;
  const AppearanceRefinement r =
      refine_appearance(db, f.strands, &f.head, m.overall[0].sample, feature, ro, &report);
  EXPECT_NEAR(r.start_distance, m.overall[0].distance, 1e-9);  // the start is the neighbour
  EXPECT_LT(r.distance, 0.9 * r.start_distance);
  EXPECT_LE(r.evaluations, ro.max_evaluations + 5);
  EXPECT_EQ(report.counter("refine.evaluations"), r.evaluations);
  // ... and it moves towards the truth's colour (the melanins).
  const auto melanin_error = [&](const AppearanceParams& p) {
    return std::hypot(p.eumelanin_hat - truth.eumelanin_hat,
                      p.pheomelanin_hat - truth.pheomelanin_hat);
  };
  EXPECT_LE(melanin_error(r.params), melanin_error(db.samples[m.overall[0].sample].params) + 0.05);
  EXPECT_THROW(refine_appearance(db, testing::generated_hairstyle(HairStyle::kWavy, 400, 12),
                                 &f.head, 0, feature, ro),
               InvalidData);
}

// Issue 13: on held-out renders (parameters, view and flash jitter and
// noise seeds not in the database) the nearest neighbour's melanins are
// within a bound of the truth. The bound is on what the melanins determine,
// the fibre's colour exp(-A) (mean absolute difference over RGB): in
// (m_hat1, m_hat2) itself dark hair has no defined pheomelanin (m_hat1 near
// 0 is black whatever m_hat2), so those errors measure the ambiguity, not
// the estimate. The estimate must be at least twice as close as a random
// database sample (measured on this 150-sample, 128x96 database: 0.028
// against 0.136, so 5x).
TEST(AppearanceEstimate, HeldOutMelaninErrorIsBounded) {
  const Fixture f;
  const AppearanceDatabase db = f.build(150, 6, 1, 128, 96);
  const std::vector<AppearanceDatabase> dbs{db};
  const AppearanceMatcher matcher(dbs);
  AppearanceDatabaseOptions held = db.options;
  held.seed = 31337;
  // The colour the melanins give a fibre: its transmittance exp(-A) per
  // channel (dark hair hides its pheomelanin: m_hat2 is not identifiable
  // there, its colour is).
  const auto colour_error = [](const AppearanceParams& a, const AppearanceParams& b) {
    return double((fibre_transmittance(a) - fibre_transmittance(b)).cwiseAbs().mean());
  };
  std::vector<double> nn, chance;
  for (std::size_t j = 0; j < 10; ++j) {
    const AppearanceConfiguration c = appearance_configuration(held, int(j % 6));
    AppearanceParams truth = appearance_sample_params(held, 7 * j);
    truth.noise = c.noise;
    const HairImage image = render_appearance_sample(db, f.strands, &f.head, c, truth);
    const PreparedPhoto photo = as_photo(image, 128, 96);
    const AppearanceMatches m =
        matcher.match(hair_color_signature(photo.rgb, photo.mask, db.options.feature), 1);
    nn.push_back(colour_error(db.samples[m.overall[0].sample].params, truth));
    double mean = 0;
    for (const AppearanceSample& s : db.samples) mean += colour_error(s.params, truth);
    chance.push_back(mean / double(db.samples.size()));
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::printf("held-out fibre colour error: median %.3f, a random sample's %.3f\n", median(nn),
              median(chance));
  EXPECT_LT(median(nn), 0.5 * median(chance));
}

// Sec. 4.3: one gain per channel takes the gray card to 12%.
TEST(AppearancePhoto, GrayCardWhiteBalancesAndExposes) {
  Image photo(200, 150, 3);
  const float cast[3] = {0.5f, 0.35f, 0.2f};  // linear, a warm light
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x)
      for (int c = 0; c < 3; ++c) {
        const float albedo = x < 50 && y < 50 ? 0.18f : 0.05f + 0.3f * float(c == 0);
        photo.at(x, y, c) = linear_to_srgb(albedo * cast[c] / 0.18f * 0.4f);
      }
  Image mask(200, 150, 1, 0.f);
  for (int y = 60; y < 150; ++y)
    for (int x = 60; x < 200; ++x) mask.at(x, y) = 1.f;
  const PreparedPhoto p = prepare_appearance_photo(photo, PhotoEncoding::kSrgb, &mask, std::nullopt,
                                                   PixelRect{5, 5, 40, 40}, 100, 75, kMinMaskPixels);
  EXPECT_TRUE(p.gray_card);
  EXPECT_EQ(p.rgb.width, 100);
  EXPECT_EQ(p.rgb.height, 75);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(p.rgb.at(10, 10, c), 0.12f, 0.004f) << "channel " << c;
    EXPECT_NEAR(p.card_rgb[c], cast[c] * 0.4f, 0.01f);
  }
  EXPECT_NEAR(double(p.mask_pixels), 70.0 * 45, 100);
  // Without a card the photo is only resized.
  const PreparedPhoto raw =
      prepare_appearance_photo(photo, PhotoEncoding::kSrgb, &mask, std::nullopt, std::nullopt, 100, 75,
                               kMinMaskPixels);
  EXPECT_FALSE(raw.gray_card);
  EXPECT_NEAR(raw.rgb.at(10, 10, 0), cast[0] * 0.4f, 0.01f);
}

// --mask-rect: GrabCut seeded by a rectangle finds a coloured blob on a
// textured background.
TEST(AppearancePhoto, GrabCutSegmentsTheHairInsideTheRectangle) {
  const int w = 160, h = 120;
  Image photo(w, h, 3);
  Rng rng(3);
  std::size_t blob = 0;
  std::vector<bool> truth(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool in = std::hypot((x - 80.0) / 45, (y - 60.0) / 35) < 1;
      truth[std::size_t(y) * w + x] = in;
      blob += in;
      const float n = float(rng.uniform(-0.05, 0.05));
      const float rgb[3] = {in ? 0.45f : 0.2f, in ? 0.25f : 0.5f, in ? 0.1f : 0.7f};
      for (int c = 0; c < 3; ++c) photo.at(x, y, c) = std::clamp(rgb[c] + n, 0.f, 1.f);
    }
  const PreparedPhoto p = prepare_appearance_photo(photo, PhotoEncoding::kSrgb, nullptr,
                                                   PixelRect{25, 15, 110, 90}, std::nullopt, w, h,
                                                   kMinMaskPixels);
  std::size_t both = 0, masked = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool a = truth[std::size_t(y) * w + x], b = p.mask.at(x, y) > 0.5f;
      both += a && b;
      masked += b;
    }
  // The mask is the blob's inside: nearly no background (precision), and
  // most of the blob once the 3x3 erosion has taken its rim (recall).
  EXPECT_GT(double(both) / double(masked), 0.98) << "precision of the GrabCut mask";
  EXPECT_GT(double(both) / double(blob), 0.8) << "recall of the GrabCut mask";
  EXPECT_GT(blob, 1000u);
}

TEST(AppearancePhoto, RefusesBadInputWithOneSentence) {
  Image photo(100, 80, 3, 0.3f);
  Image mask(100, 80, 1, 1.f);
  const auto refuses = [](const auto& call, const std::string& words) {
    try {
      call();
      ADD_FAILURE() << "accepted; expected a message with '" << words << "'";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const auto prep = [&](const Image& ph, const Image* m, std::optional<PixelRect> rect,
                        std::optional<PixelRect> card) {
    return prepare_appearance_photo(ph, PhotoEncoding::kSrgb, m, rect, card, 64, 48,
                                    kMinMaskPixels);
  };
  Image small_mask(50, 40, 1, 1.f);
  refuses([&] { prep(photo, &small_mask, {}, {}); }, "same size");
  refuses([&] { prep(photo, nullptr, {}, {}); }, "required");
  refuses([&] { prep(photo, &mask, PixelRect{0, 0, 10, 10}, {}); }, "not both");
  refuses([&] { prep(photo, nullptr, PixelRect{90, 70, 20, 20}, {}); }, "not inside");
  refuses([&] { prep(photo, &mask, {}, PixelRect{-1, 0, 10, 10}); }, "not inside");
  Image bright = photo;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      for (int c = 0; c < 3; ++c) bright.at(x, y, c) = 1.f;
  refuses([&] { prep(bright, &mask, {}, PixelRect{0, 0, 20, 20}); }, "saturated");
  Image dark = photo;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) dark.at(x, y, 2) = 0.f;
  refuses([&] { prep(dark, &mask, {}, PixelRect{0, 0, 20, 20}); }, "black");
  Image few(100, 80, 1, 0.f);
  few.at(5, 5) = 1.f;
  refuses([&] { prep(photo, &few, {}, {}); }, "hair pixels");
  Image nan = photo;
  nan.at(3, 3, 1) = std::numeric_limits<float>::quiet_NaN();
  refuses([&] { prep(nan, &mask, {}, {}); }, "NaN");
  const std::vector<AppearanceDatabase> none;
  EXPECT_THROW(AppearanceMatcher{none}, InvalidArgument);
  const std::vector<AppearanceDatabase> empty(1);
  EXPECT_THROW(AppearanceMatcher{empty}, InvalidArgument);
}

}  // namespace
}  // namespace hairfab
