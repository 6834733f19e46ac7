#include "drivers/sim/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "core/common/random.h"
#include "drivers/sim/texture.h"

namespace parallax::sim {

void RenderParams::visit(ParamVisitor& v) {
  v.value("threads", threads, ParamRange::between(1, 64));
  v.value("image_noise_std_dn", image_noise_std_dn, ParamRange::between(0.0, 50.0));
  v.value("ambient", ambient, ParamRange::between(0.0, 1.0));
  v.value("diffuse", diffuse, ParamRange::between(0.0, 1.0));
  v.value("sun_direction", sun_direction);
}

void RenderParams::validate() const {
  checkSize("sun_direction", sun_direction.size(), 3);
  checkThat(Vec3(sun_direction[0], sun_direction[1], sun_direction[2]).norm() > 1e-6,
            "sun_direction", "must not be zero");
}

namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3f closestPointOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                       const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// A ray from origin along dir (not necessarily unit: tfar is in units of |dir|), no hit yet.
RTCRayHit makeRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tfar) {
  RTCRayHit rh;
  rh.ray.org_x = origin.x();
  rh.ray.org_y = origin.y();
  rh.ray.org_z = origin.z();
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// Lane i of a ray packet: from origin along dir, no hit yet (as makeRay).
void setPacketRay(RTCRayHit8* packet, int i, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir) {
  packet->ray.org_x[i] = origin.x();
  packet->ray.org_y[i] = origin.y();
  packet->ray.org_z[i] = origin.z();
  packet->ray.dir_x[i] = dir.x();
  packet->ray.dir_y[i] = dir.y();
  packet->ray.dir_z[i] = dir.z();
  packet->ray.tnear[i] = 0.0f;
  packet->ray.tfar[i] = std::numeric_limits<float>::infinity();
  packet->ray.mask[i] = 0xFFFFFFFFu;
  packet->ray.flags[i] = 0;
  packet->ray.time[i] = 0.0f;
  packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  packet->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace

struct EmbreeRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<TriangleMesh> meshes;         // own copy, by Embree geometry id
  std::vector<SurfaceMaterial> materials;   // by Embree geometry id
  RenderParams params;
  Eigen::Vector3f sun;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  static bool closestPointCallback(RTCPointQueryFunctionArguments* args) {
    const auto* self = static_cast<const Impl*>(args->userPtr);
    const TriangleMesh& m = self->meshes[args->geomID];
    const Eigen::Vector3i& t = m.triangles[args->primID];
    const Eigen::Vector3f p(args->query->x, args->query->y, args->query->z);
    const Eigen::Vector3f q = closestPointOnTriangle(p, m.vertices[t.x()], m.vertices[t.y()],
                                                     m.vertices[t.z()]);
    const float d = (q - p).norm();
    if (d < args->query->radius) {
      args->query->radius = d;
      return true;  // shrinks the query sphere
    }
    return false;
  }
};

EmbreeRenderer::EmbreeRenderer(const Scene& scene, const RenderParams& params)
    : impl_(std::make_unique<Impl>()) {
  validateParams(params);
  impl_->params = params;
  impl_->sun = Eigen::Vector3f(float(params.sun_direction[0]), float(params.sun_direction[1]),
                               float(params.sun_direction[2]))
                   .normalized();
  const std::string config = "threads=" + std::to_string(params.threads);
  impl_->device = rtcNewDevice(config.c_str());
  if (!impl_->device) throw std::runtime_error("Embree: cannot create device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const TriangleMesh& mesh = scene.meshes[i];
    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
      v[3 * k] = mesh.vertices[k].x();
      v[3 * k + 1] = mesh.vertices[k].y();
      v[3 * k + 2] = mesh.vertices[k].z();
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      idx[3 * k] = unsigned(mesh.triangles[k].x());
      idx[3 * k + 1] = unsigned(mesh.triangles[k].y());
      idx[3 * k + 2] = unsigned(mesh.triangles[k].z());
    }
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(impl_->scene, geom);
    rtcReleaseGeometry(geom);
    // Geometry ids are assigned in attach order, so they index our per-mesh arrays.
    if (id != i) throw std::runtime_error("Embree: unexpected geometry id");
    impl_->meshes.push_back(mesh);
    impl_->materials.push_back(
        SurfaceMaterial{mesh.texture, mesh.color, static_cast<std::uint32_t>(mix64(i))});
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) {
    throw std::runtime_error("Embree: scene build failed");
  }
}

EmbreeRenderer::~EmbreeRenderer() = default;

void EmbreeRenderer::render(const Pose& T_W_C, const geometry::CameraIntrinsics& K, RgbImage* rgb,
                            DepthImage* depth, std::uint64_t noise_seed) const {
  if (rgb) *rgb = RgbImage(K.width, K.height, 3);
  if (depth) *depth = DepthImage(K.width, K.height, 1, 0.0f);
  const Eigen::Matrix3f R = T_W_C.linear().cast<float>();
  const Eigen::Vector3f origin = T_W_C.translation().cast<float>();
  const float noise_std = static_cast<float>(impl_->params.image_noise_std_dn);
  const float ambient = static_cast<float>(impl_->params.ambient);
  const float diffuse = static_cast<float>(impl_->params.diffuse);

  // Primary rays in packets of kPacket neighbouring pixels of a row: coherent rays share
  // their traversal of the scene's BVH, which is faster than one ray at a time. The packet
  // type and call (RTCRayHit8, rtcIntersect8) must match kPacket.
  constexpr int kPacket = 8;
  auto renderRows = [&](int first_row, int row_step) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(32) RTCRayHit8 packet;
    alignas(32) int valid[kPacket];
    Eigen::Vector3f directions[kPacket];
    for (int y = first_row; y < K.height; y += row_step) {
      for (int x0 = 0; x0 < K.width; x0 += kPacket) {
        const int lanes = std::min(kPacket, K.width - x0);
        for (int i = 0; i < kPacket; ++i) {
          // Direction with optical z = 1, so the hit distance tfar is the z-depth.
          const int x = x0 + std::min(i, lanes - 1);
          directions[i] = R * Eigen::Vector3f(float((x - K.cx) / K.fx), float((y - K.cy) / K.fy), 1.0f);
          setPacketRay(&packet, i, origin, directions[i]);
          valid[i] = i < lanes ? -1 : 0;
        }
        rtcIntersect8(valid, impl_->scene, &context, &packet);
        for (int i = 0; i < lanes; ++i) {
          const int x = x0 + i;
          const Eigen::Vector3f& d_W = directions[i];
          const bool hit = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
          const float t = packet.ray.tfar[i];
          if (depth && hit) depth->at(x, y) = t;
          if (!rgb) continue;
          Eigen::Vector3f color;
          if (hit) {
            const Eigen::Vector3f p = origin + t * d_W;
            const Eigen::Vector3f n =
                Eigen::Vector3f(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]).normalized();
            const float shade = ambient + diffuse * std::abs(n.dot(impl_->sun));
            color = surfaceAlbedo(impl_->materials[packet.hit.geomID[i]], p) * shade;
          } else {
            // Sky: a smooth gradient with elevation (textureless, as a real sky).
            const float e = std::clamp(d_W.normalized().z(), -1.0f, 1.0f);
            color = Eigen::Vector3f(0.62f, 0.74f, 0.9f) + e * Eigen::Vector3f(-0.15f, -0.1f, 0.05f);
          }
          const std::uint64_t pixel_hash =
              mix64(noise_seed ^ (static_cast<std::uint64_t>(y) * 100003u + static_cast<std::uint64_t>(x)));
          std::uint8_t* px = &rgb->at(x, y, 0);
          for (int c = 0; c < 3; ++c) {
            float value = color[c] * 255.0f;
            if (noise_std > 0.0f) value += noise_std * hashToApproxGaussian(pixel_hash + std::uint64_t(c));
            px[c] = static_cast<std::uint8_t>(std::clamp(value + 0.5f, 0.0f, 255.0f));
          }
        }
      }
    }
  };

  const int threads = std::max(1, impl_->params.threads);
  if (threads == 1) {
    renderRows(0, 1);
    return;
  }
  std::vector<std::jthread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(renderRows, t, threads);
  renderRows(0, threads);
}

double EmbreeRenderer::distanceToSurface(const Vec3& p, double max_distance) const {
  RTCPointQuery query;
  query.x = float(p.x());
  query.y = float(p.y());
  query.z = float(p.z());
  query.time = 0.0f;
  query.radius = float(max_distance);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, &Impl::closestPointCallback, impl_.get());
  return std::min<double>(query.radius, max_distance);
}

bool EmbreeRenderer::insideGeometry(const Vec3& p) const {
  // Votes over 14 directions (axes and diagonals): coplanar surfaces, such as a crate's bottom
  // on the ground, can make a single ray report the wrong face.
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  int back_faces = 0, rays = 0;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const int nonzero = (dx != 0) + (dy != 0) + (dz != 0);
        if (nonzero != 1 && nonzero != 3) continue;
        const Vec3 dir = Vec3(dx, dy, dz).normalized();
        ++rays;
        RTCRayHit rh = makeRay(p.cast<float>(), dir.cast<float>(), std::numeric_limits<float>::infinity());
        rtcIntersect1(impl_->scene, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;  // escapes: votes outside
        // Right-handed normal of the triangle as stored (outward for our closed meshes).
        const TriangleMesh& m = impl_->meshes[rh.hit.geomID];
        const Eigen::Vector3i& t = m.triangles[rh.hit.primID];
        const Eigen::Vector3f n = (m.vertices[t.y()] - m.vertices[t.x()]).cross(m.vertices[t.z()] - m.vertices[t.x()]);
        if (n.cast<double>().dot(dir) > 0.0) ++back_faces;
      }
    }
  }
  return back_faces * 4 > rays * 3;  // more than three quarters see the inside of a surface
}

std::optional<double> EmbreeRenderer::castRay(const Vec3& origin, const Vec3& direction,
                                              double max_range) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = makeRay(origin.cast<float>(), direction.cast<float>(), float(max_range));
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return double(rh.ray.tfar);
}

}  // namespace parallax::sim
