#pragma once
// The motion model of the yaw-aware A* (paper, "Trajectory Planning") as data, and its exact
// cost-to-go in free space.
//
// A lattice step moves one cell in x and y (and optionally z) and turns by at most
// `max_yaw_bins_per_step` yaw bins; it is allowed when its horizontal direction lies inside the
// usable field of view at both ends (no rotation on the spot, motion in view). Turning
// therefore costs distance: a drone facing away from its goal, or one that must arrive facing
// sideways to the way it came (the hop between the two views of a uniform pair), has to fly a
// loop. The obstacle-aware distance the search already uses knows nothing of this, so the
// search floods every yaw near the goal before it flies the loop.
//
// `FreeSpaceCostToGo` is the second half of hybrid A*'s heuristic ("non-holonomic without
// obstacles", Dolgov et al. 2010): the exact cost of the lattice's horizontal projection to the
// goal with no obstacles, computed once by a backward Dijkstra in a box around the goal. It is
// a lower bound of the search's cost: every yaw-aware step has a horizontal part that is itself
// a lattice step with the same turn, and costs at least as much. The max of this and the
// obstacle-aware distance is the search's heuristic.
//
// Thread contract: thread-safe. Tables are computed on first use, once per goal yaw class.

#include <array>
#include <cstdlib>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "core/trajectory/paged_array.h"

namespace parallax::trajectory {

struct YawLatticeParams {
  double resolution_m = 0.2;
  int yaw_bins = 32;
  int max_yaw_bins_per_step = 3;
  double usable_half_fov_rad = 0.521;  // half FoV minus margin
  double yaw_weight_m_per_rad = 0.3;
  bool operator==(const YawLatticeParams&) const = default;
};

/// Per lattice direction and yaw bin, what the search's inner loop asks.
class YawLattice {
 public:
  // The 26 lattice steps (and the null step) as one index, (dx + 1) + 3 (dy + 1) + 9 (dz + 1).
  static constexpr int kDirections = 27;
  static constexpr int directionIndex(int dx, int dy, int dz) { return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1); }
  static constexpr std::array<int, 3> directionStep(int direction) {
    return {direction % 3 - 1, direction / 3 % 3 - 1, direction / 9 - 1};
  }

  explicit YawLattice(const YawLatticeParams& params);
  const YawLatticeParams& params() const { return params_; }
  double binWidth() const { return bin_; }
  double yawOf(int bin) const { return yaw_of_[bin]; }
  int binOf(double yaw) const;
  /// A step along `direction` is inside the usable FoV of yaw bin `bin`.
  bool inView(int direction, int bin) const { return in_view_[direction * params_.yaw_bins + bin] != 0; }
  double horizontalCells(int direction) const { return horizontal_of_[direction]; }
  int wrapBin(int bin) const { return ((bin % params_.yaw_bins) + params_.yaw_bins) % params_.yaw_bins; }

 private:
  YawLatticeParams params_;
  double bin_;
  std::vector<double> yaw_of_;
  std::vector<std::uint8_t> in_view_;
  std::array<double, kDirections> horizontal_of_{};
};

class FreeSpaceCostToGo;

/// The cost-to-go of one search's goal (its accepted arrival yaws), as a flat table over the
/// exact radius, filled as the search asks: a search visits a small part of a wide radius, and
/// filling it all cost more than the search itself. One load per evaluation after the first.
/// Thread contract: thread-compatible (one search's).
class GoalCostToGo {
 public:
  GoalCostToGo() = default;
  double at(int dx, int dy, int yaw) const {
    if (std::abs(dx) > radius_ || std::abs(dy) > radius_) return 0.0;
    float& c = cost_.at((std::size_t(dy + radius_) * (2 * radius_ + 1) + std::size_t(dx + radius_)) * bins_ + yaw);
    if (c < 0.0f) c = fill(dx, dy, yaw);
    return c;
  }

 private:
  friend class FreeSpaceCostToGo;
  float fill(int dx, int dy, int yaw) const;
  const FreeSpaceCostToGo* source_ = nullptr;
  std::vector<int> goal_bins_;
  int radius_ = -1, bins_ = 0;
  // < 0: not asked yet. Paged: a search asks for a few per cent of the 476 KB (r = 6 m).
  mutable PagedArray<float> cost_;
};

class FreeSpaceCostToGo {
 public:
  /// Exact values within `radius_cells` of the goal (horizontally); the Dijkstra runs in a box
  /// `margin_cells` wider so that the loops near the edge are not cut off.
  FreeSpaceCostToGo(YawLattice lattice, int radius_cells, int margin_cells);
  ~FreeSpaceCostToGo();
  FreeSpaceCostToGo(const FreeSpaceCostToGo&) = delete;
  FreeSpaceCostToGo& operator=(const FreeSpaceCostToGo&) = delete;

  /// Lower bound of the cost (m) from yaw bin `yaw` at (dx, dy) cells from the goal to the goal,
  /// arriving in one of `goal_bins` (empty: any yaw). 0 beyond the table's radius.
  double lowerBound(int dx, int dy, int yaw, std::span<const int> goal_bins) const;
  /// `lowerBound` within the radius, for one goal (filled on demand; keeps a pointer to this).
  GoalCostToGo towards(std::span<const int> goal_bins) const;
  /// Solves every goal yaw class now instead of on first use (a few tens of ms each).
  void solveAll() const;
  int radiusCells() const { return radius_; }
  /// The table a search with this lattice, radius and margin would build (so it can be shared).
  bool solves(const YawLatticeParams& lattice, int radius_cells, int margin_cells) const {
    return lattice_.params() == lattice && radius_ == radius_cells && half_ == radius_cells + margin_cells;
  }

 private:
  struct Table;
  const Table& table(int goal_class) const;  // goal_class: a canonical goal bin, or `any_class_`
  std::vector<float> solve(std::span<const int> goal_bins) const;
  // The solved cost (infinite where unreached) towards one goal yaw bin, -1: any yaw.
  float solvedCost(int goal_bin, int dx, int dy, int yaw) const;

  YawLattice lattice_;
  int radius_, half_;  // half_: radius plus margin, the box's half side
  int quarter_;        // yaw bins per 90 degrees when the lattice is symmetric under it, else 0
  int any_class_;
  std::vector<std::unique_ptr<Table>> tables_;
};

}  // namespace parallax::trajectory
