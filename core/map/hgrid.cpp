#include "core/map/hgrid.h"

#include <cmath>

namespace parallax::map {

void HGridParams::visit(ParamVisitor& v) {
  v.value("cell_size_m", cell_size_m, ParamRange::between(0.5, 100.0));
  v.value("split_free_volume_m3", split_free_volume_m3, ParamRange::positive());
  v.value("min_unknown_volume_m3", min_unknown_volume_m3, ParamRange::nonNegative());
}

void HGridParams::validate() const {}

HGrid::HGrid(const OccupancyMap& map, const HGridParams& params) : map_(map), params_(params) {
  validateParams(params_);
  const VoxelGrid& g = map.grid();
  const Vec3 size = g.maxCorner() - g.origin();
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / params_.cell_size_m - 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / params_.cell_size_m - 1e-9)));
  // Voxel boundaries of the cells: the box split as evenly as the voxels allow.
  auto split = [](int voxels, int parts, int i) { return (voxels * i) / parts; };
  cells_.resize(static_cast<std::size_t>(nx_ * ny_ * 5));
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      HGridCell& c = cells_[j * nx_ + i];
      c.id = j * nx_ + i;
      c.level = 1;
      c.active = true;
      c.voxels.min = VoxelIndex(split(g.dims().x(), nx_, i), split(g.dims().y(), ny_, j), 0);
      c.voxels.max = VoxelIndex(split(g.dims().x(), nx_, i + 1) - 1, split(g.dims().y(), ny_, j + 1) - 1, g.dims().z() - 1);
      for (int q = 0; q < 4; ++q) {
        const int id = nx_ * ny_ + c.id * 4 + q;
        HGridCell& child = cells_[id];
        child.id = id;
        child.level = 2;
        child.parent = c.id;
        const int mx = (c.voxels.min.x() + c.voxels.max.x() + 1) / 2;
        const int my = (c.voxels.min.y() + c.voxels.max.y() + 1) / 2;
        child.voxels.min = VoxelIndex(q & 1 ? mx : c.voxels.min.x(), q & 2 ? my : c.voxels.min.y(), 0);
        child.voxels.max = VoxelIndex(q & 1 ? c.voxels.max.x() : mx - 1, q & 2 ? c.voxels.max.y() : my - 1, c.voxels.max.z());
        c.children[q] = id;
      }
    }
  }
  for (HGridCell& c : cells_) {
    c.min_W = g.origin() + c.voxels.min.cast<double>() * g.resolution();
    c.max_W = g.origin() + (c.voxels.max + VoxelIndex::Ones()).cast<double>() * g.resolution();
  }
  // Initial counts from the map as it is.
  for (std::int64_t a = 0; a < g.size(); ++a) countVoxel(g.fromAddress(a), map.stateAtAddress(a), +1);
}

int HGrid::level1At(const VoxelIndex& v) const {
  // Inverse of split(): find the column/row by scanning (nx, ny are small).
  int i = 0, j = 0;
  while (i + 1 < nx_ && v.x() > cells_[i].voxels.max.x()) ++i;
  while (j + 1 < ny_ && v.y() > cells_[j * nx_].voxels.max.y()) ++j;
  return j * nx_ + i;
}

int HGrid::level2At(const VoxelIndex& v) const {
  const HGridCell& p = cells_[level1At(v)];
  for (int id : p.children) {
    if (cells_[id].voxels.contains(v)) return id;
  }
  return p.children[0];
}

void HGrid::countVoxel(const VoxelIndex& v, VoxelState s, int sign) {
  const Vec3 c = map_.grid().center(v);
  for (int id : {level1At(v), level2At(v)}) {
    HGridCell& cell = cells_[id];
    switch (s) {
      case VoxelState::kUnknown:
        cell.unknown += sign;
        cell.unknown_sum += double(sign) * c;
        break;
      case VoxelState::kFree: cell.free += sign; break;
      case VoxelState::kOccupied: cell.occupied += sign; break;
    }
  }
}

void HGrid::update(const MapChanges& changes) {
  for (const auto& ch : changes.changed) {
    const VoxelIndex v = map_.grid().fromAddress(ch.address);
    countVoxel(v, ch.before, -1);
    countVoxel(v, ch.after, +1);
  }
  const double r3 = std::pow(map_.grid().resolution(), 3);
  for (int i = 0; i < nx_ * ny_; ++i) {
    HGridCell& c = cells_[i];
    if (c.active && double(c.free) * r3 > params_.split_free_volume_m3) {
      c.active = false;
      for (int id : c.children) cells_[id].active = true;
    }
  }
}

std::vector<int> HGrid::activeCells() const {
  std::vector<int> out;
  for (const HGridCell& c : cells_) {
    if (c.active) out.push_back(c.id);
  }
  return out;
}

bool HGrid::relevant(int id) const {
  const HGridCell& c = cell(id);
  return c.active && (c.unknownVolume(map_.grid().resolution()) >= params_.min_unknown_volume_m3 ||
                      !c.frontier_ids.empty());
}

std::vector<int> HGrid::relevantCells() const {
  std::vector<int> out;
  for (const HGridCell& c : cells_) {
    if (relevant(c.id)) out.push_back(c.id);
  }
  return out;
}

int HGrid::activeCellAt(const Vec3& p) const {
  const VoxelIndex v = map_.grid().indexOf(p);
  if (!map_.grid().contains(v)) return -1;
  const int l1 = level1At(v);
  return cells_[l1].active ? l1 : level2At(v);
}

void HGrid::assignFrontiers(const std::vector<std::pair<int, Vec3>>& frontiers) {
  for (HGridCell& c : cells_) c.frontier_ids.clear();
  for (const auto& [id, mean] : frontiers) {
    const int cell = activeCellAt(mean);
    if (cell >= 0) cells_[cell].frontier_ids.push_back(id);
  }
}

}  // namespace parallax::map
