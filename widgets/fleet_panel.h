#pragma once
// The fleet panel: one row per drone (mode, task, link, battery, speed, height, pairs) and the
// operator's Pause / Resume buttons, for the selected drone and for all. It shows what the
// last snapshot says; a pause request shows as "paused" once the mission confirms it.

#include <QWidget>
#include <functional>
#include <memory>

#include "core/mission/mission_snapshot.h"

class QTableWidget;
class QPushButton;

namespace parallax::widgets {

class FleetPanel : public QWidget {
  Q_OBJECT
 public:
  explicit FleetPanel(QWidget* parent = nullptr);
  void showSnapshot(const mission::MissionSnapshot& snapshot);
  /// The row of drone `id`'s text in `column` (tests, accessibility).
  QString cellText(int row, int column) const;
  int selectedDrone() const;

  enum Column { kId, kPhase, kTask, kLink, kPose, kBattery, kSpeed, kHeight, kPairs, kColumnCount };

 signals:
  void pauseRequested(int drone, bool paused);
  void clearRegionRequested(int drone);
  /// After the operator confirmed (see confirm()).
  void returnHomeRequested(int drone);
  void landRequested(int drone);

 public:
  /// Asks the operator to confirm a command; replaceable so tests need no modal dialog.
  std::function<bool(const QString& question)> confirm;

 private:
  QTableWidget* table_;
  QPushButton* pause_;
  QPushButton* resume_;
  std::vector<int> ids_;
};

}  // namespace parallax::widgets
