#include "widgets/chart_panel.h"

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QValueAxis>
#include <QVBoxLayout>
#include <algorithm>

namespace parallax::widgets {

namespace {
constexpr double kSamplePeriodS = 1.0;
constexpr int kMinimumHeightPx = 200;  // room for the axis labels
}

ChartPanel::ChartPanel(QWidget* parent) : QWidget(parent) {
  auto* chart = new QChart;
  explored_ = new QLineSeries(chart);
  explored_->setName(tr("explored (all drones)"));
  chart->addSeries(explored_);
  time_axis_ = new QValueAxis(chart);
  time_axis_->setTitleText(tr("mission time (s)"));
  time_axis_->setRange(0, 60);
  fraction_axis_ = new QValueAxis(chart);
  fraction_axis_->setTitleText(tr("explored (%)"));
  fraction_axis_->setRange(0, 100);
  chart->addAxis(time_axis_, Qt::AlignBottom);
  chart->addAxis(fraction_axis_, Qt::AlignLeft);
  explored_->attachAxis(time_axis_);
  explored_->attachAxis(fraction_axis_);
  chart->legend()->setVisible(false);
  auto* view = new QChartView(chart, this);
  view->setMinimumHeight(kMinimumHeightPx);
  view->setRenderHint(QPainter::Antialiasing);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view);
}

void ChartPanel::addSample(double sim_time_s, double explored_fraction) {
  if (sim_time_s < last_t_ + kSamplePeriodS) return;
  last_t_ = sim_time_s;
  explored_->append(sim_time_s, 100.0 * explored_fraction);
  time_axis_->setRange(0, std::max(60.0, sim_time_s));
}

void ChartPanel::clear() {
  explored_->clear();
  last_t_ = -1e9;
  time_axis_->setRange(0, 60);
}

int ChartPanel::sampleCount() const { return static_cast<int>(explored_->count()); }

}  // namespace parallax::widgets
