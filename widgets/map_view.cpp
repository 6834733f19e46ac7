#include "widgets/map_view.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace parallax::widgets {

namespace {

constexpr int kRepaintIntervalMs = 33;  // at most 30 redraws a second
constexpr float kPairFrustumSize = 0.25f;
constexpr float kDroneFrustumSize = 0.6f;
constexpr float kFrontierPointSize = 2.0f;  // pixels: frontiers are surfaces, dense points hide the voxels
constexpr double kHalfFovRad = 0.608;  // drawing only: the DJI Mini 3 Pro's half horizontal FoV

const char* kCubeVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_offset;  // xyz, and 0 for a hidden (reusable) slot
layout(location = 3) in vec3 i_colour;
uniform mat4 u_mvp;
uniform float u_size;
out vec3 v_colour;
void main() {
  gl_Position = u_mvp * vec4(i_offset.xyz + a_pos * u_size * i_offset.w, 1.0);
  float light = 0.6 + 0.4 * max(dot(a_normal, normalize(vec3(0.3, 0.2, 0.9))), 0.0);
  v_colour = i_colour * light;
})";

const char* kPlainVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_colour;
uniform mat4 u_mvp;
uniform float u_point_size;
out vec3 v_colour;
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  gl_PointSize = u_point_size;
  v_colour = a_colour;
})";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_colour;
out vec4 colour;
void main() { colour = vec4(v_colour, 1.0); })";

// A unit cube centred at the origin: 36 vertices, position and normal.
std::vector<float> unitCube() {
  std::vector<float> v;
  const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& f : n) {
    // Two axes spanning the face.
    const int a = f[0] != 0 ? 1 : 0, b = f[2] != 0 ? 1 : 2;
    const float corners[6][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}};
    for (const auto& c : corners) {
      float p[3] = {f[0] * 0.5f, f[1] * 0.5f, f[2] * 0.5f};
      p[a] = c[0] * 0.5f;
      p[b] = c[1] * 0.5f;
      v.insert(v.end(), {p[0], p[1], p[2], f[0], f[1], f[2]});
    }
  }
  return v;
}

QVector3D clusterColour(int id) {
  // Golden-ratio hues: neighbouring ids get distinct colours.
  const double h = std::fmod(0.13 + 0.618034 * id, 1.0);
  const QColor c = QColor::fromHsvF(h, 0.75, 1.0);
  return {float(c.redF()), float(c.greenF()), float(c.blueF())};
}

QVector3D droneColour(int id) {
  static const QVector3D kColours[] = {{1.0f, 0.85f, 0.2f}, {0.3f, 0.8f, 1.0f}, {1.0f, 0.4f, 0.8f}, {0.5f, 1.0f, 0.4f}};
  return kColours[id % 4];
}

QVector3D scoreColour(double h) {
  const float t = float(std::clamp(h / 0.5, 0.0, 1.0));
  return {1.0f - t, t, 0.2f};
}

}  // namespace

MapView::MapView(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  repaint_.setInterval(kRepaintIntervalMs);
  connect(&repaint_, &QTimer::timeout, this, [this] {
    if (dirty_) update();
  });
  repaint_.start();
}

MapView::~MapView() {
  if (!gl_ready_) return;
  makeCurrent();
  cube_vbo_.destroy();
  instance_vbo_.destroy();
  line_vbo_.destroy();
  point_vbo_.destroy();
  cube_vao_.destroy();
  line_vao_.destroy();
  point_vao_.destroy();
  doneCurrent();
}

QVector3D MapView::heightColour(double z, double z0, double z1) {
  const double t = std::clamp((z - z0) / std::max(1e-6, z1 - z0), 0.0, 1.0);
  // Blue (ground) -> green -> yellow -> red (ceiling).
  const QColor c = QColor::fromHsvF(0.66 * (1.0 - t), 0.8, 0.95);
  return {float(c.redF()), float(c.greenF()), float(c.blueF())};
}

void MapView::showSnapshot(std::shared_ptr<const mission::MissionSnapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  if (snapshot_ && !framed_) {
    const Vec3 c = 0.5 * (snapshot_->box_min + snapshot_->box_max);
    target_ = QVector3D(float(c.x()), float(c.y()), 0.0f);
    distance_ = float(1.4 * (snapshot_->box_max - snapshot_->box_min).head<2>().norm());
    framed_ = true;
  }
  rebuild();
}

void MapView::setLayerVisible(MapLayer layer, bool visible) {
  layers_[static_cast<int>(layer)] = visible;
  rebuild();
}

bool MapView::layerVisible(MapLayer layer) const { return layers_[static_cast<int>(layer)]; }

void MapView::topView() {
  pitch_deg_ = 89.0f;
  yaw_deg_ = -90.0f;
  dirty_ = true;
}

void MapView::setFollow(bool follow) {
  follow_ = follow;
  dirty_ = true;
}

void MapView::addLine(std::vector<Vertex>& out, const Vec3& a, const Vec3& b, const QVector3D& c) const {
  out.push_back({float(a.x()), float(a.y()), float(a.z()), c.x(), c.y(), c.z()});
  out.push_back({float(b.x()), float(b.y()), float(b.z()), c.x(), c.y(), c.z()});
}

void MapView::addFrustum(std::vector<Vertex>& out, const Vec3& p, double yaw, double size, const QVector3D& c) const {
  const Vec3 fwd(std::cos(yaw), std::sin(yaw), 0.0), left(-std::sin(yaw), std::cos(yaw), 0.0), up(0, 0, 1);
  const double w = size * std::tan(kHalfFovRad), h = 0.75 * w;
  const Vec3 corners[4] = {p + size * fwd + w * left + h * up, p + size * fwd - w * left + h * up,
                           p + size * fwd - w * left - h * up, p + size * fwd + w * left - h * up};
  for (int i = 0; i < 4; ++i) {
    addLine(out, p, corners[i], c);
    addLine(out, corners[i], corners[(i + 1) % 4], c);
  }
}

void MapView::rebuild() {
  lines_.clear();
  points_.clear();
  if (snapshot_) {
    const mission::MissionSnapshot& s = *snapshot_;
    pending_voxels_.merge(voxels_.update(s.occupiedVoxels(), s.voxel_size_m, [&](const Vec3& v) {
      const QVector3D c = heightColour(v.z(), s.box_min.z(), s.box_max.z());
      return std::array<float, 3>{c.x(), c.y(), c.z()};
    }));
    if (layerVisible(MapLayer::kFrontiers)) {
      for (const auto& f : s.frontiers) {
        const QVector3D c = clusterColour(f.id);
        for (const Vec3& p : f.cells) points_.push_back({float(p.x()), float(p.y()), float(p.z()), c.x(), c.y(), c.z()});
      }
    }
    if (layerVisible(MapLayer::kPairs)) {
      for (const auto& p : s.pairs) {
        const QVector3D c = scoreColour(p.pair.score.h);
        addFrustum(lines_, p.pair.first.position, p.pair.first.yaw_rad, kPairFrustumSize, c);
        if (!p.pair.single) {
          addFrustum(lines_, p.pair.second.position, p.pair.second.yaw_rad, kPairFrustumSize, c);
          addLine(lines_, p.pair.first.position, p.pair.second.position, c);
        }
      }
    }
    if (layerVisible(MapLayer::kTrajectories)) {
      for (const auto& d : s.drones) {
        for (std::size_t i = 1; i < d.track.size(); ++i) addLine(lines_, d.track[i - 1], d.track[i], {1.0f, 0.6f, 0.1f});
        for (std::size_t i = 1; i < d.planned.size(); ++i) addLine(lines_, d.planned[i - 1], d.planned[i], {0.2f, 0.9f, 1.0f});
      }
    }
    auto rectangle = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const QVector3D& c) {
      constexpr double kLift = 0.02;  // above the floor voxels' bottom
      const Vec3 p[4] = {Vec3(a.x(), a.y(), kLift), Vec3(b.x(), a.y(), kLift), Vec3(b.x(), b.y(), kLift), Vec3(a.x(), b.y(), kLift)};
      for (int i = 0; i < 4; ++i) addLine(lines_, p[i], p[(i + 1) % 4], c);
    };
    if (layerVisible(MapLayer::kHGrid)) {
      constexpr double kInset = 0.05;  // neighbouring cells' outlines stay apart
      for (const auto& c : s.hgrid_cells) {
        const QVector3D colour = c.drone >= 0 ? droneColour(c.drone) : QVector3D(0.35f, 0.35f, 0.4f);
        rectangle(c.min.head<2>().array() + kInset, c.max.head<2>().array() - kInset, colour);
      }
    }
    for (const auto& d : s.drones) {
      if (d.has_region) rectangle(d.region_min, d.region_max, droneColour(d.id));
    }
    if (region_start_ && region_end_) {
      rectangle(region_start_->head<2>().cwiseMin(region_end_->head<2>()), region_start_->head<2>().cwiseMax(region_end_->head<2>()),
                {1.0f, 1.0f, 1.0f});
    }
    for (const auto& d : s.drones) {
      addFrustum(lines_, d.T_W_B.translation(), yawOf(d.T_W_B.linear()), kDroneFrustumSize,
                 d.paused ? QVector3D(1.0f, 0.3f, 0.3f) : QVector3D(1.0f, 1.0f, 1.0f));
    }
    if (layerVisible(MapLayer::kBox)) {
      const Vec3 a = s.box_min, b = s.box_max;
      const QVector3D grey(0.45f, 0.45f, 0.5f);
      for (int i = 0; i < 4; ++i) {
        const double x0 = (i & 1) ? b.x() : a.x(), y0 = (i & 2) ? b.y() : a.y();
        addLine(lines_, Vec3(x0, y0, a.z()), Vec3(x0, y0, b.z()), grey);
      }
      for (double z : {a.z(), b.z()}) {
        addLine(lines_, Vec3(a.x(), a.y(), z), Vec3(b.x(), a.y(), z), grey);
        addLine(lines_, Vec3(b.x(), a.y(), z), Vec3(b.x(), b.y(), z), grey);
        addLine(lines_, Vec3(b.x(), b.y(), z), Vec3(a.x(), b.y(), z), grey);
        addLine(lines_, Vec3(a.x(), b.y(), z), Vec3(a.x(), a.y(), z), grey);
      }
    }
    if (follow_ && !s.drones.empty()) {
      const Vec3 p = s.drones.front().T_W_B.translation();
      target_ = QVector3D(float(p.x()), float(p.y()), float(p.z()));
    }
  }
  uploaded_ = false;
  dirty_ = true;
}

void MapView::initializeGL() {
  initializeOpenGLFunctions();
  cubes_.addShaderFromSourceCode(QOpenGLShader::Vertex, kCubeVertexShader);
  cubes_.addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  cubes_.link();
  plain_.addShaderFromSourceCode(QOpenGLShader::Vertex, kPlainVertexShader);
  plain_.addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  plain_.link();

  const std::vector<float> cube = unitCube();
  cube_vao_.create();
  cube_vao_.bind();
  cube_vbo_.create();
  cube_vbo_.bind();
  cube_vbo_.allocate(cube.data(), int(cube.size() * sizeof(float)));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  instance_vbo_.create();
  instance_vbo_.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  instance_vbo_.bind();
  constexpr int kStride = VoxelInstances::kFloats * sizeof(float);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glVertexAttribDivisor(2, 1);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(4 * sizeof(float)));
  glVertexAttribDivisor(3, 1);
  cube_vao_.release();

  for (auto* pair : {&line_vao_, &point_vao_}) {
    QOpenGLBuffer& vbo = pair == &line_vao_ ? line_vbo_ : point_vbo_;
    pair->create();
    pair->bind();
    vbo.create();
    vbo.setUsagePattern(QOpenGLBuffer::DynamicDraw);
    vbo.bind();
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(3 * sizeof(float)));
    pair->release();
  }
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_PROGRAM_POINT_SIZE);
  gl_ready_ = true;
}

void MapView::upload() {
  instance_vbo_.bind();
  constexpr int kSlotBytes = VoxelInstances::kFloats * sizeof(float);
  if (pending_voxels_.reallocate) {
    instance_vbo_.allocate(voxels_.data().data(), voxels_.capacity() * kSlotBytes);
    ++voxel_buffer_stats_.reallocations;
    voxel_buffer_stats_.bytes += voxels_.capacity() * kSlotBytes;
  } else if (pending_voxels_.slot_count > 0) {
    instance_vbo_.write(pending_voxels_.first_slot * kSlotBytes, voxels_.data().data() + std::size_t(pending_voxels_.first_slot) * VoxelInstances::kFloats,
                        pending_voxels_.slot_count * kSlotBytes);
    ++voxel_buffer_stats_.partial_writes;
    voxel_buffer_stats_.bytes += pending_voxels_.slot_count * kSlotBytes;
  }
  pending_voxels_ = {};
  instance_count_ = layerVisible(MapLayer::kVoxels) ? voxels_.usedSlots() : 0;
  line_vbo_.bind();
  line_vbo_.allocate(lines_.data(), int(lines_.size() * sizeof(Vertex)));
  line_count_ = int(lines_.size());
  point_vbo_.bind();
  point_vbo_.allocate(points_.data(), int(points_.size() * sizeof(Vertex)));
  point_count_ = int(points_.size());
  uploaded_ = true;
}

void MapView::resizeGL(int, int) { dirty_ = true; }

QMatrix4x4 MapView::viewProjection() const {
  const float yaw = qDegreesToRadians(yaw_deg_), pitch = qDegreesToRadians(pitch_deg_);
  const QVector3D eye = target_ + distance_ * QVector3D(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                                                        std::sin(pitch));
  QMatrix4x4 view, projection;
  view.lookAt(eye, target_, QVector3D(0, 0, 1));
  projection.perspective(45.0f, float(width()) / float(std::max(1, height())), 0.1f, 500.0f);
  return projection * view;
}

void MapView::paintGL() {
  dirty_ = false;
  if (!uploaded_) upload();
  glClearColor(kBackground[0], kBackground[1], kBackground[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const QMatrix4x4 mvp = viewProjection();
  if (instance_count_ > 0) {
    cubes_.bind();
    cubes_.setUniformValue("u_mvp", mvp);
    cubes_.setUniformValue("u_size", float(snapshot_ ? snapshot_->voxel_size_m : 0.1));
    cube_vao_.bind();
    glDrawArraysInstanced(GL_TRIANGLES, 0, 36, instance_count_);
    cube_vao_.release();
  }
  plain_.bind();
  plain_.setUniformValue("u_mvp", mvp);
  plain_.setUniformValue("u_point_size", kFrontierPointSize);
  if (line_count_ > 0) {
    line_vao_.bind();
    glDrawArrays(GL_LINES, 0, line_count_);
    line_vao_.release();
  }
  if (point_count_ > 0) {
    point_vao_.bind();
    glDrawArrays(GL_POINTS, 0, point_count_);
    point_vao_.release();
  }
}

void MapView::mousePressEvent(QMouseEvent* e) {
  last_mouse_ = press_mouse_ = e->position().toPoint();
  if (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier)) {
    region_start_ = region_end_ = groundAt(e->position());
  }
}

std::optional<Vec3> MapView::groundAt(const QPointF& pixel) const {
  bool invertible = false;
  const QMatrix4x4 inverse = viewProjection().inverted(&invertible);
  if (!invertible) return std::nullopt;
  const float x = float(2.0 * pixel.x() / std::max(1, width()) - 1.0), y = float(1.0 - 2.0 * pixel.y() / std::max(1, height()));
  const QVector4D a = inverse * QVector4D(x, y, -1.0f, 1.0f), b = inverse * QVector4D(x, y, 1.0f, 1.0f);
  const Vec3 near(a.x() / a.w(), a.y() / a.w(), a.z() / a.w()), far(b.x() / b.w(), b.y() / b.w(), b.z() / b.w());
  const Vec3 d = far - near;
  if (std::abs(d.z()) < 1e-9) return std::nullopt;
  const double t = -near.z() / d.z();
  if (t < 0.0) return std::nullopt;
  return near + t * d;
}

void MapView::mouseReleaseEvent(QMouseEvent* e) {
  if (region_start_) {
    const std::optional<Vec3> end = groundAt(e->position());
    if (end) {
      const Vec3 a = region_start_->cwiseMin(*end), b = region_start_->cwiseMax(*end);
      if ((b - a).head<2>().minCoeff() > 0.2) emit regionDrawn(a.x(), a.y(), b.x(), b.y());
    }
    region_start_.reset();
    region_end_.reset();
    rebuild();
    return;
  }
  // A click (not a drag) picks the nearest pair.
  if (e->button() == Qt::LeftButton && (e->position().toPoint() - press_mouse_).manhattanLength() <= 3)
    emit pairPicked(pairAt(e->position().toPoint()));
}

std::optional<QPointF> MapView::toScreen(const Vec3& p) const {
  const QVector4D c = viewProjection() * QVector4D(float(p.x()), float(p.y()), float(p.z()), 1.0f);
  if (c.w() <= 1e-6f) return std::nullopt;
  return QPointF((c.x() / c.w() * 0.5 + 0.5) * width(), (0.5 - c.y() / c.w() * 0.5) * height());
}

std::optional<mission::PairSnapshot> MapView::pairAt(const QPoint& pixel) const {
  if (!snapshot_) return std::nullopt;
  constexpr double kPickRadiusPx = 12.0;
  auto distanceToSegment = [](const QPointF& q, const QPointF& a, const QPointF& b) {
    const QPointF ab = b - a;
    const double len2 = QPointF::dotProduct(ab, ab);
    const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    const QPointF d = q - (a + t * ab);
    return std::hypot(d.x(), d.y());
  };
  std::optional<mission::PairSnapshot> best;
  double best_px = kPickRadiusPx;
  for (const auto& p : snapshot_->pairs) {
    const auto a = toScreen(p.pair.first.position), b = toScreen(p.pair.second.position);
    if (!a || !b) continue;
    const double d = distanceToSegment(QPointF(pixel), *a, *b);
    if (d <= best_px) {
      best_px = d;
      best = p;
    }
  }
  return best;
}

void MapView::mouseMoveEvent(QMouseEvent* e) {
  const QPoint d = e->position().toPoint() - last_mouse_;
  last_mouse_ = e->position().toPoint();
  if (region_start_) {
    region_end_ = groundAt(e->position());
    rebuild();
    return;
  }
  if (e->buttons() & Qt::LeftButton) {
    yaw_deg_ -= 0.4f * d.x();
    pitch_deg_ = std::clamp(pitch_deg_ + 0.4f * d.y(), 5.0f, 89.0f);
  } else if (e->buttons() & (Qt::RightButton | Qt::MiddleButton)) {
    const float yaw = qDegreesToRadians(yaw_deg_);
    const QVector3D right(-std::sin(yaw), std::cos(yaw), 0.0f), forward(-std::cos(yaw), -std::sin(yaw), 0.0f);
    const float scale = 0.0015f * distance_;
    target_ += scale * (-d.x() * right + d.y() * forward);
    follow_ = false;
  }
  dirty_ = true;
}

void MapView::wheelEvent(QWheelEvent* e) {
  distance_ = std::clamp(distance_ * std::pow(0.999f, float(e->angleDelta().y())), 1.0f, 300.0f);
  dirty_ = true;
}

void MapView::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_T) {
    topView();
  } else if (e->key() == Qt::Key_F) {
    setFollow(!follow_);
  } else {
    QOpenGLWidget::keyPressEvent(e);
  }
}

}  // namespace parallax::widgets
