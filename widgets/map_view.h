#pragma once
// The 3-D map view (OpenGL 3.3 core): occupied voxels as instanced cubes coloured by height,
// frontier cells as points coloured per cluster, each frontier's best viewpoint pair as two
// small camera frusta joined by a segment coloured by its score (red 0 -> green >= 0.5),
// each drone with its field-of-view frustum, its planned trajectory (cyan) and flown track
// (orange), the hgrid cells that still need exploring as ground outlines in the colour of
// their drone (grey: unassigned). Orbit with the left button, pan with the right, zoom with
// the wheel; T gives the top view, F follows the first drone; a click picks a pair, Shift +
// drag draws a region on the ground. Buffers are rebuilt only when a new snapshot arrives,
// and the widget repaints at most 30 times a second.

#include <QElapsedTimer>
#include <QMatrix4x4>
#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWidget>
#include <QTimer>
#include <memory>
#include <optional>
#include <vector>

#include "core/mission/mission_snapshot.h"
#include "widgets/voxel_instances.h"

namespace parallax::widgets {

/// How the voxel instance buffer was updated (tests and the latency report).
struct VoxelBufferStats {
  int reallocations = 0;    // full uploads (the buffer grew)
  int partial_writes = 0;   // in-place updates of the changed slots
  long long bytes = 0;      // uploaded in total
};

enum class MapLayer { kVoxels, kFrontiers, kPairs, kTrajectories, kBox, kHGrid };

class MapView : public QOpenGLWidget, protected QOpenGLExtraFunctions {
  Q_OBJECT
 public:
  const VoxelBufferStats& voxelBufferStats() const { return voxel_buffer_stats_; }
  explicit MapView(QWidget* parent = nullptr);
  ~MapView() override;

  void showSnapshot(std::shared_ptr<const mission::MissionSnapshot> snapshot);
  void setLayerVisible(MapLayer layer, bool visible);
  bool layerVisible(MapLayer layer) const;
  void topView();
  void setFollow(bool follow);
  /// The ground point (z = 0) under a widget pixel (nullopt: the ray misses the ground).
  std::optional<Vec3> groundAt(const QPointF& pixel) const;
  /// Where a world point appears in the widget (nullopt: behind the camera).
  std::optional<QPointF> toScreen(const Vec3& p) const;
  /// The pair whose drawn segment or frusta pass nearest to a widget pixel (within 12 px).
  std::optional<mission::PairSnapshot> pairAt(const QPoint& pixel) const;


  /// The colour a voxel at height z gets in a box from z0 to z1 (tests check rendered pixels).
  static QVector3D heightColour(double z, double z0, double z1);
  static constexpr float kBackground[3] = {0.11f, 0.12f, 0.14f};

 signals:
  void pairPicked(const std::optional<parallax::mission::PairSnapshot>& pair);
  /// Shift + drag drew a rectangle on the ground: (x0, y0) - (x1, y1), x0 <= x1, y0 <= y1.
  void regionDrawn(double x0, double y0, double x1, double y1);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  struct Vertex {
    float x, y, z, r, g, b;
  };
  void rebuild();
  void upload();
  QMatrix4x4 viewProjection() const;
  void addLine(std::vector<Vertex>& out, const Vec3& a, const Vec3& b, const QVector3D& c) const;
  void addFrustum(std::vector<Vertex>& out, const Vec3& p, double yaw, double size, const QVector3D& c) const;

  std::shared_ptr<const mission::MissionSnapshot> snapshot_;
  bool layers_[6] = {true, true, true, true, true, true};
  // Camera: orbit about `target_`.
  QVector3D target_{7.5f, 7.5f, 0.0f};
  float yaw_deg_ = -60.0f, pitch_deg_ = 50.0f, distance_ = 22.0f;
  bool follow_ = false;
  QPoint last_mouse_, press_mouse_;
  bool framed_ = false;
  std::optional<Vec3> region_start_, region_end_;  // the rectangle being drawn  // the camera has been fitted to the first snapshot's box

  // CPU-side geometry: voxels in stable slots (only changes are uploaded), lines and points
  // rebuilt per snapshot; uploaded in paintGL.
  VoxelInstances voxels_;
  VoxelInstances::Upload pending_voxels_;
  VoxelBufferStats voxel_buffer_stats_;
  std::vector<Vertex> lines_, points_;
  bool dirty_ = false, uploaded_ = false;
  QTimer repaint_;                // caps redraws at 30 Hz

  bool gl_ready_ = false;
  QOpenGLShaderProgram cubes_, plain_;
  QOpenGLVertexArrayObject cube_vao_, line_vao_, point_vao_;
  QOpenGLBuffer cube_vbo_{QOpenGLBuffer::VertexBuffer}, instance_vbo_{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer line_vbo_{QOpenGLBuffer::VertexBuffer}, point_vbo_{QOpenGLBuffer::VertexBuffer};
  int instance_count_ = 0, line_count_ = 0, point_count_ = 0;
};

}  // namespace parallax::widgets
