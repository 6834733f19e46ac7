#pragma once
// The viewpoint-pair inspector: every factor of the reconstructability heuristic of the pair
// picked in the map view (h = w1(a) w2(d) w3(a) w4(theta) |C1 n C2| / |C1 u C2|) and its two
// poses, so an engineer can see why the planner chose it; and for a flown pair (picked from
// the list) its two images, the correspondences its depth implies, the depth image and the
// points that went into the map, to see why it gave a good or a bad depth map.

#include <QImage>
#include <QWidget>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "core/mission/mission_snapshot.h"

class QComboBox;
class QLabel;

namespace parallax::widgets {

/// A flown pair's images, rendered by the mission's thread on request.
struct FlownPairImages {
  std::shared_ptr<const mission::FlownPair> pair;
  QImage reference, other;
  std::vector<std::array<float, 4>> matches;  // u_ref, v_ref, u_other, v_other (pixels)
};

class PairInspector : public QWidget {
  Q_OBJECT
 public:
  explicit PairInspector(QWidget* parent = nullptr);
  void showPair(const std::optional<mission::PairSnapshot>& pair);
  /// Refreshes the list of flown pairs (keeps the selection).
  void showFlownPairs(const std::vector<std::shared_ptr<const mission::FlownPair>>& pairs);
  /// The images of the selected flown pair arrived.
  void showFlownImages(const FlownPairImages& images);
  QString text() const;
  QString flownText() const;
  /// The composed picture (both views with the correspondences, the depth below); null before any.
  QImage flownPicture() const { return picture_; }
  int flownCount() const;
  void selectFlown(int index);

 signals:
  /// The operator picked a flown pair: its images are wanted.
  void flownPairRequested(std::shared_ptr<const parallax::mission::FlownPair> pair);

 private:
  QLabel* label_;
  QComboBox* flown_list_;
  QLabel* flown_text_;
  QLabel* flown_image_;
  QImage picture_;
  std::vector<std::shared_ptr<const mission::FlownPair>> flown_;
};

}  // namespace parallax::widgets

Q_DECLARE_METATYPE(parallax::widgets::FlownPairImages)
