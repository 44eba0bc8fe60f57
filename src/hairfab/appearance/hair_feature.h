// The image feature of Bonneel, Paris, van de Panne, Durand, Drettakis,
// "Single Photo Estimation of Hair Appearance" (EGSR 2009), sec. 4.1: the
// luminance-reweighted colour distribution of the hair pixels in CIE Lab,
// F = {(C_i, n'_i)}, compared with the earth mover's distance
// (earth_movers_distance.h); and the mask of sec. 4.2 that keeps a render's
// hair pixels and drops those blended with the blue background.
//
// The feature: k-means with 50 clusters in Lab, k-means++ initialisation
// (Arthur and Vassilvitskii 2007), Lloyd iterations on 1 masked pixel in 50,
// then every masked pixel assigned to its nearest centre to give the counts
// n_i; n'_i = L_i n_i (L_i the centre's L*), normalised to sum 1.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// Bonneel sec. 4.1: F = {(C_i, n'_i)}. Only clusters of positive weight are
// kept, so size() may be below the clusters asked for (fewer distinct
// colours than clusters, black clusters).
struct ColorSignature {
  std::vector<Eigen::Vector3f> colors;  // Lab cluster centres (linear_rgb_to_lab)
  std::vector<float> weights;           // luminance-reweighted counts, each > 0, sum 1
  std::size_t size() const { return colors.size(); }
};

struct HairFeatureOptions {
  int clusters = 50;
  int subsample = 50;
  int max_iterations = 100;
  std::uint64_t seed = 1;
  int min_pixels = 1000;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("clusters", s.clusters,
      {.min = 1,
       .max = 256,
       .help = "k-means clusters of the Lab colour distribution",
       .ref = "Bonneel et al. 2009 sec. 4.1: 50"});
    v("subsample", s.subsample,
      {.min = 1,
       .max = 10000,
       .help = "k-means iterates on 1 masked pixel in this many (at least 20 per cluster are kept)",
       .ref = "Bonneel et al. 2009 sec. 4.1: 1 in 50"});
    v("max_iterations", s.max_iterations,
      {.min = 1,
       .max = 10000,
       .help = "Lloyd iterations at most (they stop earlier when no assignment changes)",
       .ref = "ours: the paper gives none; renders converge in 15 (median) to 55 (max over "
              "5,000) iterations"});
    v("seed", s.seed,
      {.help = "Seed of the subsample and k-means++ draws (same seed, same feature)"});
    v("min_pixels", s.min_pixels,
      {.min = 1,
       .help = "Fewer masked pixels are refused (a mask that selects almost nothing)",
       .ref = "ours: 20 pixels per default cluster; 0.3% of a 640x480 photo, whose hair "
              "covers 10-50%"});
  }
  void validate() const;
};

// Bonneel sec. 4.2: the hair mask of a render on a blue background: 1 where
// NOT (b > g and b > r), then a 3x3 erosion (a pixel stays 1 only if its 8
// neighbours inside the image are 1 too; the image border does not erode,
// as cv::erode's default). rgb: 3 channels; returns 1 channel of 0 / 1, the
// same size. Throws InvalidArgument for an empty image or another channel
// count.
Image blue_background_mask(const Image& rgb);

// The feature of the pixels where mask > 0.5. rgb: linear RGB (sRGB
// primaries), 3 channels, clamped to [0, 1] before conversion to Lab (a photo
// saturates); mask: 1 channel, the size of rgb.
//
// The subsample: one pixel drawn at random from each run of `subsample`
// masked pixels in scan order (shorter runs when that gives fewer than 20
// pixels per cluster). k-means++ seeds from it, Lloyd iterates on it until
// no assignment changes or max_iterations; then every masked pixel goes to
// its nearest centre (ties: the lower index) and n'_i = L*_i n_i,
// normalised. Centres stay the subsample's means (sec. 4.1). Clusters
// are dropped, never left empty or NaN: k-means++ stops early when every
// subsample pixel coincides with a seed (fewer distinct colours than
// clusters), a centre that loses all its subsample pixels in an iteration is
// removed, and so is one that ends with no pixel or L* = 0 (weight 0). The
// order of the remaining centres is that of their seeding.
//
// Deterministic: the same inputs and options give the same bytes whatever
// the thread count. Throws InvalidArgument for bad options, an rgb that is
// not 3 channels, a mask of another size, or fewer than min_pixels masked
// pixels; InvalidData for a NaN / infinite value under the mask (naming the
// pixel) or when every masked pixel is black (L* = 0: no weight).
ColorSignature hair_color_signature(const Image& rgb, const Image& mask,
                                    const HairFeatureOptions& options = {});

// Checks a signature read from a file: colours and weights of equal,
// non-zero length (at most 256 clusters, HairFeatureOptions::clusters' range),
// finite, weights >= 0 summing to 1 within 1e-4. Throws InvalidData
// "WHAT: ..." naming the first bad cluster.
void validate_signature(const ColorSignature& s, const std::string& what);

}  // namespace hairfab
