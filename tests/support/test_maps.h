#pragma once
// A known-free room of 10 x 6 x 3 m for planner tests, optionally with a full-height wall at
// x = 5 from y = 0 to 4.5 (a gap at y > 4.5), built from point clouds: free rays along +x
// through every voxel row, then two hits on every wall voxel (known-free voxels need two hits
// to pass p_occupied).

#include <memory>
#include <vector>

#include "core/map/esdf.h"
#include "core/map/occupancy_map.h"

namespace parallax::test {

struct KnownRoom {
  map::OccupancyMap map{Vec3(0, 0, 0), Vec3(10, 6, 3), map::OccupancyMapParams{.max_ray_length_m = 20.0}};
  std::unique_ptr<map::Esdf> esdf;
  explicit KnownRoom(bool wall) {
    for (double y = 0.05; y < 6; y += 0.1)
      for (double z = 0.05; z < 3; z += 0.1) map.insertPointCloud(std::vector<Vec3>{Vec3(30, y, z)}, Vec3(0.01, y, z));
    if (wall) {
      std::vector<Vec3> hits;
      for (double y = 0.05; y < 4.5; y += 0.1)
        for (double z = 0.05; z < 3; z += 0.1) hits.push_back(Vec3(5.05, y, z));
      for (int k = 0; k < 2; ++k) map.insertPointCloud(hits, Vec3(4.0, 3.0, 1.5));
    }
    esdf = std::make_unique<map::Esdf>(map, map::EsdfParams{});
  }
};

}  // namespace parallax::test
