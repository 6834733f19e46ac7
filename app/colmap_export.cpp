#include "app/colmap_export.h"

#include <Eigen/Geometry>

#include <cstdio>
#include <iomanip>
#include <set>

#include "core/record/image_io.h"
#include "core/record/output_files.h"
#include "core/common/errors.h"

namespace parallax::app {
namespace {

std::string imageName(int uav, std::uint64_t sequence) {
  char name[64];
  std::snprintf(name, sizeof name, "uav%d_%06llu.jpg", uav, static_cast<unsigned long long>(sequence));
  return name;
}

// COLMAP's image coordinates put the centre of the top-left pixel at (0.5, 0.5); ours (OpenCV's)
// at (0, 0).
constexpr double kColmapPixelOffset = 0.5;

struct ModelImage {
  int id = 0;
  int camera_id = 0;
  int uav = 0;
  std::uint64_t sequence = 0;
  Pose T_W_C = Pose::Identity();
  std::vector<std::pair<Eigen::Vector2d, int>> points2d;  // COLMAP pixel, 3D point id
};

struct ModelPoint {
  Vec3 p_W;
  std::array<int, 3> rgb{128, 128, 128};
  std::vector<std::pair<int, int>> track;  // image id, index of the image's 2D point
};

}  // namespace

ColmapExportStats writeColmapModel(const LoggedPairs& logged, const std::filesystem::path& dir, int points_per_depth) {
  ColmapExportStats stats;
  std::filesystem::create_directories(dir / "images");
  std::filesystem::create_directories(dir / "sparse");

  // Images: every view of a request whose still is in the log, posed by the first request naming it.
  std::map<std::pair<int, std::uint64_t>, ModelImage> images;
  std::map<int, geometry::CameraIntrinsics> cameras;  // camera id (uav + 1) -> intrinsics
  auto addView = [&](const LoggedPair& p, std::uint64_t sequence, const Pose& T_W_C) -> ModelImage* {
    const auto key = std::make_pair(p.uav, sequence);
    if (!logged.stills.contains(key)) {
      ++stats.views_without_image;
      return nullptr;
    }
    auto [it, added] = images.try_emplace(key);
    if (added) {
      it->second.id = static_cast<int>(images.size());
      it->second.camera_id = p.uav + 1;
      it->second.uav = p.uav;
      it->second.sequence = sequence;
      it->second.T_W_C = T_W_C;
      cameras.try_emplace(p.uav + 1, p.camera);
    }
    return &it->second;
  };

  std::vector<ModelPoint> points;
  std::map<int, RgbImage> decoded;  // image id -> pixels, for the points' colours
  for (const LoggedPair& p : logged.pairs) {
    ModelImage* reference = addView(p, p.reference_sequence, p.T_W_C_reference);
    ModelImage* other = p.other_sequence == p.reference_sequence ? nullptr : addView(p, p.other_sequence, p.T_W_C_other);
    if (!reference || !other || !p.answered || p.points_C.empty()) continue;
    const geometry::PinholeCamera camera(p.camera);
    if (!decoded.contains(reference->id)) decoded[reference->id] = record::decodeRgb(logged.stills.at({p.uav, p.reference_sequence}).jpeg);
    const RgbImage& pixels = decoded[reference->id];
    const std::size_t step = std::max<std::size_t>(1, p.points_C.size() / static_cast<std::size_t>(std::max(1, points_per_depth)));
    const Pose T_O_W = p.T_W_C_other.inverse();
    for (std::size_t i = 0; i < p.points_C.size(); i += step) {
      const Vec3& p_C = p.points_C[i];
      const auto in_reference = camera.project(p_C);
      const Vec3 p_W = p.T_W_C_reference * p_C;
      const auto in_other = camera.project(T_O_W * p_W);
      if (!in_reference || !in_other || !camera.inImage(*in_reference) || !camera.inImage(*in_other)) continue;
      ModelPoint point;
      point.p_W = p_W;
      const int u = static_cast<int>(std::lround(in_reference->x())), v = static_cast<int>(std::lround(in_reference->y()));
      if (!pixels.empty() && u >= 0 && v >= 0 && u < pixels.width() && v < pixels.height()) {
        point.rgb = {pixels.at(u, v, 0), pixels.at(u, v, 1), pixels.at(u, v, 2)};
      }
      const int point_id = static_cast<int>(points.size()) + 1;
      const Eigen::Vector2d offset(kColmapPixelOffset, kColmapPixelOffset);
      point.track.emplace_back(reference->id, static_cast<int>(reference->points2d.size()));
      reference->points2d.emplace_back(*in_reference + offset, point_id);
      point.track.emplace_back(other->id, static_cast<int>(other->points2d.size()));
      other->points2d.emplace_back(*in_other + offset, point_id);
      points.push_back(std::move(point));
    }
  }

  for (const auto& [key, image] : images) {
    const std::string& jpeg = logged.stills.at(key).jpeg;
    record::writeText(dir / "images" / imageName(image.uav, image.sequence),
              [&](std::ostream& f) { f.write(jpeg.data(), static_cast<std::streamsize>(jpeg.size())); });
  }
  record::writeText(dir / "sparse" / "cameras.txt", [&](std::ostream& f) {
    f << "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
      << "# Number of cameras: " << cameras.size() << '\n'
      << std::setprecision(17);
    for (const auto& [id, k] : cameras) {
      f << id << " PINHOLE " << k.width << ' ' << k.height << ' ' << k.fx << ' ' << k.fy << ' ' << k.cx + kColmapPixelOffset << ' '
        << k.cy + kColmapPixelOffset << '\n';
    }
  });
  std::vector<const ModelImage*> by_id(images.size());
  for (const auto& [key, image] : images) by_id[static_cast<std::size_t>(image.id - 1)] = &image;
  record::writeText(dir / "sparse" / "images.txt", [&](std::ostream& f) {
    f << "# Image list with two lines of data per image:\n#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      << "#   POINTS2D[] as (X, Y, POINT3D_ID)\n# Number of images: " << images.size() << '\n'
      << std::setprecision(17);
    for (const ModelImage* image : by_id) {
      const Pose T_C_W = image->T_W_C.inverse();  // COLMAP stores world to camera
      const Eigen::Quaterniond q(T_C_W.linear());
      const Vec3 t = T_C_W.translation();
      f << image->id << ' ' << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << t.x() << ' ' << t.y() << ' ' << t.z()
        << ' ' << image->camera_id << ' ' << imageName(image->uav, image->sequence) << '\n';
      for (std::size_t i = 0; i < image->points2d.size(); ++i) {
        const auto& [px, id] = image->points2d[i];
        f << (i ? " " : "") << px.x() << ' ' << px.y() << ' ' << id;
      }
      f << '\n';
      stats.observations += image->points2d.size();
    }
  });
  record::writeText(dir / "sparse" / "points3D.txt", [&](std::ostream& f) {
    f << "# 3D point list with one line of data per point:\n"
      << "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      << "# Number of points: " << points.size() << '\n'
      << std::setprecision(9);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const ModelPoint& p = points[i];
      f << i + 1 << ' ' << p.p_W.x() << ' ' << p.p_W.y() << ' ' << p.p_W.z() << ' ' << p.rgb[0] << ' ' << p.rgb[1] << ' ' << p.rgb[2]
        << " 0";
      for (const auto& [image, index] : p.track) f << ' ' << image << ' ' << index;
      f << '\n';
    }
  });
  stats.images = images.size();
  stats.points = points.size();
  return stats;
}

void writePairsCsv(const LoggedPairs& logged, const std::filesystem::path& path) {
  record::writeText(path, [&](std::ostream& f) {
    f << "uav,request_id,kind,frontier_id,sim_time_s,reference_image,other_image,baseline_m,status,valid_fraction,cloud_points\n"
      << std::setprecision(9);
    for (const LoggedPair& p : logged.pairs) {
      const double baseline = (p.T_W_C_other.translation() - p.T_W_C_reference.translation()).norm();
      f << p.uav << ',' << p.request_id << ',' << enumName<perception::PairKind>(p.kind, perception::kPairKindNames) << ','
        << p.frontier_id << ',' << p.t_s << ',' << imageName(p.uav, p.reference_sequence) << ','
        << imageName(p.uav, p.other_sequence) << ',' << baseline << ',' << (p.answered ? p.status : "unanswered") << ','
        << p.valid_fraction << ',' << p.points_C.size() << '\n';
    }
  });
}

}  // namespace parallax::app
