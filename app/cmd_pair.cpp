// parallax pair: the depth of one viewpoint pair against the rendered truth — for the question
// "why did this pair give a bad depth map?" without flying a mission.

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/app_config.h"
#include "app/app_context.h"
#include "core/record/image_io.h"
#include "core/common/errors.h"
#include "drivers/sim/renderer.h"

namespace parallax::app {
namespace {

// How far an estimate may be from the truth and still count as right, relative to the truth:
// the triangulation's own error at a 0.45 m baseline and 4 m is about 2 %.
constexpr double kRightRelative = 0.05;
// An estimate this much nearer than the truth puts an occupied voxel into free space (two voxels).
constexpr double kNearerM = 0.2;
// A truth discontinuity within this many pixels makes a pixel an edge pixel.
constexpr int kEdgeRadiusPx = 6;

struct PairErrors {
  std::size_t truth = 0;          // pixels with a surface in range
  std::size_t estimated = 0;      // of those, with a finite estimate
  std::size_t right = 0;          // within kRightRelative
  std::size_t nearer = 0;         // nearer than the truth by kNearerM or more: a false obstacle
  std::size_t nearer_at_edges = 0;
  std::size_t farther = 0;        // farther by kNearerM or more
  std::size_t free_rays_on_surfaces = 0;  // +inf where the truth has a surface within range
  std::size_t free_rays_right = 0;        // +inf where nothing is within range
  std::size_t nearer_beyond_range = 0;    // finite where nothing is within range, short of the truth
  std::vector<double> relative;   // |estimate - truth| / truth

  nlohmann::json json() const {
    std::vector<double> r = relative;
    std::sort(r.begin(), r.end());
    auto quantile = [&r](double q) { return r.empty() ? 0.0 : r[static_cast<std::size_t>(q * double(r.size() - 1))]; };
    return {{"truth_px", truth},
            {"estimated_px", estimated},
            {"coverage", truth ? double(estimated) / double(truth) : 0.0},
            {"right_share", estimated ? double(right) / double(estimated) : 0.0},
            {"nearer_share", estimated ? double(nearer) / double(estimated) : 0.0},
            {"nearer_at_edges_share", nearer ? double(nearer_at_edges) / double(nearer) : 0.0},
            {"farther_share", estimated ? double(farther) / double(estimated) : 0.0},
            {"free_rays_on_surfaces_px", free_rays_on_surfaces},
            {"free_rays_right_px", free_rays_right},
            {"nearer_beyond_range_px", nearer_beyond_range},
            {"relative_error_median", quantile(0.5)},
            {"relative_error_p90", quantile(0.9)}};
  }
};

// Pixels within kEdgeRadiusPx of a depth discontinuity of the truth (> 10 % between neighbours).
Image<std::uint8_t> truthEdges(const DepthImage& truth, double max_depth_m) {
  const int w = truth.width(), h = truth.height();
  auto depth = [&](int x, int y) {
    const float d = truth.at(x, y);
    return d > 0.0f && d <= max_depth_m ? double(d) : max_depth_m * 4.0;  // beyond range: far
  };
  Image<std::uint8_t> edge(w, h, 1, 0);
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const double d = depth(x, y);
      if (std::abs(depth(x + 1, y) - d) <= 0.1 * d && std::abs(depth(x, y + 1) - d) <= 0.1 * d) continue;
      for (int dy = -kEdgeRadiusPx; dy <= kEdgeRadiusPx; ++dy)
        for (int dx = -kEdgeRadiusPx; dx <= kEdgeRadiusPx; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u >= 0 && v >= 0 && u < w && v < h) edge.at(u, v) = 1;
        }
    }
  return edge;
}

// BGR: green right, red nearer (a false obstacle), blue farther, yellow otherwise wrong,
// magenta a free ray on a surface, dark green a free ray where nothing is within range, black
// no estimate.
PairErrors compare(const DepthImage& truth, const DepthImage& estimate, double max_depth_m, cv::Mat& colour) {
  const Image<std::uint8_t> edges = truthEdges(truth, max_depth_m);
  PairErrors e;
  colour = cv::Mat(truth.height(), truth.width(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const double t = truth.at(x, y), d = estimate.at(x, y);
      cv::Vec3b& c = colour.at<cv::Vec3b>(y, x);
      if (!(t > 0.0) || t > max_depth_m) {
        // Nothing within range: a free ray is right, a finite estimate short of the truth is a false obstacle.
        if (std::isinf(d)) {
          ++e.free_rays_right;
          c = {0, 110, 0};
        } else if (d > 0.0 && (!(t > 0.0) || d <= t - kNearerM)) {
          ++e.nearer_beyond_range;
          c = {0, 0, 255};
        }
        continue;
      }
      ++e.truth;
      if (std::isinf(d)) {
        ++e.free_rays_on_surfaces;
        c = {255, 0, 255};
        continue;
      }
      if (!(d > 0.0)) continue;
      ++e.estimated;
      const double relative = std::abs(d - t) / t;
      e.relative.push_back(relative);
      if (relative <= kRightRelative) {
        ++e.right;
        c = {0, 200, 0};
      } else if (d <= t - kNearerM) {
        ++e.nearer;
        e.nearer_at_edges += edges.at(x, y) != 0;
        c = {0, 0, 255};
      } else if (d >= t + kNearerM) {
        ++e.farther;
        c = {255, 0, 0};
      } else {
        c = {0, 220, 220};
      }
    }
  return e;
}

Vec3 parseVector(const std::string& text, const std::string& option) {
  Vec3 v;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v.x(), &v.y(), &v.z(), &extra) != 3 || !v.allFinite()) {
    throw InputError(option + " wants DX,DY,DZ in metres (finite numbers), not '" + text + "'");
  }
  return v;
}

}  // namespace

void addPairCommand(CLI::App& app) {
  struct Options {
    std::string scene = "industrial";
    std::string reference;
    std::string other;
    std::string other_offset = "0,0,0";
    std::string out;
    ConfigOptions config;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("pair", "Estimate the depth of one viewpoint pair and score it against the rendered truth");
  cmd->add_option("--scene", opts->scene, "Built-in scene name or scene YAML path")->capture_default_str();
  cmd->add_option("--reference", opts->reference, "The view the depth is for: body pose X,Y,Z,YAW (metres, radians)")->required();
  cmd->add_option("--other", opts->other, "The pair's other view: body pose X,Y,Z,YAW")->required();
  cmd->add_option("--other-offset", opts->other_offset,
                  "Error DX,DY,DZ (metres) in the other view's position as the estimator is told it (odometry error)")
      ->capture_default_str();
  cmd->add_option("--out", opts->out, "Output folder")->required();
  opts->config.addTo(*cmd);
  cmd->callback([opts] {
    const auto [ref_position, ref_yaw] = parsePose(opts->reference, "--reference");
    const auto [other_position, other_yaw] = parsePose(opts->other, "--other");
    const Vec3 offset = parseVector(opts->other_offset, "--other-offset");
    if ((other_position - ref_position).norm() < 1e-3) throw InputError("--reference and --other are the same position: a pair needs a baseline");
    const AppConfig config = readParams<AppConfig>(opts->config.load());
    const sim::Scene scene = sim::loadScene(sim::resolveScenePath(opts->scene, resourceDir()));
    const sim::EmbreeRenderer renderer(scene, config.sim.render);
    const auto K = config.sim.camera.intrinsics();
    const double pitch = config.sim.camera.gimbal_pitch_down_deg * std::acos(-1.0) / 180.0;
    const Pose T_W_ref = cameraPoseFromBody(ref_position, ref_yaw, pitch);
    const Pose T_W_other = cameraPoseFromBody(other_position, other_yaw, pitch);
    Pose T_W_other_told = T_W_other;
    T_W_other_told.translation() += offset;
    RgbImage ref_rgb, other_rgb;
    DepthImage truth, other_depth;
    renderer.render(T_W_ref, K, &ref_rgb, &truth, config.sim.seed);
    renderer.render(T_W_other, K, &other_rgb, &other_depth, config.sim.seed + 1);
    const perception::PairDepthEstimator estimator(K, config.perception.pair_depth);
    const perception::PairDepth pair = estimator.estimate(ref_rgb, T_W_ref, other_rgb, T_W_other_told);
    cv::Mat colour;
    const PairErrors errors = compare(truth, pair.depth, config.perception.pair_depth.max_depth_m, colour);

    const std::filesystem::path out(opts->out);
    makeOutputDir(out);
    record::writeRgbPng(ref_rgb, out / "reference.png");
    record::writeRgbPng(other_rgb, out / "other.png");
    record::writeDepthFloat(truth, out / "depth_truth.tiff");
    record::writeDepthFloat(pair.depth, out / "depth_pair.tiff");
    if (!cv::imwrite((out / "errors.png").string(), colour)) throw FileError("cannot write " + (out / "errors.png").string());
    nlohmann::json stats = errors.json();
    stats["baseline_m"] = (other_position - ref_position).norm();
    stats["other_offset_m"] = {offset.x(), offset.y(), offset.z()};
    stats["edges_dropped_px"] = pair.edges;
    stats["sky_px"] = pair.sky;
    stats["far_px"] = pair.far;
    stats["flow_ms"] = pair.flow_ms;
    if (pair.baseline_correction_deg) stats["baseline_correction_deg"] = *pair.baseline_correction_deg;
    std::ofstream(out / "stats.json") << stats.dump(2) << '\n';
    std::printf("pair on %s, baseline %.2f m: coverage %.3f, right (%.0f %%) %.3f, nearer by %.1f m %.4f (%.0f %% of them at depth "
                "edges), farther %.4f, median error %.3f -> %s (errors.png: green right, dark green free rays, red nearer, blue farther, magenta free on a surface)\n",
                scene.name.c_str(), stats["baseline_m"].get<double>(), stats["coverage"].get<double>(), 100.0 * kRightRelative,
                stats["right_share"].get<double>(), kNearerM, stats["nearer_share"].get<double>(),
                100.0 * stats["nearer_at_edges_share"].get<double>(), stats["farther_share"].get<double>(),
                stats["relative_error_median"].get<double>(), out.string().c_str());
  });
}

}  // namespace parallax::app
