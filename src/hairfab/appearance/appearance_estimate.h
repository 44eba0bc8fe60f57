// Appearance from one flash photo, Bonneel et al. 2009 sec. 4.3-4.4: the
// photo is brought to the database's conditions (size, white balance,
// exposure), its hair pixels are found, and its colour signature is matched
// to the nearest rendered sample of one or more databases by the exact earth
// mover's distance; the sample's parameters are the estimate. Beyond the
// paper, refine_appearance continues from the nearest neighbour with the
// renderer in the loop.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hairfab/appearance/appearance_database.h"
#include "hairfab/appearance/hair_feature.h"
#include "hairfab/appearance/signature_search.h"
#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/json.h"
#include "hairfab/util/report.h"

namespace hairfab {

// A rectangle in pixels of the photo as given: x, y (top-left), width, height.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

struct PhotoPreprocessOptions {
  float gray_card_target = 0.12f;
  float saturated_level = 0.98f;
  float max_saturated_fraction = 0.05f;
  int grabcut_iterations = 5;
  int grabcut_max_side = 320;
  int background_clusters = 5;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("gray_card_target", s.gray_card_target,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "linear value every channel of the gray card is scaled to (white balance and "
               "exposure in one gain per channel)",
       .ref = "Bonneel et al. 2009 sec. 4.3: the card reads 12% on screen"});
    v("saturated_level", s.saturated_level,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "an sRGB value at or above this counts as clipped"});
    v("max_saturated_fraction", s.max_saturated_fraction,
      {.min = 0, .max = 1,
       .help = "a gray card with more clipped pixels than this is refused (its colour is lost)",
       .ref = "ours"});
    v("grabcut_iterations", s.grabcut_iterations,
      {.min = 1, .max = 50,
       .help = "GrabCut iterations of the --mask-rect segmentation",
       .ref = "ours: OpenCV's GrabCut replaces the paper's hand segmentation; 5 as OpenCV's "
              "sample"});
    v("grabcut_max_side", s.grabcut_max_side,
      {.min = 16, .max = 8192, .unit = "px",
       .help = "GrabCut runs on the photo shrunk to this longer side (its time grows with the "
               "pixels), the mask is scaled back",
       .ref = "ours: 0.2 s at 320x240 against 3-8 s at 640x480"});
    v("background_clusters", s.background_clusters,
      {.min = 1, .max = 64,
       .help = "after GrabCut, a hair pixel nearer (in Lab) one of this many background colour "
               "centres than any hair centre is dropped: the background between strands",
       .ref = "ours"});
  }
  void validate() const;
};

// The photo as the database sees it.
struct PreparedPhoto {
  Image rgb;   // linear RGB, the database's size (bicubic), white-balanced
  Image mask;  // 1 channel, 1 = hair, the same size
  bool gray_card = false;          // whether white balance and exposure were applied
  Eigen::Vector3f card_rgb{0, 0, 0};  // the card's mean linear RGB before correction
  std::size_t mask_pixels = 0;
};

// How a photo's values encode light: an 8-bit PNG or JPEG as io::read_image
// gives it is sRGB-encoded; an EXR (a render) holds linear radiance.
enum class PhotoEncoding { kSrgb, kLinear };

// photo: as read (3 or 4 channels; io/image_io.h), encoded as `encoding` says.
// mask: 1 channel of the photo's size (> 0.5 = hair), or mask_rect: a
// GrabCut segmentation seeded by that rectangle; one of them is required.
// gray_card: the card's rectangle (optional: without it no white balance or
// exposure step, and the result says so). Throws InvalidArgument with one
// clear sentence for: sizes that differ, rectangles outside the photo, a
// saturated or black card, a mask with fewer than min_mask_pixels after
// resizing (the database's feature.min_pixels), NaN pixels.
PreparedPhoto prepare_appearance_photo(const Image& photo, PhotoEncoding encoding,
                                       const Image* mask,
                                       const std::optional<PixelRect>& mask_rect,
                                       const std::optional<PixelRect>& gray_card, int width,
                                       int height, std::size_t min_mask_pixels,
                                       const PhotoPreprocessOptions& options = {});

struct AppearanceMatch {
  std::size_t database = 0;  // index into the matcher's databases
  std::size_t sample = 0;    // index into that database's samples
  double distance = 0;       // EMD to the photo
};

struct AppearanceMatches {
  std::vector<AppearanceMatch> overall;      // the k nearest over every database, ascending
  std::vector<AppearanceMatch> per_database;  // the nearest of each database
  // Bonneel sec. 7: r = delta_12 / delta_1P, the distance between the first
  // and second neighbours over the photo's distance to the first (NaN with
  // fewer than two samples or delta_1P = 0).
  double neighbour_ratio = 0;
};

// The databases of one estimate, held for repeated queries (their
// signatures and bounds are precomputed once).
class AppearanceMatcher {
 public:
  // The databases must be non-empty (InvalidArgument otherwise) and stay
  // alive while the matcher is used.
  explicit AppearanceMatcher(std::span<const AppearanceDatabase> databases);

  // Exact k nearest neighbours (equal to brute force), k >= 1.
  AppearanceMatches match(const ColorSignature& photo, std::size_t k = 5) const;

  const AppearanceDatabase& database(std::size_t i) const { return databases_[i]; }
  std::size_t size() const { return databases_.size(); }

 private:
  std::span<const AppearanceDatabase> databases_;
  std::vector<SignatureIndex> indexes_;  // one per database: signatures and centroids, once
};

struct AppearanceRefineOptions {
  int max_evaluations = 120;
  double initial_step = 0.08;
  double tolerance = 1e-3;
  double max_seconds = 25;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("max_evaluations", s.max_evaluations,
      {.min = 1, .max = 100000,
       .help = "renders (re-shades) Nelder-Mead may spend", .ref = "ours"});
    v("initial_step", s.initial_step,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "the starting simplex's edge, as a fraction of each parameter's range",
       .ref = "ours: about a database's sample spacing in 5 dimensions (5000^(-1/5) = 0.18) "
              "halved"});
    v("tolerance", s.tolerance,
      {.min = 0, .help = "stop when the simplex's distances differ by less than this",
       .ref = "ours"});
    v("max_seconds", s.max_seconds,
      {.min = 0, .min_exclusive = true, .unit = "s",
       .help = "stop after this much time (issue 13: --refine <= 30 s)"});
  }
  void validate() const;
};

struct AppearanceRefinement {
  AppearanceParams params;      // the best found (noise: the neighbour's)
  double start_distance = 0;    // delta of the nearest neighbour, re-rendered
  double distance = 0;          // delta of params
  int evaluations = 0;
  double seconds = 0;
};

// Nelder-Mead over (m_hat1, m_hat2, alpha_R, alpha_TT, alpha_TRT), each
// scaled to its database range and clamped there, starting at `start` (a
// sample of `db`), each evaluation a re-shade of the sample's configuration
// (traced once) followed by the feature and the EMD to `photo`. The noise
// stays the configuration's (it is geometry). Never returns a worse point
// than the start. Throws InvalidData when the strands are not db's.
AppearanceRefinement refine_appearance(const AppearanceDatabase& db, const Strands& strands,
                                       const TriMesh* head, std::size_t start,
                                       const ColorSignature& photo,
                                       const AppearanceRefineOptions& options = {},
                                       Report* report = nullptr);

// --- the whole estimate (CLI `appearance estimate` and Python) ---------------

struct AppearanceEstimateRequest {
  const Image* photo = nullptr;
  PhotoEncoding encoding = PhotoEncoding::kSrgb;
  const Image* mask = nullptr;
  std::optional<PixelRect> mask_rect, gray_card;
  std::size_t top_k = 5;
  bool refine = false;
  PhotoPreprocessOptions photo_options;
  AppearanceRefineOptions refine_options;
  // Called with the best database when refine is set: its hairstyle.
  std::function<AppearanceHairstyleGeometry(const AppearanceDatabase&)> hairstyle;
};

struct AppearanceEstimate {
  PreparedPhoto photo;
  ColorSignature feature;
  AppearanceMatches matches;
  AppearanceParams params;  // the nearest neighbour's, or the refined ones
  std::optional<AppearanceRefinement> refined;
  std::optional<AppearanceHairstyleGeometry> hairstyle;  // when it was needed
  Report report;  // stage times: prepare, feature, search, refine
};

// Prepares the photo with the first database's size and feature options
// (all databases must share them: InvalidArgument otherwise), matches it,
// and refines when asked.
AppearanceEstimate estimate_appearance(std::span<const AppearanceDatabase> databases,
                                       const AppearanceEstimateRequest& request);

// The estimate as the CLI's JSON: the parameters (with the concentrations
// and s), delta, hairstyle, the best per hairstyle, the top k, r, the refined
// parameters, and the `hairfab render` command that draws them. names[i]
// names database i (its file); hair and head replace the best database's
// recorded hairstyle paths in that command when not empty.
Json appearance_estimate_json(const AppearanceEstimate& estimate,
                              std::span<const AppearanceDatabase> databases,
                              std::span<const std::string> names, const std::string& hair = "",
                              const std::string& head = "");

}  // namespace hairfab
