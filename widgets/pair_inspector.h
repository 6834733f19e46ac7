#pragma once
// The viewpoint-pair inspector: every factor of the reconstructability heuristic of the pair
// picked in the map view (h = w1(a) w2(d) w3(a) w4(theta) |C1 n C2| / |C1 u C2|) and its two
// poses, so an engineer can see why the planner chose it.

#include <QWidget>
#include <optional>

#include "core/mission/mission_snapshot.h"

class QLabel;

namespace parallax::widgets {

class PairInspector : public QWidget {
  Q_OBJECT
 public:
  explicit PairInspector(QWidget* parent = nullptr);
  void showPair(const std::optional<mission::PairSnapshot>& pair);
  QString text() const;

 private:
  QLabel* label_;
};

}  // namespace parallax::widgets
