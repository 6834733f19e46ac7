#include "widgets/fleet_panel.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollBar>
#include <QTableWidget>
#include <QVBoxLayout>

#include "widgets/qt_text.h"

namespace parallax::widgets {

FleetPanel::FleetPanel(QWidget* parent) : QWidget(parent) {
  table_ = new QTableWidget(0, kColumnCount, this);
  table_->setHorizontalHeaderLabels({tr("Drone"), tr("Mode"), tr("Task"), tr("Link"), tr("Pose"), tr("Battery"), tr("Speed"),
                                     tr("Height"), tr("Pairs")});
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  // Room for a three-drone fleet without scrolling: the header, three rows and the scroll bar.
  constexpr int kVisibleRows = 3;
  table_->setMinimumHeight(table_->horizontalHeader()->sizeHint().height() +
                           kVisibleRows * table_->verticalHeader()->defaultSectionSize() + table_->horizontalScrollBar()->sizeHint().height() + 4);
  pause_ = new QPushButton(tr("Pause"), this);
  resume_ = new QPushButton(tr("Resume"), this);
  auto* pause_all = new QPushButton(tr("Pause all"), this);
  auto* resume_all = new QPushButton(tr("Resume all"), this);
  auto* return_home = new QPushButton(tr("Return home"), this);
  auto* land = new QPushButton(tr("Land"), this);
  return_home->setObjectName("return_home");
  land->setObjectName("land");
  confirm = [this](const QString& question) {
    return QMessageBox::question(this, tr("Confirm"), question) == QMessageBox::Yes;
  };
  connect(return_home, &QPushButton::clicked, this, [this] {
    const int d = selectedDrone();
    if (d >= 0 && confirm(tr("Drone %1: stop exploring, fly back to the take-off point and land?").arg(d))) emit returnHomeRequested(d);
  });
  connect(land, &QPushButton::clicked, this, [this] {
    const int d = selectedDrone();
    if (d >= 0 && confirm(tr("Drone %1: land where it is now? Nothing has checked the ground below.").arg(d))) emit landRequested(d);
  });
  auto* clear_region = new QPushButton(tr("Clear region"), this);
  clear_region->setObjectName("clear_region");
  clear_region->setToolTip(tr("Shift + drag on the map assigns a region to the selected drone"));
  connect(clear_region, &QPushButton::clicked, this, [this] {
    if (selectedDrone() >= 0) emit clearRegionRequested(selectedDrone());
  });
  pause_->setObjectName("pause");
  resume_->setObjectName("resume");
  pause_all->setObjectName("pause_all");
  resume_all->setObjectName("resume_all");
  auto* buttons = new QHBoxLayout;
  for (QPushButton* b : {pause_, resume_, pause_all, resume_all}) buttons->addWidget(b);
  auto* more = new QHBoxLayout;
  for (QPushButton* b : {return_home, land, clear_region}) more->addWidget(b);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(table_);
  layout->addLayout(buttons);
  layout->addLayout(more);
  connect(pause_, &QPushButton::clicked, this, [this] {
    if (selectedDrone() >= 0) emit pauseRequested(selectedDrone(), true);
  });
  connect(resume_, &QPushButton::clicked, this, [this] {
    if (selectedDrone() >= 0) emit pauseRequested(selectedDrone(), false);
  });
  connect(pause_all, &QPushButton::clicked, this, [this] {
    for (int id : ids_) emit pauseRequested(id, true);
  });
  connect(resume_all, &QPushButton::clicked, this, [this] {
    for (int id : ids_) emit pauseRequested(id, false);
  });
}

int FleetPanel::selectedDrone() const {
  const int row = table_->currentRow();
  if (row >= 0 && row < static_cast<int>(ids_.size())) return ids_[row];
  return ids_.size() == 1 ? ids_.front() : -1;  // a single drone needs no selection
}

QString FleetPanel::cellText(int row, int column) const {
  const QTableWidgetItem* item = table_->item(row, column);
  return item ? item->text() : QString();
}

void FleetPanel::showSnapshot(const mission::MissionSnapshot& snapshot) {
  const int rows = static_cast<int>(snapshot.drones.size());
  if (table_->rowCount() != rows) table_->setRowCount(rows);
  ids_.clear();
  for (int r = 0; r < rows; ++r) {
    const mission::DroneSnapshot& d = snapshot.drones[r];
    ids_.push_back(d.id);
    const QString values[kColumnCount] = {
        QString::number(d.id),
        d.paused ? tr("paused") : qText(mission::phaseName(d.phase)),
        QString::fromStdString(d.task),
        qText(linkStatusName(d.link)),
        QString::fromStdString(d.odometry),
        QString("%1 %").arg(d.battery_percent, 0, 'f', 0),
        QString("%1 m/s").arg(d.velocity_W.norm(), 0, 'f', 2),
        QString("%1 m").arg(d.height_m, 0, 'f', 1),
        QString::number(d.pairs_completed)};
    for (int c = 0; c < kColumnCount; ++c) {
      QTableWidgetItem* item = table_->item(r, c);
      if (!item) {
        item = new QTableWidgetItem;
        table_->setItem(r, c, item);
      }
      if (item->text() != values[c]) item->setText(values[c]);
    }
  }
}

}  // namespace parallax::widgets
