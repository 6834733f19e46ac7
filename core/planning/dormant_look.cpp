#include "core/planning/dormant_look.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace parallax::planning {

std::optional<DormantLook> chooseDormantLook(const exploration::ExplorationMap& map, const trajectory::SurfaceMargin* margin,
                                             double min_clearance_m, int min_open_cells, const std::vector<Vec3>& looked_at,
                                             double looked_radius_m, const ExplorationPlanner& place_planner) {
  const exploration::Frontier* best = nullptr;
  std::vector<Vec3> best_open;
  for (const exploration::Frontier* f : map.frontiers().dormant()) {
    bool seen = false;
    for (const Vec3& p : looked_at) seen = seen || (p - f->mean).norm() < looked_radius_m;
    if (seen) continue;
    std::vector<Vec3> open = openCells(*f, map, margin, min_clearance_m);
    if (static_cast<int>(open.size()) > min_open_cells && (!best || open.size() > best_open.size())) {
      best = f;
      best_open = std::move(open);
    }
  }
  if (!best) return std::nullopt;
  DormantLook look;
  look.frontier_id = best->id;
  look.mean = best->mean;
  look.open_cells = best_open.size();
  // Looked at from up to two metres back into the known free space, facing the unknown.
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : best_open) centre += p / double(best_open.size());
  const Vec3 normal(best->normal.x(), best->normal.y(), 0.0);
  if (normal.norm() > 1e-6) look.yaw = std::atan2(normal.y(), normal.x());
  const Vec3 n = normal.norm() > 1e-6 ? Vec3(normal.normalized()) : Vec3::Zero();
  std::vector<std::pair<double, Vec3>> places;
  for (double dx = -2.0; dx <= 2.0 + 1e-9; dx += 0.2)
    for (double dy = -2.0; dy <= 2.0 + 1e-9; dy += 0.2)
      for (const double dz : {0.0, -0.3, 0.3}) {
        const Vec3 p = centre + Vec3(dx, dy, dz);
        const double r = (p - centre).norm();
        if (r < 0.5 || r > 2.0 || (p - centre).dot(n) > -0.3 * r || !place_planner.traversable(p)) continue;
        places.emplace_back(r, p);
      }
  std::sort(places.begin(), places.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [r, p] : places) {
    if (look.goals.size() == 3) break;
    look.goals.push_back(p);
  }
  if (look.goals.empty()) look.goals.push_back(centre - n);
  return look;
}

}  // namespace parallax::planning
