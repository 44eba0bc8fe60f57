// The earth mover's distance of Rubner, Tomasi, Guibas, "The Earth Mover's
// Distance as a Metric for Image Retrieval" (IJCV 2000), the metric of
// Bonneel et al. 2009 sec. 4.1 between colour signatures: the least work
// sum_ij d_ij f_ij that moves one signature's mass onto the other's, with
// the Euclidean Lab distance as ground distance d_ij.
//
// Solved exactly, in double precision, by the transportation simplex
// (Hitchcock 1941, Dantzig 1951; the method Rubner et al. use): a
// row-minimum initial basic solution, then pivots on the spanning tree of
// basic cells, whose u-v potentials are updated only on the subtree a pivot
// re-hangs; the entering cell by block search (the most negative reduced
// cost in the first block of ~sqrt(m n) cells that has one, as LEMON's
// network simplex). Degenerate pivots (zero step) cannot cycle: after
// m + n of them in a row the pivots follow Bland's rule (Bland 1977: the
// lowest index enters and leaves) until a step moves mass. Optimal when
// every reduced cost is >= -1e-10 max|d_ij|.
//
// Cost: about 0.2 ms for 50 x 50 clusters, 4x faster than cv::EMD
// (bench/appearance_bench.cpp). Thread-safe (no shared state).
#pragma once

#include <Eigen/Core>
#include <span>

#include "hairfab/appearance/hair_feature.h"

namespace hairfab {

// The EMD of two signatures, each normalised to total weight 1 (so small
// float rounding of their sums does not matter): sum_ij f_ij |C^a_i - C^b_j|,
// in Lab units. Symmetric, 0 for identical signatures, a metric for equal
// masses (Rubner et al.). Zero-weight clusters take no part. Throws
// InvalidArgument for an empty signature, colours and weights of different
// lengths, non-finite colours, or weights that are negative, non-finite or
// all zero.
double earth_movers_distance(const ColorSignature& a, const ColorSignature& b);

// The general transportation problem: m = supply.size() sources and
// n = demand.size() sinks (each 1 to 32768), cost m x n row-major
// (cost[i * n + j] from source i to sink j); every value finite, supplies
// and demands >= 0, their sums equal within 1e-6 relative (the demands are
// then scaled to the supply's sum). Returns the least total cost
// sum_ij cost_ij f_ij (not divided by the total mass; for masses summing to
// 1 it is Rubner's EMD). Throws InvalidArgument otherwise.
double earth_movers_distance(std::span<const double> supply, std::span<const double> demand,
                             std::span<const double> cost);

// The weighted mean of a signature's Lab colours (weights normalised to sum
// 1). Same throws as the EMD.
Eigen::Vector3d signature_centroid(const ColorSignature& s);

// Rubner et al.'s lower bound for equal masses: the Lab distance
// between the signatures' weighted centroids, <= earth_movers_distance(a, b)
// (the ground distance is a norm). O(m + n). Same throws as the EMD.
double emd_centroid_lower_bound(const ColorSignature& a, const ColorSignature& b);

namespace detail {
// The general form with every pivot by Bland's rule (the anti-cycling
// fallback, which real problems rarely reach): for tests.
double earth_movers_distance(std::span<const double> supply, std::span<const double> demand,
                             std::span<const double> cost, bool bland_only);
}  // namespace detail

}  // namespace hairfab
