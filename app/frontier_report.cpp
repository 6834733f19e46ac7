#include "app/frontier_report.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>

#include "core/common/errors.h"
#include "core/common/random.h"

namespace parallax::app {
namespace {

constexpr double kFloorHeight = 0.15;  // m above the box bottom

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json viewpoint(const exploration::Viewpoint& v) {
  return {{"position", vec(v.position)}, {"yaw_rad", v.yaw_rad}, {"visible_cells", v.visible.size()}};
}

const char* samplingName(exploration::SamplingMode m) {
  switch (m) {
    case exploration::SamplingMode::kUniform: return "uniform";
    case exploration::SamplingMode::kLine: return "line";
    case exploration::SamplingMode::kCombined: return "combined";
  }
  return "?";
}

}  // namespace

void writeFrontiersJson(const exploration::ExplorationMap& world, const std::filesystem::path& path) {
  using nlohmann::json;
  json frontiers = json::array();
  for (const auto& [id, f] : world.frontiers().frontiers()) {
    json pairs = json::array();
    for (const auto& p : f.pairs) {
      const auto& s = p.score;
      pairs.push_back({{"first", viewpoint(p.first)},
                       {"second", viewpoint(p.second)},
                       {"single", p.single},
                       {"sampled_by", samplingName(p.sampled_by)},
                       {"score",
                        {{"h", s.h}, {"alpha_rad", s.alpha_rad}, {"d_m", s.d_m}, {"theta1_rad", s.theta1_rad},
                         {"theta2_rad", s.theta2_rad}, {"w1", s.w1}, {"w2", s.w2}, {"w3", s.w3}, {"w4", s.w4},
                         {"overlap", s.overlap}}}});
    }
    frontiers.push_back({{"id", id},
                         {"dormant", f.dormant},
                         {"cells", f.cells.size()},
                         {"downsampled_cells", f.downsampled.size()},
                         {"mean", vec(f.mean)},
                         {"normal", vec(f.normal)},
                         {"principal_axis", vec(f.axes.col(0))},
                         {"box_min", vec(f.box_min_W)},
                         {"box_max", vec(f.box_max_W)},
                         {"pairs", pairs}});
  }
  const auto& m = world.map();
  json doc = {{"format", "parallax.frontiers"},
              {"version", 1},
              {"resolution_m", m.grid().resolution()},
              {"box_min", vec(m.grid().origin())},
              {"box_max", vec(m.grid().maxCorner())},
              {"known_volume_m3", m.knownVolume()},
              {"active", world.frontiers().active().size()},
              {"dormant", world.frontiers().dormant().size()},
              {"frontiers", frontiers}};
  std::ofstream out(path);
  if (!out) throw FileError(path.string() + ": cannot write file");
  out << doc.dump(1) << '\n';
  if (!out) throw FileError(path.string() + ": write failed");
}

void writeOverviewPng(const exploration::ExplorationMap& world, const std::filesystem::path& path, double ppm) {
  const auto& m = world.map();
  const auto& g = m.grid();
  const int W = static_cast<int>(std::ceil((g.maxCorner().x() - g.origin().x()) * ppm));
  const int H = static_cast<int>(std::ceil((g.maxCorner().y() - g.origin().y()) * ppm));
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(40, 40, 40));
  auto px = [&](const Vec3& p) {
    return cv::Point(static_cast<int>((p.x() - g.origin().x()) * ppm), static_cast<int>(H - (p.y() - g.origin().y()) * ppm));
  };
  const int cell_px = std::max(1, static_cast<int>(std::round(g.resolution() * ppm)));
  const double z0 = g.origin().z(), z1 = g.maxCorner().z();
  for (int y = 0; y < g.dims().y(); ++y) {
    for (int x = 0; x < g.dims().x(); ++x) {
      int top = -1;
      bool any_free = false;
      for (int z = 0; z < g.dims().z(); ++z) {
        const auto s = m.state(map::VoxelIndex(x, y, z));
        // The floor layer reads as known ground, not as an obstacle.
        const bool floor = g.center(map::VoxelIndex(x, y, z)).z() < z0 + kFloorHeight;
        if (s == map::VoxelState::kOccupied && !floor) top = z;
        any_free |= s == map::VoxelState::kFree || (floor && s == map::VoxelState::kOccupied);
      }
      cv::Scalar colour(40, 40, 40);
      if (top >= 0) {
        const double t = std::clamp((g.center(map::VoxelIndex(x, y, top)).z() - z0) / (z1 - z0), 0.0, 1.0);
        colour = cv::Scalar(255 * (1 - t), 80 + 120 * (1 - std::abs(2 * t - 1)), 255 * t);  // BGR: blue low, red high
      } else if (any_free) {
        colour = cv::Scalar(150, 150, 150);
      }
      const cv::Point corner = px(g.center(map::VoxelIndex(x, y, 0)) - Vec3(g.resolution() / 2, -g.resolution() / 2, 0));
      cv::rectangle(img, cv::Rect(corner.x, corner.y, cell_px, cell_px), colour, cv::FILLED);
    }
  }
  for (const auto& [id, f] : world.frontiers().frontiers()) {
    const std::uint64_t h = mix64(static_cast<std::uint64_t>(id) + 1);
    cv::Scalar c(80 + (h & 0x7f), 80 + ((h >> 8) & 0x7f), 80 + ((h >> 16) & 0x7f));
    if (f.dormant) c = cv::Scalar(90, 60, 90);
    for (const std::int64_t a : f.cells) {
      cv::circle(img, px(g.center(g.fromAddress(a))), 1, c, cv::FILLED);
    }
  }
  const double arrow = 0.5 * ppm;
  for (const exploration::Frontier* f : world.frontiers().active()) {
    const auto& p = f->pairs.front();
    const double s = std::clamp(p.score.h / 0.15, 0.0, 1.0);
    const cv::Scalar score_colour(0, 255 * s, 255 * (1 - s));
    cv::line(img, px(p.first.position), px(p.second.position), score_colour, 2, cv::LINE_AA);
    for (const auto* v : {&p.first, &p.second}) {
      const cv::Point a = px(v->position);
      cv::circle(img, a, 5, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
      const cv::Point b(a.x + static_cast<int>(arrow * std::cos(v->yaw_rad)), a.y - static_cast<int>(arrow * std::sin(v->yaw_rad)));
      cv::arrowedLine(img, a, b, cv::Scalar(255, 255, 255), 1, cv::LINE_AA, 0, 0.3);
    }
    cv::line(img, px(p.midpoint()), px(f->mean), cv::Scalar(200, 200, 255), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path.string(), img)) throw FileError(path.string() + ": cannot write image");
}

}  // namespace parallax::app
