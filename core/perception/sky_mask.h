#pragma once
// Which pixels of a frame see the sky. Outdoors the sky fills the top of a level camera's
// image; it has no texture, so the pair estimator finds no correspondence there and, without
// this mask, those rays would carve no free space: the map above the drone would stay unknown
// and the planner would find no viewpoint (docs/perception.md, "Sky").
//
// The classical cues of sky detection, all required:
//   - the pixel's ray points above the horizon by a margin (the gimbal is stabilised and the
//     attitude is read, so the horizon is known);
//   - the image is smooth there (a blurred grey-level gradient under a threshold);
//   - bright and, in daylight, blue-dominant;
//   - connected to the top edge of the image, in a region of some size.
// A smooth bluish wall above the horizon that reaches the top of the image would pass: the
// colour thresholds are parameters for the field (an overcast sky needs `min_blue_excess` 0).
//
// Thread contract: a pure function.

#include <cstdint>

#include "core/common/image.h"
#include "core/common/params.h"
#include "core/common/pose.h"
#include "core/geometry/camera_model.h"

namespace parallax::perception {

struct SkyMaskParams {
  bool enabled = true;
  double min_elevation_deg = 3.0;  // above the horizon (attitude and gimbal errors stay below)
  double max_gradient = 3.0;       // grey levels per pixel after a 5 x 5 blur
  double min_brightness = 0.45;    // mean of R, G, B in [0, 1]
  double min_blue_excess = 0.05;   // (B - R) in [0, 1]
  int min_region_px = 400;         // smaller components touching the top are not sky

  void visit(ParamVisitor& v);
  void validate() const;
};

/// 255 where the pixel sees the sky, 0 elsewhere; `R_W_C` is the camera's orientation.
GrayImage skyMask(const RgbImage& rgb, const geometry::CameraIntrinsics& k, const Mat3& R_W_C, const SkyMaskParams& params);

}  // namespace parallax::perception
