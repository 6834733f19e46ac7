#pragma once
// Explored volume over mission time (Qt Charts): the fleet's total known volume and what each
// drone's own depth added, sampled from the snapshots at most once per simulated second.

#include <QWidget>
#include <vector>

class QLineSeries;
class QValueAxis;
class QChart;

namespace parallax::widgets {

class ChartPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ChartPanel(QWidget* parent = nullptr);
  /// `per_drone_m3[k]`: the volume drone k's depth made known so far.
  void addSample(double sim_time_s, double total_m3, const std::vector<double>& per_drone_m3);
  void clear();
  int sampleCount() const;
  int droneSeries() const { return static_cast<int>(drones_.size()); }

 private:
  QChart* chart_;
  QLineSeries* total_;
  std::vector<QLineSeries*> drones_;
  QValueAxis* time_axis_;
  QValueAxis* volume_axis_;
  double last_t_ = -1e9;
  double max_volume_ = 1.0;
};

}  // namespace parallax::widgets
