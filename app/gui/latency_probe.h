#pragma once
// Measures how late the GUI thread's event loop serves a 10 ms timer: the operator-facing
// responsiveness figure (the issue asks for p99 < 50 ms while a mission runs).

#include <QElapsedTimer>
#include <QTimer>
#include <algorithm>
#include <vector>

namespace parallax::app {

class LatencyProbe {
 public:
  static constexpr int kPeriodMs = 10;
  void start() {
    clock_.start();
    last_ms_ = 0;
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      const qint64 now = clock_.elapsed();
      late_ms_.push_back(double(std::max<qint64>(0, now - last_ms_ - kPeriodMs)));
      last_ms_ = now;
    });
    timer_.setTimerType(Qt::PreciseTimer);
    timer_.start(kPeriodMs);
  }
  /// Quantile q in [0, 1] of the lateness, in ms.
  double quantile(double q) const {
    if (late_ms_.empty()) return 0.0;
    std::vector<double> v = late_ms_;
    const auto k = static_cast<std::size_t>(q * double(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[k];
  }
  std::size_t samples() const { return late_ms_.size(); }

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 last_ms_ = 0;
  std::vector<double> late_ms_;
};

}  // namespace parallax::app
