// Alpha-expansion (Boykov, Veksler, Zabih 2001, "Fast approximate energy
// minimization via graph cuts", sec. 4) for the depth MRF of Luo et al. 2012
// sec. 3 on a 4-connected pixel grid:
//
//   E(D) = sum_p D_p(d_p) + lambda sum_{p~q} w_pq min(|d_p - d_q|, T)
//
// D_p: the data cost of label d_p at pixel p (>= 0); w_pq >= 0: the per-edge
// smoothness weight (Luo: exp(-|O_p - O_q|^2 / (2 sigma_o^2)), from the
// orientation field, computed by the caller); T: the truncation in label
// units. Truncated L1 is a metric, so the expansion move's binary energy is
// submodular and one min cut solves it exactly; the local minimum w.r.t.
// expansion moves is within a factor 2 max/min of V (= 2 for truncated L1
// with integer labels and T >= 1) of the global optimum (Boykov 2001 thm 6.1).
//
// One expansion move on label alpha: every active pixel either keeps its
// label (x_p = 0) or takes alpha (x_p = 1). Each edge's 2-label term
// E(x_p, x_q) with A = E(0,0), B = E(0,1), C = E(1,0), D = E(1,1) is
// reparametrised (Kolmogorov & Zabih 2004, "What energy functions can be
// minimized via graph cuts", thm 3.1) as
//   A + (C - A) x_p + (D - C) x_q + (B + C - A - D) (1 - x_p) x_q,
// i.e. two unary terms and one n-link p -> q of capacity B + C - A - D >= 0
// (the triangle inequality of the metric). Pixels already labelled alpha
// are not in the graph (both choices are alpha); their edges become unary
// terms of the neighbour. No auxiliary nodes are needed (unlike Boykov's
// original construction). The graph is solved with Boykov-Kolmogorov
// max-flow (libmaxflow 3, "An experimental comparison of min-cut/max-flow
// algorithms", PAMI 2004).
//
// A move is applied only when it lowers the energy (computed exactly from
// the pixels that change, in double), so the energy never rises. Cycles
// sweep the labels in order 0..L-1 until a cycle lowers nothing or
// max_cycles is reached; a label whose last expansion failed is skipped
// while the labelling has not changed since (the move would be identical).
#pragma once

#include <cstdint>
#include <vector>

#include "hairfab/util/fields.h"
#include "hairfab/util/options.h"

namespace hairfab {

struct AlphaExpansionOptions {
  // Sweeps over all labels at most; stops earlier when a sweep improves nothing.
  int max_cycles = 5;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("max_cycles", s.max_cycles,
      {.min = 1, .max = 1000, .help = "at most this many sweeps of expansion moves over all labels",
       .ref = "Boykov et al. 2001 sec. 4 (iterate until no expansion lowers E); ours: the cap, since "
              "nearly all of the decrease comes in the first 2-3 cycles (Boykov 2001 sec. 8)"});
  }
  void validate() const { validate_fields(*this, "alpha_expansion"); }
};

struct LabelGrid {
  int width = 0, height = 0;
  std::vector<int> labels;  // width * height, row-major; -1 on inactive pixels
  double energy = 0;        // E of `labels`
  int cycles = 0;           // sweeps over the labels that were run
  // E after initialisation (index 0) and after each cycle: non-increasing.
  std::vector<double> cycle_energies;
};

// data: width*height*num_labels costs, pixel-major (data[(y*width + x) *
//   num_labels + l]), each >= 0 and finite (on inactive pixels too).
// active: width*height bytes, nonzero = the pixel takes part (inside the
//   hair mask); empty = all. Inactive pixels get label -1 and no edges.
// weight_right / weight_down: width*height weights w_pq >= 0 of the edge
//   from (x, y) to (x+1, y) / (x, y+1); the last column's / row's are unused.
// lambda >= 0: the smoothness weight; truncation > 0 (may be infinite: L1).
// initial: optional starting labels (width*height, in [0, num_labels) on
//   active pixels); else the per-pixel data argmin (winner-take-all).
// Throws InvalidArgument on sizes that do not match, num_labels < 2,
// non-positive sizes, a NaN/negative cost or weight, bad lambda/truncation
// or an initial label out of range.
LabelGrid alpha_expansion(int width, int height, int num_labels, const std::vector<float>& data,
                          const std::vector<std::uint8_t>& active, const std::vector<float>& weight_right,
                          const std::vector<float>& weight_down, double lambda, double truncation,
                          const AlphaExpansionOptions& options = {}, const std::vector<int>* initial = nullptr);

// E(labels) for the same inputs (checked the same way; labels must be in
// range on active pixels, inactive ones are ignored).
double mrf_energy(int width, int height, int num_labels, const std::vector<float>& data,
                  const std::vector<std::uint8_t>& active, const std::vector<float>& weight_right,
                  const std::vector<float>& weight_down, double lambda, double truncation,
                  const std::vector<int>& labels);

}  // namespace hairfab
