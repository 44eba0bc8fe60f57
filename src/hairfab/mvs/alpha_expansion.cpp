#include "hairfab/mvs/alpha_expansion.h"

#include <maxflow.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using MaxflowGraph = maxflow::Graph_DDD;  // double capacities: the energy is summed in double

struct Mrf {
  int w = 0, h = 0, L = 0;
  const float* data = nullptr;
  const std::uint8_t* active = nullptr;  // null = all active
  const float* right = nullptr;
  const float* down = nullptr;
  double lambda = 0, truncation = 0;

  bool on(std::size_t p) const { return active == nullptr || active[p] != 0; }
  double cost(std::size_t p, int l) const { return data[p * L + l]; }
  double smooth(int a, int b, float weight) const {
    return lambda * weight * std::min<double>(std::abs(a - b), truncation);
  }
};

void check_weights(const std::vector<float>& weights, std::size_t n, const char* name) {
  if (weights.size() != n)
    throw InvalidArgument(name, "needs width*height = " + std::to_string(n) + " weights, got " +
                                    std::to_string(weights.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::isfinite(weights[i]) && weights[i] >= 0))
      throw InvalidArgument(name, "weight " + std::to_string(i) + " must be finite and >= 0, got " +
                                      std::to_string(weights[i]));
}

Mrf make_mrf(int width, int height, int num_labels, const std::vector<float>& data,
             const std::vector<std::uint8_t>& active, const std::vector<float>& weight_right,
             const std::vector<float>& weight_down, double lambda, double truncation) {
  if (width < 1 || height < 1)
    throw InvalidArgument("alpha_expansion", "grid must be at least 1x1, got " + std::to_string(width) + "x" +
                                                 std::to_string(height));
  // Node ids and arc counts of libmaxflow are int: 2 arcs per edge, 2 edges per pixel.
  if (static_cast<long long>(width) * height > std::numeric_limits<int>::max() / 8)
    throw InvalidArgument("alpha_expansion", "grid too large for the max-flow library");
  if (num_labels < 2)
    throw InvalidArgument("alpha_expansion", "needs at least 2 labels, got " + std::to_string(num_labels));
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (data.size() / n != static_cast<std::size_t>(num_labels) || data.size() % n != 0)
    throw InvalidArgument("data", "needs width*height*num_labels = " + std::to_string(n) + "*" +
                                      std::to_string(num_labels) + " costs, got " + std::to_string(data.size()));
  for (std::size_t i = 0; i < data.size(); ++i)
    if (!(std::isfinite(data[i]) && data[i] >= 0))
      throw InvalidArgument("data", "cost of pixel " + std::to_string(i / num_labels) + " label " +
                                        std::to_string(i % num_labels) + " must be finite and >= 0, got " +
                                        std::to_string(data[i]));
  if (!active.empty() && active.size() != n)
    throw InvalidArgument("active", "needs width*height = " + std::to_string(n) + " bytes (or none), got " +
                                        std::to_string(active.size()));
  check_weights(weight_right, n, "weight_right");
  check_weights(weight_down, n, "weight_down");
  if (!(std::isfinite(lambda) && lambda >= 0))
    throw InvalidArgument("lambda", "must be finite and >= 0, got " + std::to_string(lambda));
  if (!(truncation > 0))  // +inf allowed: plain L1, still a metric
    throw InvalidArgument("truncation", "must be > 0, got " + std::to_string(truncation));
  Mrf m;
  m.w = width;
  m.h = height;
  m.L = num_labels;
  m.data = data.data();
  m.active = active.empty() ? nullptr : active.data();
  m.right = weight_right.data();
  m.down = weight_down.data();
  m.lambda = lambda;
  m.truncation = truncation;
  return m;
}

void check_labels(const Mrf& m, const std::vector<int>& labels, const char* name) {
  const std::size_t n = static_cast<std::size_t>(m.w) * m.h;
  if (labels.size() != n)
    throw InvalidArgument(name, "needs width*height = " + std::to_string(n) + " labels, got " +
                                    std::to_string(labels.size()));
  for (std::size_t p = 0; p < n; ++p)
    if (m.on(p) && (labels[p] < 0 || labels[p] >= m.L))
      throw InvalidArgument(name, "label of pixel " + std::to_string(p) + " must be in [0, " +
                                      std::to_string(m.L - 1) + "], got " + std::to_string(labels[p]));
}

double energy_of(const Mrf& m, const std::vector<int>& labels) {
  double e = 0;
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * m.w + x;
      if (!m.on(p)) continue;
      e += m.cost(p, labels[p]);
      if (x + 1 < m.w && m.on(p + 1)) e += m.smooth(labels[p], labels[p + 1], m.right[p]);
      if (y + 1 < m.h && m.on(p + m.w)) e += m.smooth(labels[p], labels[p + m.w], m.down[p]);
    }
  return e;
}

[[noreturn]] void maxflow_error(const char* message) {
  throw InvalidData(std::string("alpha_expansion: max-flow library: ") + message);
}

// The buffers of one expansion move, allocated once per call.
class Expander {
 public:
  explicit Expander(const Mrf& m)
      : m_(m),
        n_(static_cast<std::size_t>(m.w) * m.h),
        graph_(static_cast<int>(n_), static_cast<int>(2 * n_), maxflow_error),
        node_(n_, -1),
        pixel_of_node_(n_),
        unary_(n_),
        changed_(n_, 0) {}

  // Runs the expansion of `alpha` on `labels`; applies it and returns the
  // (negative) energy change when it lowers E, else leaves labels as they
  // are and returns 0.
  double expand(int alpha, std::vector<int>& labels, double energy) {
    const int w = m_.w;
    int nodes = 0;
    for (std::size_t p = 0; p < n_; ++p) {
      if (m_.on(p) && labels[p] != alpha) {
        node_[p] = nodes;
        pixel_of_node_[nodes] = static_cast<int>(p);
        // Cost of x = 1 (take alpha) minus cost of x = 0 (keep).
        unary_[nodes] = m_.cost(p, alpha) - m_.cost(p, labels[p]);
        ++nodes;
      } else {
        node_[p] = -1;
      }
    }
    if (nodes == 0) return 0;
    graph_.reset();
    graph_.add_node(nodes);
    auto edge = [&](std::size_t p, std::size_t q, float weight) {
      const int np = node_[p], nq = node_[q];
      if (np < 0 && nq < 0) return;  // both alpha (or inactive, excluded by the caller)
      if (np < 0) {                  // p is alpha: q pays V(alpha, f_q) to keep, 0 to take alpha
        unary_[nq] -= m_.smooth(alpha, labels[q], weight);
        return;
      }
      if (nq < 0) {
        unary_[np] -= m_.smooth(labels[p], alpha, weight);
        return;
      }
      const double a = m_.smooth(labels[p], labels[q], weight);  // E(0,0)
      const double b = m_.smooth(labels[p], alpha, weight);      // E(0,1)
      const double c = m_.smooth(alpha, labels[q], weight);      // E(1,0); E(1,1) = 0
      unary_[np] += c - a;
      unary_[nq] -= c;
      // B + C - A - D >= 0 by the triangle inequality; clamp float noise.
      const double cap = std::max(0.0, b + c - a);
      if (cap > 0) graph_.add_edge(np, nq, cap, 0);
    };
    for (int y = 0; y < m_.h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * w + x;
        if (!m_.on(p)) continue;
        if (x + 1 < w && m_.on(p + 1)) edge(p, p + 1, m_.right[p]);
        if (y + 1 < m_.h && m_.on(p + w)) edge(p, p + w, m_.down[p]);
      }
    // x = 1 <=> the sink segment: its cost is paid by cutting source -> node.
    for (int i = 0; i < nodes; ++i) {
      if (unary_[i] > 0)
        graph_.add_tweights(i, unary_[i], 0);
      else if (unary_[i] < 0)
        graph_.add_tweights(i, 0, -unary_[i]);
    }
    graph_.maxflow();

    // The exact energy change over the pixels that switch.
    changed_list_.clear();
    for (int i = 0; i < nodes; ++i)
      if (graph_.what_segment(i) == MaxflowGraph::SINK) {
        const int p = pixel_of_node_[i];
        changed_[p] = 1;
        changed_list_.push_back(p);
      }
    if (changed_list_.empty()) return 0;
    double delta = 0;
    auto new_label = [&](std::size_t q) { return changed_[q] ? alpha : labels[q]; };
    auto pair = [&](std::size_t p, std::size_t q, float weight) {
      // Each edge once: when both ends change, from the smaller index.
      if (changed_[q] && q < p) return;
      delta += m_.smooth(alpha, new_label(q), weight) - m_.smooth(labels[p], labels[q], weight);
    };
    for (int pi : changed_list_) {
      const std::size_t p = pi;
      const int x = static_cast<int>(p % w), y = static_cast<int>(p / w);
      delta += m_.cost(p, alpha) - m_.cost(p, labels[p]);
      if (x + 1 < w && m_.on(p + 1)) pair(p, p + 1, m_.right[p]);
      if (x > 0 && m_.on(p - 1)) pair(p, p - 1, m_.right[p - 1]);
      if (y + 1 < m_.h && m_.on(p + w)) pair(p, p + w, m_.down[p]);
      if (y > 0 && m_.on(p - w)) pair(p, p - w, m_.down[p - w]);
    }
    // Ties and rounding noise are not improvements (they would keep cycles going).
    const bool better = delta < -1e-12 * (1.0 + std::abs(energy));
    for (int p : changed_list_) {
      changed_[p] = 0;
      if (better) labels[p] = alpha;
    }
    return better ? delta : 0;
  }

 private:
  const Mrf& m_;
  std::size_t n_;
  MaxflowGraph graph_;
  std::vector<int> node_;           // pixel -> node, -1 when not in the graph
  std::vector<int> pixel_of_node_;  // node -> pixel
  std::vector<double> unary_;       // per node: cost(x = 1) - cost(x = 0)
  std::vector<std::uint8_t> changed_;
  std::vector<int> changed_list_;
};

}  // namespace

double mrf_energy(int width, int height, int num_labels, const std::vector<float>& data,
                  const std::vector<std::uint8_t>& active, const std::vector<float>& weight_right,
                  const std::vector<float>& weight_down, double lambda, double truncation,
                  const std::vector<int>& labels) {
  const Mrf m = make_mrf(width, height, num_labels, data, active, weight_right, weight_down, lambda, truncation);
  check_labels(m, labels, "labels");
  return energy_of(m, labels);
}

LabelGrid alpha_expansion(int width, int height, int num_labels, const std::vector<float>& data,
                          const std::vector<std::uint8_t>& active, const std::vector<float>& weight_right,
                          const std::vector<float>& weight_down, double lambda, double truncation,
                          const AlphaExpansionOptions& options, const std::vector<int>* initial) {
  options.validate();
  const Mrf m = make_mrf(width, height, num_labels, data, active, weight_right, weight_down, lambda, truncation);
  const std::size_t n = static_cast<std::size_t>(width) * height;
  LabelGrid out;
  out.width = width;
  out.height = height;
  out.labels.assign(n, -1);
  if (initial) {
    check_labels(m, *initial, "initial");
    for (std::size_t p = 0; p < n; ++p)
      if (m.on(p)) out.labels[p] = (*initial)[p];
  } else {
    for (std::size_t p = 0; p < n; ++p)
      if (m.on(p)) {
        const float* c = m.data + p * num_labels;
        out.labels[p] = static_cast<int>(std::min_element(c, c + num_labels) - c);
      }
  }
  double energy = energy_of(m, out.labels);
  out.cycle_energies.push_back(energy);
  const bool any_active = m.active == nullptr || std::any_of(active.begin(), active.end(), [](auto a) { return a; });
  if (!any_active || lambda == 0) {  // WTA is then optimal (no pair terms)
    out.energy = energy;
    return out;
  }

  Expander expander(m);
  // A label whose expansion failed need not be tried again until some other
  // move has changed the labelling (the move would be the same one).
  long long move = 0, last_change = -1;
  std::vector<long long> last_fail(num_labels, -2);
  for (int cycle = 0; cycle < options.max_cycles; ++cycle) {
    bool improved = false;
    for (int alpha = 0; alpha < num_labels; ++alpha, ++move) {
      if (last_fail[alpha] > last_change) continue;
      const double delta = expander.expand(alpha, out.labels, energy);
      if (delta < 0) {
        energy += delta;
        last_change = move;
        improved = true;
        assert(std::abs(energy - energy_of(m, out.labels)) <= 1e-6 * (1 + std::abs(energy)));
      } else {
        last_fail[alpha] = move;
      }
    }
    ++out.cycles;
    // Re-summed from scratch so that the reported energy has no drift.
    energy = energy_of(m, out.labels);
    out.cycle_energies.push_back(energy);
    if (!improved) break;
  }
  out.energy = energy;
  return out;
}

}  // namespace hairfab
