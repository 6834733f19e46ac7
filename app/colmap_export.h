#pragma once
// The pairs a mission flew, as COLMAP's text model (https://colmap.github.io/format.html), so
// that a researcher can run COLMAP's dense reconstruction (image_undistorter, then
// patch_match_stereo and stereo_fusion) on what the drones saw, posed as the drones believed:
//
//   DIR/images/uavN_SEQUENCE.jpg   every view sent for depth, as the estimator saw it
//   DIR/sparse/cameras.txt         one PINHOLE camera per drone
//   DIR/sparse/images.txt          each view's pose (world to camera) and its 2D points
//   DIR/sparse/points3D.txt        points of the pairs' depth, seen in both views of their pair
//
// The 3D points are not triangulated by COLMAP: they are the estimator's depth at a sparse grid
// of the reference view, projected into the other view with the odometry's poses (their
// reprojection error is therefore 0 by construction). They give COLMAP's stereo its depth range
// and its choice of source views; they are not a measurement of the poses' quality.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "app/log_messages.h"

namespace parallax::app {

struct ColmapExportStats {
  std::size_t images = 0, points = 0, observations = 0;
  std::size_t views_without_image = 0;  // views of requests whose still is not in the log (oracle missions)
};

/// Writes the model under `dir` (created). Throws FileError on a failed write.
ColmapExportStats writeColmapModel(const LoggedPairs& pairs, const std::filesystem::path& dir, int points_per_depth);

/// One row per request: its views, baseline, status and depth (header first).
void writePairsCsv(const LoggedPairs& pairs, const std::filesystem::path& path);

}  // namespace parallax::app
