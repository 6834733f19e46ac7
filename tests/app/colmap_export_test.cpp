// The COLMAP model of a mission's pairs, read back with COLMAP's conventions as its format page
// states them (https://colmap.github.io/format.html): images.txt holds the world-to-camera
// rotation as QW QX QY QZ and translation, the camera centre is -R^T t, and pixel coordinates
// put the centre of the top-left pixel at (0.5, 0.5).

#include "app/colmap_export.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/record/image_io.h"

namespace parallax::app {
namespace {

std::vector<std::string> dataLines(const std::filesystem::path& path) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

TEST(ColmapExportTest, PosesPixelsAndPointsFollowColmapsConventions) {
  const geometry::CameraIntrinsics k{640, 480, 400.0, 410.0, 319.5, 239.5};
  const geometry::PinholeCamera camera(k);
  // The reference camera looks along world +x (optical z = world x, optical x = -world y,
  // optical y = -world z), from (1, 2, 3); the other is 0.3 m to its left.
  Pose T_W_ref = Pose::Identity();
  T_W_ref.linear().col(0) = Vec3(0, -1, 0);
  T_W_ref.linear().col(1) = Vec3(0, 0, -1);
  T_W_ref.linear().col(2) = Vec3(1, 0, 0);
  T_W_ref.translation() = Vec3(1, 2, 3);
  Pose T_W_other = T_W_ref;
  T_W_other.translation() += Vec3(0, 0.3, 0);

  LoggedPairs logged;
  const RgbImage grey(k.width, k.height, 3, 200);
  logged.stills[{0, 7}] = {1.0, record::encodeJpeg(grey, 95)};
  logged.stills[{0, 9}] = {1.2, record::encodeJpeg(grey, 95)};
  LoggedPair pair;
  pair.reference_sequence = 7;
  pair.other_sequence = 9;
  pair.T_W_C_reference = T_W_ref;
  pair.T_W_C_other = T_W_other;
  pair.camera = k;
  pair.answered = true;
  pair.status = "ok";
  pair.points_C = {camera.backProject(320.0, 240.0, 4.0), camera.backProject(100.0, 50.0, 5.0)};
  logged.pairs.push_back(pair);

  const auto dir = std::filesystem::temp_directory_path() / ("parallax_colmap_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const ColmapExportStats stats = writeColmapModel(logged, dir, 10);
  EXPECT_EQ(stats.images, 2u);
  EXPECT_EQ(stats.points, 2u);
  EXPECT_TRUE(std::filesystem::exists(dir / "images" / "uav0_000007.jpg"));

  const auto cameras = dataLines(dir / "sparse" / "cameras.txt");
  ASSERT_EQ(cameras.size(), 1u);
  std::istringstream c(cameras[0]);
  int camera_id = 0, width = 0, height = 0;
  std::string model;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  c >> camera_id >> model >> width >> height >> fx >> fy >> cx >> cy;
  EXPECT_EQ(model, "PINHOLE");
  EXPECT_EQ(width, 640);
  EXPECT_DOUBLE_EQ(fy, 410.0);
  EXPECT_DOUBLE_EQ(cx, 320.0);  // 319.5 + 0.5
  EXPECT_DOUBLE_EQ(cy, 240.0);

  const auto images = dataLines(dir / "sparse" / "images.txt");
  ASSERT_EQ(images.size(), 4u);  // two lines per image
  const auto points = dataLines(dir / "sparse" / "points3D.txt");
  ASSERT_EQ(points.size(), 2u);
  std::map<int, Vec3> points_W;
  for (const auto& line : points) {
    std::istringstream p(line);
    int id = 0, r = 0, g = 0, b = 0;
    Vec3 X;
    p >> id >> X.x() >> X.y() >> X.z() >> r >> g >> b;
    points_W[id] = X;
    EXPECT_NEAR(r, 200, 3);  // the reference view's colour there
  }
  // Pixel (320, 240) is half a pixel right of and below the principal point, 4 m ahead.
  EXPECT_NEAR((points_W[1] - Vec3(1 + 4, 2 - 0.5 / 400 * 4, 3 - 0.5 / 410 * 4)).norm(), 0.0, 1e-5);

  const Vec3 centres[] = {T_W_ref.translation(), T_W_other.translation()};
  for (int i = 0; i < 2; ++i) {
    std::istringstream line(images[2 * i]);
    int id = 0, cam = 0;
    double qw, qx, qy, qz;
    Vec3 t;
    std::string name;
    line >> id >> qw >> qx >> qy >> qz >> t.x() >> t.y() >> t.z() >> cam >> name;
    const Eigen::Matrix3d R = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
    EXPECT_NEAR((-R.transpose() * t - centres[i]).norm(), 0.0, 1e-9) << name;
    // Each 2D point is its 3D point projected with COLMAP's pinhole model.
    std::istringstream obs(images[2 * i + 1]);
    int seen = 0;
    for (double x, y; obs >> x >> y >> id; ++seen) {
      const Vec3 p_C = R * points_W.at(id) + t;
      EXPECT_NEAR(fx * p_C.x() / p_C.z() + cx, x, 1e-3) << name;
      EXPECT_NEAR(fy * p_C.y() / p_C.z() + cy, y, 1e-3) << name;
    }
    EXPECT_EQ(seen, 2) << name;
  }
  // The reference view's first point is the pixel it came from, in COLMAP's coordinates.
  std::istringstream first(images[1]);
  double x = 0, y = 0;
  first >> x >> y;
  EXPECT_NEAR(x, 320.5, 1e-6);
  EXPECT_NEAR(y, 240.5, 1e-6);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace parallax::app
