#include "widgets/pair_inspector.h"

#include <QLabel>
#include <QVBoxLayout>
#include <cmath>
#include <numbers>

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

PairInspector::PairInspector(QWidget* parent) : QWidget(parent) {
  label_ = new QLabel(this);
  label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  label_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(label_);
  showPair(std::nullopt);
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
