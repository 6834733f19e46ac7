#include "core/trajectory/yaw_lattice.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include "core/common/check.h"
#include "core/common/pose.h"

namespace parallax::trajectory {

YawLattice::YawLattice(const YawLatticeParams& params)
    : params_(params), bin_(2.0 * std::numbers::pi / params.yaw_bins), yaw_of_(params.yaw_bins),
      in_view_(std::size_t(kDirections) * params.yaw_bins, 0) {
  PARALLAX_CHECK(params.yaw_bins >= 4 && params.max_yaw_bins_per_step >= 1 && params.resolution_m > 0.0);
  for (int b = 0; b < params_.yaw_bins; ++b) yaw_of_[b] = wrapAngle(b * bin_);
  for (int direction = 0; direction < kDirections; ++direction) {
    const auto [dx, dy, dz] = directionStep(direction);
    const double heading = std::atan2(double(dy), double(dx));
    horizontal_of_[direction] = std::hypot(double(dx), double(dy));
    for (int b = 0; b < params_.yaw_bins; ++b) {
      in_view_[direction * params_.yaw_bins + b] = std::abs(angleDiff(heading, yaw_of_[b])) <= params_.usable_half_fov_rad;
    }
  }
}

int YawLattice::binOf(double yaw) const { return wrapBin(static_cast<int>(std::lround(wrapAngle(yaw) / bin_))); }

struct FreeSpaceCostToGo::Table {
  std::once_flag solved;
  std::vector<float> cost;  // [((y + half) * side + (x + half)) * yaw_bins + yaw]
};

namespace {
// The horizontal lattice steps, as direction indices.
std::vector<int> horizontalDirections() {
  std::vector<int> out;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx != 0 || dy != 0) out.push_back(YawLattice::directionIndex(dx, dy, 0));
  return out;
}
}  // namespace

FreeSpaceCostToGo::FreeSpaceCostToGo(YawLattice lattice, int radius_cells, int margin_cells)
    : lattice_(std::move(lattice)), radius_(radius_cells), half_(radius_cells + margin_cells), quarter_(0) {
  PARALLAX_CHECK(radius_cells >= 0 && margin_cells >= 0);
  const int bins = lattice_.params().yaw_bins;
  // A quarter turn maps the lattice onto itself when the yaw bins divide into quarters and the
  // FoV test agrees on rotated steps; then one goal yaw in four quarters is solved, the others
  // are looked up rotated.
  if (bins % 4 == 0) {
    const int q = bins / 4;
    bool symmetric = true;
    for (int d : horizontalDirections()) {
      const auto [dx, dy, dz] = YawLattice::directionStep(d);
      const int rotated = YawLattice::directionIndex(-dy, dx, 0);
      for (int b = 0; b < bins; ++b) symmetric = symmetric && lattice_.inView(d, b) == lattice_.inView(rotated, (b + q) % bins);
    }
    if (symmetric) quarter_ = q;
  }
  any_class_ = quarter_ > 0 ? quarter_ : bins;
  for (int i = 0; i <= any_class_; ++i) tables_.push_back(std::make_unique<Table>());
}

FreeSpaceCostToGo::~FreeSpaceCostToGo() = default;

const FreeSpaceCostToGo::Table& FreeSpaceCostToGo::table(int goal_class) const {
  Table& t = *tables_[goal_class];
  std::call_once(t.solved, [&] {
    if (goal_class == any_class_) {
      std::vector<int> all(lattice_.params().yaw_bins);
      for (int b = 0; b < int(all.size()); ++b) all[b] = b;
      t.cost = solve(all);
    } else {
      const int goal[] = {goal_class};
      t.cost = solve(goal);
    }
  });
  return t;
}

std::vector<float> FreeSpaceCostToGo::solve(std::span<const int> goal_bins) const {
  const YawLatticeParams& p = lattice_.params();
  const int side = 2 * half_ + 1, bins = p.yaw_bins, m = p.max_yaw_bins_per_step;
  auto index = [&](int x, int y, int yaw) { return (std::size_t(y + half_) * side + std::size_t(x + half_)) * bins + yaw; };
  std::vector<float> cost(std::size_t(side) * side * bins, std::numeric_limits<float>::infinity());
  using Item = std::pair<float, std::size_t>;  // float like the table, so that a popped cost matches its entry
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (int g : goal_bins) {
    cost[index(0, 0, g)] = 0.0f;
    open.push({0.0f, index(0, 0, g)});
  }
  const std::vector<int> directions = horizontalDirections();
  // Backward: a state is reached from its predecessors, the states one forward step before it.
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost[i]) continue;
    const int yaw_after = int(i % bins);
    const int x = int(i / bins % side) - half_, y = int(i / bins / side) - half_;
    for (int d : directions) {
      if (!lattice_.inView(d, yaw_after)) continue;
      const auto [dx, dy, dz] = YawLattice::directionStep(d);
      const int px = x - dx, py = y - dy;
      if (std::abs(px) > half_ || std::abs(py) > half_) continue;
      for (int dyaw = -m; dyaw <= m; ++dyaw) {
        const int yaw_before = lattice_.wrapBin(yaw_after - dyaw);
        if (!lattice_.inView(d, yaw_before)) continue;
        // The search's step cost: its length plus the turn at yaw_weight metres per radian.
        const float nc = float(c + lattice_.horizontalCells(d) * p.resolution_m +
                               p.yaw_weight_m_per_rad * std::abs(dyaw) * lattice_.binWidth());
        const std::size_t j = index(px, py, yaw_before);
        if (nc >= cost[j]) continue;
        cost[j] = nc;
        open.push({nc, j});
      }
    }
  }
  return cost;
}

float FreeSpaceCostToGo::solvedCost(int goal_bin, int dx, int dy, int yaw) const {
  int goal_class = goal_bin < 0 ? any_class_ : goal_bin;
  if (goal_bin >= 0 && quarter_ > 0) {
    // Turn the query back by the goal's quarter turns onto the solved goal yaw.
    const int turns = goal_bin / quarter_;
    for (int k = 0; k < turns; ++k) {
      const int t = dx;
      dx = dy;
      dy = -t;
    }
    yaw = lattice_.wrapBin(yaw - turns * quarter_);
    goal_class = goal_bin % quarter_;
  }
  const int side = 2 * half_ + 1;
  return table(goal_class).cost[(std::size_t(dy + half_) * side + std::size_t(dx + half_)) * lattice_.params().yaw_bins + yaw];
}

double FreeSpaceCostToGo::lowerBound(int dx, int dy, int yaw, std::span<const int> goal_bins) const {
  if (std::abs(dx) > radius_ || std::abs(dy) > radius_) return 0.0;
  float best = goal_bins.empty() ? solvedCost(-1, dx, dy, yaw) : std::numeric_limits<float>::infinity();
  for (int g : goal_bins) best = std::min(best, solvedCost(g, dx, dy, yaw));
  // Unreached in the box bounds nothing; float rounding must not lift the bound above the
  // search's exact cost.
  return std::isfinite(best) ? double(best) * (1.0 - 1e-6) : 0.0;
}

GoalCostToGo FreeSpaceCostToGo::towards(std::span<const int> goal_bins) const {
  GoalCostToGo out;
  out.source_ = this;
  out.goal_bins_.assign(goal_bins.begin(), goal_bins.end());
  out.radius_ = radius_;
  out.bins_ = lattice_.params().yaw_bins;
  out.cost_ = PagedArray<float>(std::size_t(2 * radius_ + 1) * (2 * radius_ + 1) * out.bins_, -1.0f);
  return out;
}

void FreeSpaceCostToGo::solveAll() const {
  for (int c = 0; c <= any_class_; ++c) table(c);
}

float GoalCostToGo::fill(int dx, int dy, int yaw) const { return float(source_->lowerBound(dx, dy, yaw, goal_bins_)); }

}  // namespace parallax::trajectory
