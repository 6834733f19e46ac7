#include "core/eval/metrics.h"

#include <nanoflann.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/common/random.h"

namespace parallax::eval {

Efficiency efficiency(std::span<const CommandSample> c) {
  Efficiency e;
  if (c.size() < 2) return e;
  double last_change = c.front().t_s;
  for (std::size_t k = 1; k < c.size(); ++k) {
    const double step = (c[k].position - c[k - 1].position).norm();
    if (step <= 1e-6) continue;
    e.path_length_m += step;
    e.energy += c[k].jerk.squaredNorm() * (c[k].t_s - c[k - 1].t_s);
    last_change = c[k].t_s;
  }
  e.flight_time_s = last_change - c.front().t_s;
  e.avg_velocity_mps = e.flight_time_s > 0.0 ? e.path_length_m / e.flight_time_s : 0.0;
  return e;
}

double fovViolationSeconds(std::span<const MotionSample> m, double half_fov_rad, double min_speed_mps) {
  auto violates = [&](const MotionSample& s) {
    const double speed = s.velocity.head<2>().norm();
    return speed >= min_speed_mps && std::abs(angleDiff(std::atan2(s.velocity.y(), s.velocity.x()), s.yaw_rad)) > half_fov_rad;
  };
  double total = 0.0;
  for (std::size_t k = 1; k < m.size(); ++k) {
    total += 0.5 * (double(violates(m[k - 1])) + double(violates(m[k]))) * (m[k].t_s - m[k - 1].t_s);
  }
  return total;
}

namespace {
// Voxel addresses both the map and the reference mask cover.
std::int64_t sharedAddresses(const map::OccupancyMap& map, std::span<const std::uint8_t> reference_free) {
  return std::min<std::int64_t>(map.grid().size(), static_cast<std::int64_t>(reference_free.size()));
}
}  // namespace

double exploredFraction(const map::OccupancyMap& map, std::span<const std::uint8_t> reference_free) {
  std::int64_t total = 0, known = 0;
  for (std::int64_t a = 0, n = sharedAddresses(map, reference_free); a < n; ++a) {
    if (!reference_free[a]) continue;
    ++total;
    known += map.stateAtAddress(a) != map::VoxelState::kUnknown;
  }
  return total > 0 ? double(known) / double(total) : 0.0;
}

std::vector<Vec3> unexploredCenters(const map::OccupancyMap& map, std::span<const std::uint8_t> reference_free) {
  std::vector<Vec3> out;
  for (std::int64_t a = 0, n = sharedAddresses(map, reference_free); a < n; ++a) {
    if (reference_free[a] && map.stateAtAddress(a) == map::VoxelState::kUnknown) {
      out.push_back(map.grid().center(map.grid().fromAddress(a)));
    }
  }
  return out;
}

namespace {

struct PointCloud {
  std::span<const Vec3> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3>;

// Distance from each query point to its nearest neighbour in `cloud`.
std::vector<double> nearestDistances(std::span<const Vec3> queries, std::span<const Vec3> cloud) {
  std::vector<double> out(queries.size(), std::numeric_limits<double>::infinity());
  if (cloud.empty()) return out;
  PointCloud pc{cloud};
  KdTree tree(3, pc, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  for (std::size_t i = 0; i < queries.size(); ++i) {
    std::size_t index = 0;
    double d2 = 0.0;
    nanoflann::KNNResultSet<double> result(1);
    result.init(&index, &d2);
    tree.findNeighbors(result, queries[i].data(), nanoflann::SearchParams(10));
    out[i] = std::sqrt(d2);
  }
  return out;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / double(v.size());
}

}  // namespace

MapQuality mapQuality(std::span<const Vec3> reconstruction, std::span<const Vec3> reference, std::span<const double> taus) {
  MapQuality q;
  q.reconstruction_points = reconstruction.size();
  q.reference_points = reference.size();
  if (reconstruction.empty() || reference.empty()) {
    for (double tau : taus) q.at.push_back({tau, 0.0, 0.0});
    q.ahd_m = std::numeric_limits<double>::infinity();
    return q;
  }
  const std::vector<double> r_to_g = nearestDistances(reconstruction, reference);
  const std::vector<double> g_to_r = nearestDistances(reference, reconstruction);
  q.mean_r_to_g_m = mean(r_to_g);
  q.mean_g_to_r_m = mean(g_to_r);
  q.ahd_m = 0.5 * (q.mean_r_to_g_m + q.mean_g_to_r_m);
  for (double tau : taus) {
    auto within = [tau](const std::vector<double>& d) {
      return double(std::count_if(d.begin(), d.end(), [tau](double x) { return x <= tau; })) / double(d.size());
    };
    q.at.push_back({tau, within(r_to_g), within(g_to_r)});
  }
  return q;
}

std::vector<Vec3> sampleSurface(std::span<const Triangle> triangles, const Vec3& box_min, const Vec3& box_max,
                                double points_per_m2, std::uint64_t seed) {
  std::vector<Vec3> out;
  Rng rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const Triangle& t : triangles) {
    const double area = 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
    // Expected count area * density: the integer part, plus one more with the remainder's probability.
    const double expected = area * points_per_m2;
    int count = static_cast<int>(expected);
    if (u01(rng) < expected - count) ++count;
    for (int k = 0; k < count; ++k) {
      double r1 = u01(rng), r2 = u01(rng);
      if (r1 + r2 > 1.0) {
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
      }
      const Vec3 p = t.a + r1 * (t.b - t.a) + r2 * (t.c - t.a);
      if ((p.array() >= box_min.array() - 1e-6).all() && (p.array() <= box_max.array() + 1e-6).all()) out.push_back(p);
    }
  }
  return out;
}

Pose alignRigid(std::span<const Vec3> x, std::span<const Vec3> y) {
  Pose T = Pose::Identity();
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 3) return T;
  Vec3 mx = Vec3::Zero(), my = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= double(n);
  my /= double(n);
  Mat3 sxy = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) sxy += (y[i] - my) * (x[i] - mx).transpose();
  sxy /= double(n);
  Eigen::JacobiSVD<Mat3> svd(sxy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  T.linear() = svd.matrixU() * S * svd.matrixV().transpose();
  T.translation() = my - T.linear() * mx;
  return T;
}

TrajectoryError trajectoryError(std::span<const StampedPose> estimate, std::span<const StampedPose> groundtruth,
                                double rpe_delta_m, double max_dt_s) {
  TrajectoryError e;
  std::vector<Pose> est, ref;
  std::size_t j = 0;
  for (const StampedPose& s : estimate) {
    while (j + 1 < groundtruth.size() && std::abs(groundtruth[j + 1].t_s - s.t_s) <= std::abs(groundtruth[j].t_s - s.t_s)) ++j;
    if (j < groundtruth.size() && std::abs(groundtruth[j].t_s - s.t_s) <= max_dt_s) {
      est.push_back(s.T_W_B);
      ref.push_back(groundtruth[j].T_W_B);
    }
  }
  e.matched = est.size();
  if (est.size() < 2) return e;
  std::vector<Vec3> x, y;
  for (std::size_t i = 0; i < est.size(); ++i) {
    x.push_back(est[i].translation());
    y.push_back(ref[i].translation());
  }
  const Pose S = alignRigid(x, y);
  e.alignment = S;
  double sum = 0.0, sum_raw = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sum += (S * x[i] - y[i]).squaredNorm();
    sum_raw += (x[i] - y[i]).squaredNorm();
  }
  e.ate_rmse_m = std::sqrt(sum / double(x.size()));
  e.ate_unaligned_rmse_m = std::sqrt(sum_raw / double(x.size()));
  // RPE over segments of rpe_delta_m travelled (ground truth path length), TUM convention.
  std::vector<double> along{0.0};
  for (std::size_t i = 1; i < ref.size(); ++i) along.push_back(along.back() + (ref[i].translation() - ref[i - 1].translation()).norm());
  double rt = 0.0, rr = 0.0;
  std::size_t count = 0, k = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    k = std::max(k, i);
    while (k < ref.size() && along[k] - along[i] < rpe_delta_m) ++k;
    if (k >= ref.size()) break;
    const Pose E = (ref[i].inverse() * ref[k]).inverse() * (est[i].inverse() * est[k]);
    rt += E.translation().squaredNorm();
    const double c = std::clamp((E.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
    const double a = std::acos(c) * 180.0 / std::numbers::pi;
    rr += a * a;
    ++count;
  }
  if (count > 0) {
    e.rpe_rmse_m = std::sqrt(rt / double(count));
    e.rpe_rot_rmse_deg = std::sqrt(rr / double(count));
  }
  return e;
}

}  // namespace parallax::eval
