#pragma once
// Explored fraction over mission time (Qt Charts), sampled from the snapshots at most once per
// simulated second.

#include <QWidget>

class QLineSeries;
class QValueAxis;
class QChart;

namespace parallax::widgets {

class ChartPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ChartPanel(QWidget* parent = nullptr);
  void addSample(double sim_time_s, double explored_fraction);
  void clear();
  int sampleCount() const;

 private:
  QLineSeries* explored_;
  QValueAxis* time_axis_;
  QValueAxis* fraction_axis_;
  double last_t_ = -1e9;
};

}  // namespace parallax::widgets
