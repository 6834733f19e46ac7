#include "core/fleet/cell_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/common/errors.h"

namespace parallax::fleet {

void AssignmentParams::visit(ParamVisitor& v) {
  v.value("capacity_slack", capacity_slack, ParamRange::nonNegative());
  v.value("overload_penalty_per_m3", overload_penalty_per_m3, ParamRange::nonNegative());
  v.value("max_perturbations", max_perturbations, ParamRange::between(0, 100000));
  v.value("acceptance_margin", acceptance_margin, ParamRange::between(0.0, 1.0));
  v.value("seed", seed);
}

void AssignmentParams::validate() const {}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kStart = -1;  // the drone's own position as the predecessor of a route's first cell

void checkProblem(const AssignmentProblem& p) {
  const int n = p.drones(), m = p.cells();
  if (n < 1) throw InputError("cell assignment: no drone");
  if (p.cell_to_cell.rows() != m || p.cell_to_cell.cols() != m)
    throw InputError("cell assignment: cell_to_cell must be " + std::to_string(m) + " x " + std::to_string(m));
  if (static_cast<int>(p.demand.size()) != m) throw InputError("cell assignment: one demand per cell expected");
  if (!p.share.empty() && static_cast<int>(p.share.size()) != n) throw InputError("cell assignment: one share per drone expected");
  if (!p.fixed_drone.empty() && static_cast<int>(p.fixed_drone.size()) != m)
    throw InputError("cell assignment: fixed_drone must have one entry per cell");
  for (const int k : p.fixed_drone)
    if (k < -1 || k >= n) throw InputError("cell assignment: fixed_drone names drone " + std::to_string(k) + " of " + std::to_string(n));
  if (!p.drone_to_cell.allFinite() || !p.cell_to_cell.allFinite()) throw InputError("cell assignment: costs must be finite");
}

int fixedOf(const AssignmentProblem& p, int cell) { return p.fixed_drone.empty() ? -1 : p.fixed_drone[cell]; }

/// The state of the local search: routes, their costs and loads, and the objective's parts.
class Solution {
 public:
  Solution(const AssignmentProblem& p, const std::vector<double>& capacity, double penalty)
      : p_(&p), capacity_(&capacity), penalty_(penalty), routes_(p.drones()), cost_(p.drones(), 0.0), load_(p.drones(), 0.0) {}

  double edge(int k, int from, int to) const { return from == kStart ? p_->drone_to_cell(k, to) : p_->cell_to_cell(from, to); }
  double over(int k, double load) const { return std::max(0.0, load - (*capacity_)[k]); }
  double objective() const {
    double c = 0.0;
    for (int k = 0; k < p_->drones(); ++k) c += cost_[k] + penalty_ * over(k, load_[k]);
    return c;
  }
  const std::vector<std::vector<int>>& routes() const { return routes_; }
  std::vector<std::vector<int>>& mutableRoutes() { return routes_; }
  void recompute() {
    for (int k = 0; k < p_->drones(); ++k) {
      cost_[k] = routeCost(*p_, k, routes_[k]);
      load_[k] = 0.0;
      for (const int c : routes_[k]) load_[k] += p_->demand[c];
    }
  }
  bool allowedOn(int k, const std::vector<int>& route) const {
    return std::all_of(route.begin(), route.end(), [&](int c) { return fixedOf(*p_, c) < 0 || fixedOf(*p_, c) == k; });
  }
  int prev(int k, int pos) const { return pos == 0 ? kStart : routes_[k][pos - 1]; }

  /// Best position to insert `cell` into route k, and the objective's change.
  std::pair<int, double> bestInsertion(int k, int cell) const {
    const auto& r = routes_[k];
    double best = kInf;
    int at = 0;
    for (int pos = 0; pos <= static_cast<int>(r.size()); ++pos) {
      const int a = prev(k, pos);
      double d = edge(k, a, cell);
      if (pos < static_cast<int>(r.size())) d += p_->cell_to_cell(cell, r[pos]) - edge(k, a, r[pos]);
      if (d < best) {
        best = d;
        at = pos;
      }
    }
    const double load_delta = penalty_ * (over(k, load_[k] + p_->demand[cell]) - over(k, load_[k]));
    return {at, best + load_delta};
  }
  /// The objective's change when the cell at `pos` leaves route k.
  double removalDelta(int k, int pos) const {
    const auto& r = routes_[k];
    const int a = prev(k, pos), c = r[pos];
    double d = -edge(k, a, c);
    if (pos + 1 < static_cast<int>(r.size())) d += edge(k, a, r[pos + 1]) - p_->cell_to_cell(c, r[pos + 1]);
    return d + penalty_ * (over(k, load_[k] - p_->demand[c]) - over(k, load_[k]));
  }
  void insert(int k, int pos, int cell) {
    routes_[k].insert(routes_[k].begin() + pos, cell);
    cost_[k] = routeCost(*p_, k, routes_[k]);
    load_[k] += p_->demand[cell];
  }
  int remove(int k, int pos) {
    const int c = routes_[k][pos];
    routes_[k].erase(routes_[k].begin() + pos);
    cost_[k] = routeCost(*p_, k, routes_[k]);
    load_[k] -= p_->demand[c];
    return c;
  }

  /// Relocate: the first move of one cell to another place (any route) that improves.
  bool relocate() {
    for (int k = 0; k < p_->drones(); ++k) {
      for (int pos = 0; pos < static_cast<int>(routes_[k].size()); ++pos) {
        const int c = routes_[k][pos];
        const double gain = removalDelta(k, pos);
        const int fixed = fixedOf(*p_, c);
        for (int l = 0; l < p_->drones(); ++l) {
          if (fixed >= 0 && l != fixed) continue;
          if (l == k) {
            // Within the route: evaluate on a copy (the removal shifts positions).
            std::vector<int> r = routes_[k];
            r.erase(r.begin() + pos);
            for (int q = 0; q <= static_cast<int>(r.size()); ++q) {
              if (q == pos) continue;
              std::vector<int> t = r;
              t.insert(t.begin() + q, c);
              if (routeCost(*p_, k, t) < cost_[k] - kEps) {
                routes_[k] = std::move(t);
                cost_[k] = routeCost(*p_, k, routes_[k]);
                return true;
              }
            }
            continue;
          }
          const auto [at, add] = bestInsertion(l, c);
          if (gain + add < -kEps) {
            remove(k, pos);
            insert(l, at, c);
            return true;
          }
        }
      }
    }
    return false;
  }

  /// Routes k and l become `nk` and `nl` if that lowers the objective.
  bool replaceIfBetter(int k, int l, std::vector<int> nk, std::vector<int> nl) {
    double lk = 0.0, ll = 0.0;
    for (const int c : nk) lk += p_->demand[c];
    for (const int c : nl) ll += p_->demand[c];
    const double ck = routeCost(*p_, k, nk), cl = routeCost(*p_, l, nl);
    const double before = cost_[k] + cost_[l] + penalty_ * (over(k, load_[k]) + over(l, load_[l]));
    if (ck + cl + penalty_ * (over(k, lk) + over(l, ll)) >= before - kEps) return false;
    routes_[k] = std::move(nk);
    routes_[l] = std::move(nl);
    cost_[k] = ck;
    cost_[l] = cl;
    load_[k] = lk;
    load_[l] = ll;
    return true;
  }

  /// Exchange: two cells of different routes swap places.
  bool exchange() {
    for (int k = 0; k < p_->drones(); ++k) {
      for (int l = k + 1; l < p_->drones(); ++l) {
        for (int i = 0; i < static_cast<int>(routes_[k].size()); ++i) {
          const int a = routes_[k][i];
          if (fixedOf(*p_, a) >= 0) continue;
          for (int j = 0; j < static_cast<int>(routes_[l].size()); ++j) {
            const int b = routes_[l][j];
            if (fixedOf(*p_, b) >= 0) continue;
            std::vector<int> rk = routes_[k], rl = routes_[l];
            rk[i] = b;
            rl[j] = a;
            if (replaceIfBetter(k, l, std::move(rk), std::move(rl))) return true;
          }
        }
      }
    }
    return false;
  }

  /// 2-opt: a segment of one route reversed (asymmetric costs: the route is re-costed).
  bool twoOpt() {
    for (int k = 0; k < p_->drones(); ++k) {
      const int len = static_cast<int>(routes_[k].size());
      for (int i = 0; i + 1 < len; ++i) {
        for (int j = i + 1; j < len; ++j) {
          std::vector<int> r = routes_[k];
          std::reverse(r.begin() + i, r.begin() + j + 1);
          const double c = routeCost(*p_, k, r);
          if (c < cost_[k] - kEps) {
            routes_[k] = std::move(r);
            cost_[k] = c;
            return true;
          }
        }
      }
    }
    return false;
  }

  /// 2-opt*: two routes swap their tails (the VRP move that relocate and exchange miss).
  bool swapTails() {
    for (int k = 0; k < p_->drones(); ++k) {
      for (int l = k + 1; l < p_->drones(); ++l) {
        const auto& rk = routes_[k];
        const auto& rl = routes_[l];
        for (int i = 0; i <= static_cast<int>(rk.size()); ++i) {
          for (int j = 0; j <= static_cast<int>(rl.size()); ++j) {
            if (i == static_cast<int>(rk.size()) && j == static_cast<int>(rl.size())) continue;
            std::vector<int> nk(rk.begin(), rk.begin() + i), nl(rl.begin(), rl.begin() + j);
            nk.insert(nk.end(), rl.begin() + j, rl.end());
            nl.insert(nl.end(), rk.begin() + i, rk.end());
            if (!allowedOn(k, nk) || !allowedOn(l, nl)) continue;
            if (replaceIfBetter(k, l, std::move(nk), std::move(nl))) return true;
          }
        }
      }
    }
    return false;
  }

  void localSearch() {
    while (relocate() || exchange() || twoOpt() || swapTails()) {
    }
  }

 private:
  static constexpr double kEps = 1e-9;
  // Pointers, not references: solutions are copied and assigned in the iterated search.
  const AssignmentProblem* p_;
  const std::vector<double>* capacity_;
  double penalty_;
  std::vector<std::vector<int>> routes_;
  std::vector<double> cost_, load_;
};

/// Regret-2 insertion: the cell that would lose most by not getting its best drone goes first.
void construct(Solution& s, const AssignmentProblem& p) {
  std::vector<int> pending(p.cells());
  std::iota(pending.begin(), pending.end(), 0);
  while (!pending.empty()) {
    int pick = -1, pick_drone = -1, pick_pos = 0;
    double pick_regret = -kInf, pick_best = kInf;
    for (std::size_t idx = 0; idx < pending.size(); ++idx) {
      const int c = pending[idx];
      const int fixed = fixedOf(p, c);
      double best = kInf, second = kInf;
      int best_drone = -1, best_pos = 0;
      for (int k = 0; k < p.drones(); ++k) {
        if (fixed >= 0 && k != fixed) continue;
        const auto [pos, d] = s.bestInsertion(k, c);
        if (d < best) {
          second = best;
          best = d;
          best_drone = k;
          best_pos = pos;
        } else if (d < second) {
          second = d;
        }
      }
      // A fixed cell has no alternative: insert it first (infinite regret).
      const double regret = std::isinf(second) ? kInf : second - best;
      if (regret > pick_regret || (regret == pick_regret && best < pick_best)) {
        pick = static_cast<int>(idx);
        pick_regret = regret;
        pick_best = best;
        pick_drone = best_drone;
        pick_pos = best_pos;
      }
    }
    s.insert(pick_drone, pick_pos, pending[pick]);
    pending.erase(pending.begin() + pick);
  }
}

}  // namespace

double routeCost(const AssignmentProblem& p, int drone, const std::vector<int>& route) {
  if (route.empty()) return 0.0;
  double c = p.drone_to_cell(drone, route.front());
  for (std::size_t i = 0; i + 1 < route.size(); ++i) c += p.cell_to_cell(route[i], route[i + 1]);
  return c;
}

std::vector<double> capacities(const AssignmentProblem& p, const AssignmentParams& params) {
  const double total = std::accumulate(p.demand.begin(), p.demand.end(), 0.0);
  std::vector<double> cap(p.drones());
  for (int k = 0; k < p.drones(); ++k) {
    const double share = p.share.empty() ? 1.0 / p.drones() : p.share[k];
    cap[k] = share * total * (1.0 + params.capacity_slack);
  }
  return cap;
}

Assignment evaluate(const AssignmentProblem& p, const AssignmentParams& params, std::vector<std::vector<int>> routes) {
  const std::vector<double> cap = capacities(p, params);
  Assignment a;
  a.routes = std::move(routes);
  for (int k = 0; k < p.drones(); ++k) {
    a.path_cost += routeCost(p, k, a.routes[k]);
    double load = 0.0;
    for (const int c : a.routes[k]) load += p.demand[c];
    a.overload_m3 += std::max(0.0, load - cap[k]);
  }
  a.objective = a.path_cost + params.overload_penalty_per_m3 * a.overload_m3;
  return a;
}

Assignment solveAssignment(const AssignmentProblem& p, const AssignmentParams& params) {
  checkProblem(p);
  const std::vector<double> cap = capacities(p, params);
  Solution current(p, cap, params.overload_penalty_per_m3);
  construct(current, p);
  current.localSearch();
  Solution best = current;
  std::mt19937_64 rng(params.seed);
  const int m = p.cells();
  auto randomCell = [&](const Solution& s) {
    std::vector<std::pair<int, int>> where;  // (drone, pos) of every routed cell
    for (int k = 0; k < p.drones(); ++k)
      for (int pos = 0; pos < static_cast<int>(s.routes()[k].size()); ++pos) where.push_back({k, pos});
    return where[rng() % where.size()];
  };
  for (int round = 0; round < params.max_perturbations && m >= 2; ++round) {
    Solution trial = current;
    if (round % 2 == 0) {
      // Random relocation of two or three cells (escapes the local optimum's basin).
      const int moves = 2 + static_cast<int>(rng() % 2);
      for (int mv = 0; mv < moves; ++mv) {
        const auto [k, pos] = randomCell(trial);
        const int c = trial.routes()[k][pos];
        const int fixed = fixedOf(p, c);
        const int l = fixed >= 0 ? fixed : static_cast<int>(rng() % p.drones());
        trial.remove(k, pos);
        trial.insert(l, static_cast<int>(rng() % (trial.routes()[l].size() + 1)), c);
      }
    } else {
      // Ruin and recreate: a fifth of the cells leave their routes and are put back, in random
      // order, where they cost least.
      std::vector<int> removed;
      for (int r = 0; r < std::max(2, m / 5); ++r) {
        const auto [k, pos] = randomCell(trial);
        removed.push_back(trial.remove(k, pos));
      }
      for (const int c : removed) {
        const int fixed = fixedOf(p, c);
        int to = -1, at = 0;
        double cheapest = kInf;
        for (int k = 0; k < p.drones(); ++k) {
          if (fixed >= 0 && k != fixed) continue;
          const auto [pos, d] = trial.bestInsertion(k, c);
          if (d < cheapest) {
            cheapest = d;
            to = k;
            at = pos;
          }
        }
        trial.insert(to, at, c);
      }
    }
    trial.localSearch();
    // Record-to-record travel: the walk continues from any solution within a small margin of
    // the best found, so it can cross ridges a strict descent cannot.
    if (trial.objective() < best.objective() * (1.0 + params.acceptance_margin)) current = trial;
    if (trial.objective() < best.objective() - 1e-9) best = trial;
  }
  return evaluate(p, params, best.routes());
}

Assignment solveAssignmentExact(const AssignmentProblem& p, const AssignmentParams& params) {
  checkProblem(p);
  const int n = p.drones(), m = p.cells();
  if (m > 10) throw InputError("exact cell assignment: " + std::to_string(m) + " cells (at most 10)");
  const int full = 1 << m;
  // Held-Karp per drone: best[S * m + j] = cheapest open path from the drone through S ending at j.
  std::vector<std::vector<double>> best(n, std::vector<double>(std::size_t(full) * std::max(m, 1), kInf));
  std::vector<std::vector<int>> parent(n, std::vector<int>(best[0].size(), -1));
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < m; ++j) best[k][std::size_t(1 << j) * m + j] = p.drone_to_cell(k, j);
    for (int S = 1; S < full; ++S) {
      for (int j = 0; j < m; ++j) {
        const double b = best[k][std::size_t(S) * m + j];
        if (!(S & (1 << j)) || std::isinf(b)) continue;
        for (int nx = 0; nx < m; ++nx) {
          if (S & (1 << nx)) continue;
          const std::size_t t = std::size_t(S | (1 << nx)) * m + nx;
          const double c = b + p.cell_to_cell(j, nx);
          if (c < best[k][t]) {
            best[k][t] = c;
            parent[k][t] = j;
          }
        }
      }
    }
  }
  auto pathCost = [&](int k, int S, int* end) {
    if (S == 0) return 0.0;
    double c = kInf;
    for (int j = 0; j < m; ++j) {
      if (best[k][std::size_t(S) * m + j] < c) {
        c = best[k][std::size_t(S) * m + j];
        if (end) *end = j;
      }
    }
    return c;
  };
  const std::vector<double> cap = capacities(p, params);
  std::vector<int> owner(m, 0), best_owner;
  double best_objective = kInf;
  // Every assignment of m cells to n drones (odometer over owner[]).
  while (true) {
    bool allowed = true;
    for (int c = 0; c < m && allowed; ++c) allowed = fixedOf(p, c) < 0 || fixedOf(p, c) == owner[c];
    if (allowed) {
      double obj = 0.0;
      for (int k = 0; k < n; ++k) {
        int S = 0;
        double load = 0.0;
        for (int c = 0; c < m; ++c) {
          if (owner[c] != k) continue;
          S |= 1 << c;
          load += p.demand[c];
        }
        obj += pathCost(k, S, nullptr) + params.overload_penalty_per_m3 * std::max(0.0, load - cap[k]);
      }
      if (obj < best_objective) {
        best_objective = obj;
        best_owner = owner;
      }
    }
    int c = 0;
    while (c < m && ++owner[c] == n) owner[c++] = 0;
    if (c == m) break;
  }
  std::vector<std::vector<int>> routes(n);
  for (int k = 0; k < n && !best_owner.empty(); ++k) {
    int S = 0;
    for (int c = 0; c < m; ++c)
      if (best_owner[c] == k) S |= 1 << c;
    int end = -1;
    if (S == 0) continue;
    pathCost(k, S, &end);
    while (S != 0) {  // walk the parents back from the path's end
      routes[k].push_back(end);
      const int prev = parent[k][std::size_t(S) * m + end];
      S &= ~(1 << end);
      end = prev;
    }
    std::reverse(routes[k].begin(), routes[k].end());
  }
  Assignment a = evaluate(p, params, std::move(routes));
  a.exact = true;
  return a;
}

}  // namespace parallax::fleet
