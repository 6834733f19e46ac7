#pragma once
// The OctoMap tree beside the occupancy map's dense arrays: it holds the same log-odds where
// a voxel was ever written, and is what gets saved (.bt, maximum-likelihood occupied/free) for
// OctoMap's own tools (octovis) and other readers. OctoMap stays private to the map module.
//
// Thread contract: thread-compatible; the occupancy map owns it.

#include <filesystem>
#include <memory>

#include "core/common/pose.h"

namespace parallax::map {

struct OccupancyMapParams;

class OctreeMirror {
 public:
  explicit OctreeMirror(const OccupancyMapParams& params);
  ~OctreeMirror();
  OctreeMirror(OctreeMirror&&) noexcept;
  OctreeMirror& operator=(OctreeMirror&&) noexcept;

  /// The log-odds of the voxel centred at `centre`.
  void set(const Vec3& centre, float log_odds);
  /// Log-odds stored at `centre` (NaN when absent): tests check the dense mirror against it.
  double logOdds(const Vec3& centre) const;
  /// Writes the tree as .bt. Throws FileError.
  void saveBinary(const std::filesystem::path& path) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace parallax::map
