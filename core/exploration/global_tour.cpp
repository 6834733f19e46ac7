#include "core/exploration/global_tour.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/common/check.h"

namespace parallax::exploration {

void TourCostParams::visit(ParamVisitor& v) {
  v.value("max_velocity_mps", max_velocity_mps, ParamRange::positive());
  v.value("max_yaw_rate_radps", max_yaw_rate_radps, ParamRange::positive());
  v.value("intermediate_yaw", intermediate_yaw);
  v.value("motion_consistency_weight", motion_consistency_weight, ParamRange::nonNegative());
}

void TourCostParams::validate() const {}

void TourSolverParams::visit(ParamVisitor& v) {
  v.value("exact_max_nodes", exact_max_nodes, ParamRange::between(1, 16)); // 2^15 x 16 states at most
  v.value("time_budget_ms", time_budget_ms, ParamRange::positive());
  v.value("max_iterations", max_iterations, ParamRange::between(0, 1000000));
  v.value("work_budget", work_budget, ParamRange::between(1, 1000000000));
  v.value("seed", seed);
}

void TourSolverParams::validate() const {}

double connectionCost(const Vec3& p_i, double yaw_i, const Vec3& p_j, double yaw_j, double path_length_m,
                      const TourCostParams& p) {
  const double translation_s = path_length_m / p.max_velocity_mps;
  double rotation_rad = std::abs(angleDiff(yaw_j, yaw_i));
  const Vec3 d = p_j - p_i;
  if (p.intermediate_yaw && d.head<2>().norm() > 1e-6) {
    const double gamma = std::atan2(d.y(), d.x());  // paper: gamma_k = atan((p_j - p_i)_y / (p_j - p_i)_x)
    rotation_rad = std::abs(angleDiff(gamma, yaw_i)) + std::abs(angleDiff(yaw_j, gamma));
  }
  return std::max(translation_s, rotation_rad / p.max_yaw_rate_radps);
}

double openTourCost(const Eigen::MatrixXd& cost, const std::vector<int>& order) {
  double c = 0.0;
  for (std::size_t k = 0; k + 1 < order.size(); ++k) c += cost(order[k], order[k + 1]);
  return c;
}

TourResult solveOpenTourExact(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows());
  PARALLAX_CHECK(n >= 1 && n <= 16 && cost.cols() == n);
  if (n == 1) return {{0}, 0.0, true};
  // dp[mask][j]: cheapest path from 0 through the nodes of `mask` (over 1..n-1), ending at j.
  const int m = n - 1;
  const std::size_t states = std::size_t(1) << m;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dp(states * m, kInf);
  std::vector<std::int8_t> parent(states * m, -1);
  for (int j = 0; j < m; ++j) dp[(std::size_t(1) << j) * m + j] = cost(0, j + 1);
  for (std::size_t mask = 1; mask < states; ++mask) {
    for (int j = 0; j < m; ++j) {
      if (!(mask & (std::size_t(1) << j))) continue;
      const double base = dp[mask * m + j];
      if (base == kInf) continue;
      for (int k = 0; k < m; ++k) {
        if (mask & (std::size_t(1) << k)) continue;
        const std::size_t next = mask | (std::size_t(1) << k);
        const double c = base + cost(j + 1, k + 1);
        if (c < dp[next * m + k]) {
          dp[next * m + k] = c;
          parent[next * m + k] = static_cast<std::int8_t>(j);
        }
      }
    }
  }
  const std::size_t full = states - 1;
  int last = 0;
  for (int j = 1; j < m; ++j) {
    if (dp[full * m + j] < dp[full * m + last]) last = j;
  }
  TourResult r;
  r.cost = dp[full * m + last];
  r.exact = true;
  std::size_t mask = full;
  for (int j = last; j >= 0;) {
    r.order.push_back(j + 1);
    const int p = parent[mask * m + j];
    mask &= ~(std::size_t(1) << j);
    j = p;
  }
  r.order.push_back(0);
  std::reverse(r.order.begin(), r.order.end());
  return r;
}

namespace {

// Local search on an open path whose first node is fixed.
class LocalSearch {
 public:
  explicit LocalSearch(const Eigen::MatrixXd& cost) : c_(cost) {}

  void improve(std::vector<int>& r) {
    bool improved = true;
    while (improved) {
      improved = twoOpt(r) || orOpt(r);
    }
  }

 private:
  // Reverses r[i..j] (1 <= i < j) when that lowers the cost. Prefix sums of forward and backward
  // edge costs make each move O(1) despite the asymmetry.
  bool twoOpt(std::vector<int>& r) {
    const int n = static_cast<int>(r.size());
    fwd_.assign(n, 0.0);
    bwd_.assign(n, 0.0);
    for (int k = 1; k < n; ++k) {
      fwd_[k] = fwd_[k - 1] + c_(r[k - 1], r[k]);
      bwd_[k] = bwd_[k - 1] + c_(r[k], r[k - 1]);
    }
    for (int i = 1; i < n - 1; ++i) {
      for (int j = i + 1; j < n; ++j) {
        double before = c_(r[i - 1], r[i]) + (fwd_[j] - fwd_[i]);
        double after = c_(r[i - 1], r[j]) + (bwd_[j] - bwd_[i]);
        if (j + 1 < n) {
          before += c_(r[j], r[j + 1]);
          after += c_(r[i], r[j + 1]);
        }
        if (after < before - 1e-9) {
          std::reverse(r.begin() + i, r.begin() + j + 1);
          return true;
        }
      }
    }
    return false;
  }

  // Moves a segment of 1-3 nodes elsewhere, forwards or reversed.
  bool orOpt(std::vector<int>& r) {
    const int n = static_cast<int>(r.size());
    const double base = openTourCost(c_, r);
    for (int len = 1; len <= 3; ++len) {
      for (int i = 1; i + len <= n; ++i) {
        std::vector<int> rest;
        rest.reserve(n);
        rest.insert(rest.end(), r.begin(), r.begin() + i);
        rest.insert(rest.end(), r.begin() + i + len, r.end());
        std::vector<int> seg(r.begin() + i, r.begin() + i + len);
        const double removed_cost = base - openTourCost(c_, rest);  // what taking seg out saves
        for (int reversed = 0; reversed < (len > 1 ? 2 : 1); ++reversed) {
          if (reversed) std::reverse(seg.begin(), seg.end());
          const double inner = openTourCost(c_, seg);
          for (int pos = 1; pos <= static_cast<int>(rest.size()); ++pos) {
            if (pos == i && !reversed) continue;  // the same tour
            // Cost of inserting seg between rest[pos-1] and rest[pos].
            const int a = rest[pos - 1];
            double delta = c_(a, seg.front()) + inner;
            if (pos < static_cast<int>(rest.size())) delta += c_(seg.back(), rest[pos]) - c_(a, rest[pos]);
            if (delta < removed_cost - 1e-9) {
              rest.insert(rest.begin() + pos, seg.begin(), seg.end());
              r = std::move(rest);
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  const Eigen::MatrixXd& c_;
  std::vector<double> fwd_, bwd_;
};

std::vector<int> nearestNeighbour(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows());
  std::vector<int> order{0};
  std::vector<bool> used(n, false);
  used[0] = true;
  for (int k = 1; k < n; ++k) {
    int best = -1;
    for (int j = 0; j < n; ++j) {
      if (!used[j] && (best < 0 || c(order.back(), j) < c(order.back(), best))) best = j;
    }
    used[best] = true;
    order.push_back(best);
  }
  return order;
}

std::vector<int> cheapestInsertion(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows());
  std::vector<int> order{0};
  std::vector<bool> used(n, false);
  used[0] = true;
  for (int k = 1; k < n; ++k) {
    double best = std::numeric_limits<double>::infinity();
    int best_node = -1, best_pos = -1;
    for (int j = 0; j < n; ++j) {
      if (used[j]) continue;
      for (int pos = 1; pos <= static_cast<int>(order.size()); ++pos) {
        double d = c(order[pos - 1], j);
        if (pos < static_cast<int>(order.size())) d += c(j, order[pos]) - c(order[pos - 1], order[pos]);
        if (d < best) {
          best = d;
          best_node = j;
          best_pos = pos;
        }
      }
    }
    used[best_node] = true;
    order.insert(order.begin() + best_pos, best_node);
  }
  return order;
}

}  // namespace

TourResult solveOpenTourHeuristic(const Eigen::MatrixXd& cost, const TourSolverParams& params) {
  const int n = static_cast<int>(cost.rows());
  PARALLAX_CHECK(n >= 1 && cost.cols() == n);
  if (n <= 2) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    return {order, openTourCost(cost, order), n <= 2};
  }
  const auto start = std::chrono::steady_clock::now();
  LocalSearch search(cost);
  std::vector<int> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (auto order : {nearestNeighbour(cost), cheapestInsertion(cost)}) {
    search.improve(order);
    const double c = openTourCost(cost, order);
    if (c < best_cost) {
      best_cost = c;
      best = order;
    }
  }
  // Iterated local search: a double-bridge kick of the best tour, then local search again.
  std::mt19937_64 rng(params.seed);
  std::vector<int> current = best;
  double current_cost = best_cost;
  // A deterministic work cap: the local search costs ~n^2 per perturbation, so large
  // instances get fewer perturbations and every run gives the same tour.
  const int iterations = std::min(params.max_iterations, std::max(10, params.work_budget / std::max(1, int(n) * int(n))));
  for (int it = 0; it < iterations && n >= 5; ++it) {
    const double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (elapsed_ms > params.time_budget_ms) break;
    std::vector<int> cut = {1 + int(rng() % (n - 1)), 1 + int(rng() % (n - 1)), 1 + int(rng() % (n - 1))};
    std::sort(cut.begin(), cut.end());
    if (cut[0] == cut[1] || cut[1] == cut[2]) continue;
    std::vector<int> kicked(current.begin(), current.begin() + cut[0]);
    kicked.insert(kicked.end(), current.begin() + cut[1], current.begin() + cut[2]);
    kicked.insert(kicked.end(), current.begin() + cut[0], current.begin() + cut[1]);
    kicked.insert(kicked.end(), current.begin() + cut[2], current.end());
    search.improve(kicked);
    const double c = openTourCost(cost, kicked);
    if (c < best_cost - 1e-9) {
      best_cost = c;
      best = kicked;
    }
    if (c <= current_cost) {
      current = std::move(kicked);
      current_cost = c;
    } else {
      current = best;
      current_cost = best_cost;
    }
  }
  return {best, best_cost, false};
}

TourResult solveOpenTour(const Eigen::MatrixXd& cost, const TourSolverParams& params) {
  validateParams(params);
  if (cost.rows() <= params.exact_max_nodes) return solveOpenTourExact(cost);
  return solveOpenTourHeuristic(cost, params);
}

}  // namespace parallax::exploration
