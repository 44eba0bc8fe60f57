#include "hairfab/appearance/earth_movers_distance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// A basic cell of the transportation tableau: an edge between row node `row`
// and column node m + `col` of the basis tree.
struct Cell {
  int row, col;
  double flow;
};

// The transportation simplex on m > 0 sources and n > 0 sinks, every supply
// a and demand b > 0 and sum(a) = sum(b) up to rounding; cost m x n
// row-major, finite.
class TransportationSimplex {
 public:
  // bland_after: degenerate pivots in a row before Bland's rule takes over.
  TransportationSimplex(int m, int n, const double* a, const double* b, const double* cost,
                        int bland_after)
      : m_(m), n_(n), nodes_(m + n), bland_after_(bland_after), cost_(cost) {
    initial_basis(a, b);
    head_.assign(nodes_, -1);
    next_.resize(2 * basis_.size());
    prev_.resize(2 * basis_.size());
    for (int h = 0; h < int(2 * basis_.size()); ++h) link(h);
    parent_.assign(nodes_, -1);
    parent_cell_.assign(nodes_, -1);
    depth_.assign(nodes_, 0);
    potential_.assign(nodes_, 0.0);
    stack_.resize(nodes_);
    if (hang(0) != nodes_) throw InternalError("transportation simplex: the basis is not a tree");
  }

  // Pivots to optimality; returns sum cost_ij f_ij.
  double solve() {
    double max_cost = 0;
    for (std::size_t c = 0; c < std::size_t(m_) * n_; ++c)
      max_cost = std::max(max_cost, std::abs(cost_[c]));
    // Potentials are sums of up to m + n costs: their rounding is far below this.
    const double tolerance = 1e-10 * std::max(max_cost, 1e-300);
    const long max_pivots = 100L * m_ * n_ + 1000;
    int degenerate_run = 0;
    for (long pivot = 0;; ++pivot) {
      if (pivot > max_pivots) throw InternalError("transportation simplex: no convergence");
      const bool bland = degenerate_run >= bland_after_;
      int i = -1, j = -1;
      if (!(bland ? first_entering(tolerance, i, j) : block_entering(tolerance, i, j))) break;
      degenerate_run = pivot_on(i, j, bland) ? 0 : degenerate_run + 1;
    }
    double total = 0;
    for (const Cell& e : basis_) total += e.flow * cost(e.row, e.col);
    return total;
  }

 private:
  double cost(int i, int j) const { return cost_[std::size_t(i) * n_ + j]; }
  double reduced_cost(int i, int j) const {
    return cost(i, j) - potential_[i] - potential_[m_ + j];
  }

  // The row-minimum rule: row by row, each row's mass to its cheapest open
  // columns, each allocation as much as the row and column still hold
  // (O((m + n) n); with block pricing it beats the matrix-minimum rule's
  // sort of all m n cells, measured). Every allocation closes exactly one
  // line (the last one both), so the m + n - 1 allocations form a spanning
  // tree; closing the last open row (column) only together with the last
  // column (row) keeps it so when rounding leaves the sums a hair apart.
  void initial_basis(const double* a, const double* b) {
    std::vector<double> row_left(a, a + m_), col_left(b, b + n_);
    std::vector<char> col_open(n_, 1);
    int rows_open = m_, cols_open = n_;
    basis_.reserve(nodes_ - 1);
    for (int i = 0; i < m_; ++i) {
      for (bool row_open = true; row_open;) {
        int j = -1;
        for (int c = 0; c < n_; ++c)
          if (col_open[c] && (j < 0 || cost(i, c) < cost(i, j))) j = c;
        if (rows_open == 1 && cols_open == 1) {
          basis_.push_back({i, j, col_left[j]});
          break;
        }
        const bool close_row = cols_open == 1 || (rows_open > 1 && row_left[i] <= col_left[j]);
        const double x = close_row ? row_left[i] : col_left[j];
        basis_.push_back({i, j, x});
        row_left[i] = std::max(0.0, row_left[i] - x);
        col_left[j] = std::max(0.0, col_left[j] - x);
        if (close_row) {
          row_open = false;
          --rows_open;
        } else {
          col_open[j] = 0;
          --cols_open;
        }
      }
    }
    if (int(basis_.size()) != nodes_ - 1)
      throw InternalError("transportation simplex: no initial basis");
  }

  // Adjacency of the basis tree: half-edge 2k is cell k's end at its row
  // node, 2k + 1 its end at its column node, in doubly linked lists per node.
  int endpoint(int h) const {
    const Cell& c = basis_[h >> 1];
    return h & 1 ? m_ + c.col : c.row;
  }
  void link(int h) {
    const int v = endpoint(h);
    next_[h] = head_[v];
    prev_[h] = -1;
    if (head_[v] >= 0) prev_[head_[v]] = h;
    head_[v] = h;
  }
  void unlink(int h) {
    const int v = endpoint(h);
    (prev_[h] >= 0 ? next_[prev_[h]] : head_[v]) = next_[h];
    if (next_[h] >= 0) prev_[next_[h]] = prev_[h];
  }

  // Walks the subtree below `root` (whose parent, depth and potential are
  // set), setting parents, depths and the potentials u_i + v_j = c_ij.
  // Returns the number of nodes walked.
  int hang(int root) {
    int top = 0, walked = 0;
    stack_[top++] = root;
    while (top > 0) {
      const int v = stack_[--top];
      ++walked;
      for (int h = head_[v]; h >= 0; h = next_[h]) {
        const int k = h >> 1;
        if (k == parent_cell_[v]) continue;
        const int w = endpoint(h ^ 1);
        parent_[w] = v;
        parent_cell_[w] = k;
        depth_[w] = depth_[v] + 1;
        potential_[w] = cost(basis_[k].row, basis_[k].col) - potential_[v];
        stack_[top++] = w;
      }
    }
    return walked;
  }

  // Block search pricing (as LEMON's network simplex): scan the cells
  // cyclically from where the last search stopped, in blocks of about
  // sqrt(m n), and take the most negative reduced cost of the first block
  // that has one. False when no cell is negative (optimal).
  bool block_entering(double tolerance, int& enter_i, int& enter_j) {
    const long cells = long(m_) * n_;
    const long block = std::max(10L, long(std::sqrt(double(cells))));
    double best = -tolerance;
    enter_i = -1;
    long in_block = 0;
    for (long t = 0; t < cells; ++t) {
      const double r = reduced_cost(cursor_i_, cursor_j_);
      if (r < best) {
        best = r;
        enter_i = cursor_i_;
        enter_j = cursor_j_;
      }
      if (++cursor_j_ == n_) {
        cursor_j_ = 0;
        if (++cursor_i_ == m_) cursor_i_ = 0;
      }
      if (++in_block == block) {
        if (enter_i >= 0) return true;
        in_block = 0;
      }
    }
    return enter_i >= 0;
  }

  // Bland's rule: the first negative cell in row-major order.
  bool first_entering(double tolerance, int& enter_i, int& enter_j) const {
    for (enter_i = 0; enter_i < m_; ++enter_i)
      for (enter_j = 0; enter_j < n_; ++enter_j)
        if (reduced_cost(enter_i, enter_j) < -tolerance) return true;
    return false;
  }

  // Brings cell (i, j) into the basis: the cycle it closes is the tree path
  // from column node m + j to row node i, whose cells alternate -, +, ...
  // (the entering cell is +); the first "-" cell of least flow leaves (with
  // Bland's rule, the lowest-index one). The subtree cut off by the leaving
  // cell is re-hung from the entering one. Returns whether mass moved.
  bool pivot_on(int i, int j, bool bland) {
    path_p_.clear();
    path_q_.clear();
    for (int p = i, q = m_ + j; p != q;) {
      if (depth_[p] >= depth_[q]) {
        path_p_.push_back(parent_cell_[p]);
        p = parent_[p];
      } else {
        path_q_.push_back(parent_cell_[q]);
        q = parent_[q];
      }
    }
    // path_q_ then path_p_ reversed: column j to row i.
    const std::size_t from_q = path_q_.size();
    path_q_.insert(path_q_.end(), path_p_.rbegin(), path_p_.rend());
    const std::vector<int>& path = path_q_;
    std::size_t leave_at = 0;
    for (std::size_t t = 2; t < path.size(); t += 2) {
      const Cell& e = basis_[path[t]];
      const Cell& l = basis_[path[leave_at]];
      if (e.flow < l.flow || (bland && e.flow == l.flow &&
                              std::size_t(e.row) * n_ + e.col < std::size_t(l.row) * n_ + l.col))
        leave_at = t;
    }
    const int leave = path[leave_at];
    const double theta = basis_[leave].flow;
    for (std::size_t t = 0; t < path.size(); ++t) basis_[path[t]].flow += t % 2 ? theta : -theta;

    // The leaving cell on row i's side of the cycle cuts row i's subtree
    // off; otherwise column j's.
    const int inside = leave_at >= from_q ? i : m_ + j;
    const int outside = leave_at >= from_q ? m_ + j : i;
    unlink(2 * leave);
    unlink(2 * leave + 1);
    basis_[leave] = {i, j, theta};
    link(2 * leave);
    link(2 * leave + 1);
    parent_[inside] = outside;
    parent_cell_[inside] = leave;
    depth_[inside] = depth_[outside] + 1;
    potential_[inside] = cost(i, j) - potential_[outside];
    hang(inside);
    return theta > 0;
  }

  const int m_, n_, nodes_, bland_after_;
  const double* cost_;
  std::vector<Cell> basis_;
  std::vector<int> head_, next_, prev_;
  std::vector<int> parent_, parent_cell_, depth_, stack_;
  std::vector<double> potential_;  // u_i at node i, v_j at node m + j
  std::vector<int> path_p_, path_q_;
  int cursor_i_ = 0, cursor_j_ = 0;
};

// Returns sum cost_ij f_ij of an optimal flow (see TransportationSimplex).
double solve_transportation(int m, int n, const double* a, const double* b, const double* cost,
                            bool bland_only = false) {
  return TransportationSimplex(m, n, a, b, cost, bland_only ? 0 : m + n).solve();
}

// The weights of a signature, checked, as doubles normalised to sum 1.
std::vector<double> normalised_weights(const ColorSignature& s, const char* name) {
  if (s.colors.size() != s.weights.size())
    throw InvalidArgument(name, std::to_string(s.colors.size()) + " colours but " +
                                    std::to_string(s.weights.size()) + " weights");
  if (s.colors.empty()) throw InvalidArgument(name, "is an empty signature");
  double sum = 0;
  for (const float w : s.weights) {
    if (!std::isfinite(w) || w < 0)
      throw InvalidArgument(name, "weights must be finite and >= 0, got " + std::to_string(w));
    sum += w;
  }
  if (!(sum > 0)) throw InvalidArgument(name, "weights are all zero");
  std::vector<double> out(s.weights.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = s.weights[i] / sum;
  return out;
}

}  // namespace

double earth_movers_distance(const ColorSignature& a, const ColorSignature& b) {
  const std::vector<double> wa = normalised_weights(a, "signature a"),
                            wb = normalised_weights(b, "signature b");
  // Zero-weight clusters carry no mass: leaving them out keeps every supply
  // and demand of the solver positive.
  std::vector<double> supply, demand, cost;
  std::vector<Eigen::Vector3d> ca, cb;
  for (std::size_t i = 0; i < wa.size(); ++i)
    if (wa[i] > 0) {
      supply.push_back(wa[i]);
      ca.push_back(a.colors[i].cast<double>());
    }
  for (std::size_t j = 0; j < wb.size(); ++j)
    if (wb[j] > 0) {
      demand.push_back(wb[j]);
      cb.push_back(b.colors[j].cast<double>());
    }
  cost.resize(ca.size() * cb.size());
  for (std::size_t i = 0; i < ca.size(); ++i)
    for (std::size_t j = 0; j < cb.size(); ++j) cost[i * cb.size() + j] = (ca[i] - cb[j]).norm();
  for (const double c : cost)
    if (!std::isfinite(c)) throw InvalidArgument("signature", "colours must be finite");
  return solve_transportation(int(ca.size()), int(cb.size()), supply.data(), demand.data(),
                              cost.data());
}

double earth_movers_distance(std::span<const double> supply, std::span<const double> demand,
                             std::span<const double> cost) {
  return detail::earth_movers_distance(supply, demand, cost, false);
}

double detail::earth_movers_distance(std::span<const double> supply, std::span<const double> demand,
                                     std::span<const double> cost, bool bland_only) {
  if (supply.empty() || demand.empty())
    throw InvalidArgument("emd", "supply and demand must not be empty");
  if (supply.size() > (1u << 15) || demand.size() > (1u << 15))
    throw InvalidArgument("emd", "at most 32768 sources and sinks");
  if (cost.size() != supply.size() * demand.size())
    throw InvalidArgument("emd", "the cost matrix must hold " + std::to_string(supply.size()) +
                                     " x " + std::to_string(demand.size()) + " values, got " +
                                     std::to_string(cost.size()));
  const auto total = [](std::span<const double> x, const char* name) {
    double sum = 0;
    for (const double v : x) {
      if (!std::isfinite(v) || v < 0)
        throw InvalidArgument(std::string("emd ") + name,
                              "must be finite and >= 0, got " + std::to_string(v));
      sum += v;
    }
    return sum;
  };
  const double sa = total(supply, "supply"), sb = total(demand, "demand");
  for (const double c : cost)
    if (!std::isfinite(c)) throw InvalidArgument("emd cost", "must be finite");
  if (!(std::abs(sa - sb) <= 1e-6 * std::max(sa, sb)))
    throw InvalidArgument("emd", "supply sums to " + std::to_string(sa) + " but demand to " +
                                     std::to_string(sb) + "; they must be equal");
  if (sa == 0) return 0;

  std::vector<int> rows, cols;
  for (std::size_t i = 0; i < supply.size(); ++i)
    if (supply[i] > 0) rows.push_back(int(i));
  for (std::size_t j = 0; j < demand.size(); ++j)
    if (demand[j] > 0) cols.push_back(int(j));
  std::vector<double> a(rows.size()), b(cols.size()), c(rows.size() * cols.size());
  for (std::size_t i = 0; i < rows.size(); ++i) a[i] = supply[rows[i]];
  for (std::size_t j = 0; j < cols.size(); ++j) b[j] = demand[cols[j]] * (sa / sb);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < cols.size(); ++j)
      c[i * cols.size() + j] = cost[std::size_t(rows[i]) * demand.size() + cols[j]];
  return solve_transportation(int(rows.size()), int(cols.size()), a.data(), b.data(), c.data(),
                              bland_only);
}

Eigen::Vector3d signature_centroid(const ColorSignature& s) {
  const std::vector<double> w = normalised_weights(s, "signature");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < w.size(); ++i) centroid += w[i] * s.colors[i].cast<double>();
  return centroid;
}

double emd_centroid_lower_bound(const ColorSignature& a, const ColorSignature& b) {
  return (signature_centroid(a) - signature_centroid(b)).norm();
}

}  // namespace hairfab
