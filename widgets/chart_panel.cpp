#include "widgets/chart_panel.h"

#include <QChart>
#include <QChartView>
#include <QLegend>
#include <QLineSeries>
#include <QValueAxis>
#include <QVBoxLayout>
#include <algorithm>

namespace parallax::widgets {

namespace {
constexpr double kSamplePeriodS = 1.0;
constexpr int kMinimumHeightPx = 200;  // room for the axis labels
}  // namespace

ChartPanel::ChartPanel(QWidget* parent) : QWidget(parent) {
  chart_ = new QChart;
  total_ = new QLineSeries(chart_);
  total_->setName(tr("all drones"));
  chart_->addSeries(total_);
  time_axis_ = new QValueAxis(chart_);
  time_axis_->setTitleText(tr("mission time (s)"));
  time_axis_->setRange(0, 60);
  volume_axis_ = new QValueAxis(chart_);
  volume_axis_->setTitleText(tr("explored (m³)"));
  volume_axis_->setRange(0, 1);
  chart_->addAxis(time_axis_, Qt::AlignBottom);
  chart_->addAxis(volume_axis_, Qt::AlignLeft);
  total_->attachAxis(time_axis_);
  total_->attachAxis(volume_axis_);
  chart_->legend()->setAlignment(Qt::AlignBottom);
  auto* view = new QChartView(chart_, this);
  view->setMinimumHeight(kMinimumHeightPx);
  view->setRenderHint(QPainter::Antialiasing);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view);
}

void ChartPanel::addSample(double sim_time_s, double total_m3, const std::vector<double>& per_drone_m3) {
  if (sim_time_s < last_t_ + kSamplePeriodS) return;
  last_t_ = sim_time_s;
  // One series per drone, created as drones appear (a single drone's equals the total).
  while (per_drone_m3.size() > 1 && drones_.size() < per_drone_m3.size()) {
    auto* s = new QLineSeries(chart_);
    s->setName(tr("drone %1").arg(drones_.size()));
    chart_->addSeries(s);
    s->attachAxis(time_axis_);
    s->attachAxis(volume_axis_);
    drones_.push_back(s);
  }
  total_->append(sim_time_s, total_m3);
  for (std::size_t k = 0; k < drones_.size() && k < per_drone_m3.size(); ++k) drones_[k]->append(sim_time_s, per_drone_m3[k]);
  max_volume_ = std::max(max_volume_, total_m3);
  time_axis_->setRange(0, std::max(60.0, sim_time_s));
  volume_axis_->setRange(0, 1.05 * max_volume_);
}

void ChartPanel::clear() {
  total_->clear();
  for (QLineSeries* s : drones_) {
    chart_->removeSeries(s);
    delete s;
  }
  drones_.clear();
  last_t_ = -1e9;
  max_volume_ = 1.0;
  time_axis_->setRange(0, 60);
  volume_axis_->setRange(0, 1);
}

int ChartPanel::sampleCount() const { return static_cast<int>(total_->count()); }

}  // namespace parallax::widgets
