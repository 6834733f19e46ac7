#include "widgets/pair_inspector.h"

#include <QComboBox>
#include <QLabel>
#include <QPainter>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "widgets/qt_text.h"

namespace parallax::widgets {

namespace {
QString degrees(double rad) { return QString("%1°").arg(rad * 180.0 / std::numbers::pi, 0, 'f', 1); }
QString pose(const exploration::Viewpoint& v) {
  return QString("(%1, %2, %3) m, yaw %4")
      .arg(v.position.x(), 0, 'f', 2)
      .arg(v.position.y(), 0, 'f', 2)
      .arg(v.position.z(), 0, 'f', 2)
      .arg(degrees(v.yaw_rad));
}
}  // namespace

namespace {
QString describe(const mission::FlownPair& p) {
  const QString depth = !p.depth_ready ? QObject::tr("depth pending") : p.depth_ok ? QObject::tr("depth ok") : QObject::tr("depth failed");
  const QString where = p.frontier_id >= 0 ? QObject::tr("frontier %1").arg(p.frontier_id) : qText(enumName<perception::PairKind>(p.kind, perception::kPairKindNames));
  return QObject::tr("t = %1 s  uav %2  %3  (%4)").arg(p.time_s, 0, 'f', 1).arg(p.uav).arg(where).arg(depth);
}

// Depth in false colour: near red to far blue; no estimate black, free rays dark grey.
QImage depthPicture(const DepthImage& d) {
  QImage img(d.width(), d.height(), QImage::Format_RGB32);
  for (int y = 0; y < d.height(); ++y) {
    for (int x = 0; x < d.width(); ++x) {
      const float z = d.at(x, y);
      QColor c(0, 0, 0);
      if (std::isinf(z)) {
        c = QColor(60, 60, 60);
      } else if (z > 0.0f) {
        const double t = std::clamp(double(z) / 5.0, 0.0, 1.0);  // 0-5 m: the ray length of the map
        c = QColor::fromHsvF(0.66 * t, 0.9, 0.95);
      }
      img.setPixel(x, y, c.rgb());
    }
  }
  return img;
}
}  // namespace

PairInspector::PairInspector(QWidget* parent) : QWidget(parent) {
  label_ = new QLabel(this);
  label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  label_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  flown_list_ = new QComboBox(this);
  flown_list_->setObjectName("flown_pairs");
  flown_list_->setPlaceholderText(tr("Flown pairs"));
  flown_text_ = new QLabel(this);
  flown_text_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  flown_image_ = new QLabel(this);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(label_);
  layout->addWidget(flown_list_);
  layout->addWidget(flown_text_);
  layout->addWidget(flown_image_, 1);
  connect(flown_list_, &QComboBox::activated, this, [this](int index) { selectFlown(index); });
  showPair(std::nullopt);
}

int PairInspector::flownCount() const { return static_cast<int>(flown_.size()); }

QString PairInspector::flownText() const { return flown_text_->text(); }

void PairInspector::selectFlown(int index) {
  if (index < 0 || index >= flownCount()) return;
  flown_list_->setCurrentIndex(index);
  flown_text_->setText(tr("rendering the two views…"));
  emit flownPairRequested(flown_[static_cast<std::size_t>(index)]);
}

void PairInspector::showFlownPairs(const std::vector<std::shared_ptr<const mission::FlownPair>>& pairs) {
  if (pairs.size() == flown_.size() && std::equal(pairs.begin(), pairs.end(), flown_.begin())) return;
  const int current = flown_list_->currentIndex();
  flown_ = pairs;
  flown_list_->clear();
  for (const auto& p : flown_) flown_list_->addItem(describe(*p));
  if (current >= 0 && current < flownCount()) flown_list_->setCurrentIndex(current);
}

void PairInspector::showFlownImages(const FlownPairImages& images) {
  if (!images.pair || images.reference.isNull() || images.other.isNull()) return;
  const mission::FlownPair& p = *images.pair;
  // Both views side by side at half size, the implied correspondences as lines across.
  constexpr double kScale = 0.5;
  const int w = int(images.reference.width() * kScale), h = int(images.reference.height() * kScale);
  const QImage depth = p.depth_preview.empty() ? QImage() : depthPicture(p.depth_preview).scaled(w, h);
  QImage picture(2 * w, depth.isNull() ? h : 2 * h, QImage::Format_RGB32);
  picture.fill(Qt::black);
  QPainter painter(&picture);
  painter.drawImage(QRect(0, 0, w, h), images.reference);
  painter.drawImage(QRect(w, 0, w, h), images.other);
  if (!depth.isNull()) painter.drawImage(QRect(0, h, w, h), depth);
  painter.setPen(QPen(QColor(80, 255, 120), 1));
  for (const auto& m : images.matches)
    painter.drawLine(QPointF(m[0] * kScale, m[1] * kScale), QPointF(w + m[2] * kScale, m[3] * kScale));
  painter.setPen(Qt::white);
  painter.drawText(QPoint(6, 14), tr("reference view"));
  painter.drawText(QPoint(w + 6, 14), tr("other view"));
  if (!depth.isNull()) painter.drawText(QPoint(6, h + 14), tr("estimated depth (red near, blue 5 m)"));
  painter.end();
  picture_ = picture;
  flown_image_->setPixmap(QPixmap::fromImage(picture).scaledToWidth(std::max(200, flown_image_->width()), Qt::SmoothTransformation));
  const Vec3 baseline = p.T_W_C_other.translation() - p.T_W_C_reference.translation();
  QString t = describe(p) + "\n";
  t += tr("baseline %1 m (estimated poses)\n").arg(baseline.norm(), 0, 'f', 2);
  if (!p.depth_ready) {
    t += tr("depth not back yet");
  } else if (!p.depth_ok) {
    t += tr("depth failed: %1").arg(QString::fromStdString(p.detail));
  } else {
    t += tr("valid depth %1 %   %2 points into the map   %3 voxels changed\n")
             .arg(100.0 * p.valid_fraction, 0, 'f', 1)
             .arg(p.surface_points)
             .arg(p.changed_voxels);
    t += tr("%1 correspondences shown (from the depth and the two poses)").arg(images.matches.size());
  }
  flown_text_->setText(t);
}

QString PairInspector::text() const { return label_->text(); }

void PairInspector::showPair(const std::optional<mission::PairSnapshot>& pair) {
  if (!pair) {
    label_->setText(tr("Click a viewpoint pair in the map."));
    return;
  }
  const exploration::ViewpointPair& p = pair->pair;
  const exploration::PairScore& s = p.score;
  QString t;
  t += tr("frontier %1, %2 pair\n").arg(pair->frontier_id).arg(p.sampled_by == exploration::SamplingMode::kLine ? "line" : "uniform");
  t += tr("score h = %1\n").arg(s.h, 0, 'f', 3);
  t += tr("parallax α = %1   w1 = %2   w3 = %3\n").arg(degrees(s.alpha_rad)).arg(s.w1, 0, 'f', 3).arg(s.w3, 0, 'f', 3);
  t += tr("distance d = %1 m   w2 = %2\n").arg(s.d_m, 0, 'f', 2).arg(s.w2, 0, 'f', 3);
  t += tr("θ1 = %1   θ2 = %2   w4 = %3\n").arg(degrees(s.theta1_rad)).arg(degrees(s.theta2_rad)).arg(s.w4, 0, 'f', 3);
  t += tr("overlap |C1∩C2|/|C1∪C2| = %1\n").arg(s.overlap, 0, 'f', 3);
  t += tr("first view   %1 (%2 cells)\n").arg(pose(p.first)).arg(p.first.visible.size());
  if (!p.single) t += tr("second view  %1 (%2 cells)\n").arg(pose(p.second)).arg(p.second.visible.size());
  t += tr("baseline %1 m").arg((p.second.position - p.first.position).norm(), 0, 'f', 2);
  label_->setText(t);
}

}  // namespace parallax::widgets
