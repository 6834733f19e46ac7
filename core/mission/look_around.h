#pragma once
// The look-around scan: viewpoint pairs on every side of the drone, from where it hovers.
//
// A drone that knows only the direction it faced when it took off may find no frontier it can
// reach: measured on random indoor halls, a start facing a wall 2 m away ended the mission at
// 1.4 s with 1.6 % explored, on the oracle's depth as on the pairs'. The scan turns the camera
// to `headings` directions around the drone, and at each takes a pair with a vertical baseline
// (capture, climb or descend `vertical_baseline_m` with the yaw held, capture): the take-off
// pair's geometry, all around. Heights alternate between the scan's and one baseline below it
// (above, where the floor is too near), so each heading costs one hop and one turn.
//
// Flown after the take-off pair (whose heading it covers), and where every frontier left is
// failing, once per place, before the drone gives them up: new depth gives them their
// attempts back.
//
// Thread contract: a value type; the agent that flies it owns it.

#include <cstdint>

#include "core/common/params.h"
#include "core/common/pose.h"

namespace parallax::mission {

struct LookAroundParams {
  bool at_take_off = true;           // right after the take-off pair
  bool when_stranded = true;         // before frontiers that keep failing are given up
  int headings = 6;                  // around the drone: 60 deg apart for the 69.6 deg camera
  double vertical_baseline_m = 0.45; // inside the take-off column (its radius is 0.5 m)
  double min_height_m = 0.3;         // no view lower than this above the take-off spot (the body on the ground)
  double place_radius_m = 1.0;       // no second scan this close to one flown
  double turn_timeout_s = 6.0;       // capture anyway after this long turning

  void visit(ParamVisitor& v);
  void validate() const;
};

class LookAround {
 public:
  // After the last heading, kBack flies to the height the scan began at (where the drone's
  // surroundings are known: below the flight height lies the floor no camera has seen).
  enum class Step : std::uint8_t { kTurn, kCaptureFirst, kHop, kCaptureSecond, kBack, kDone };

  /// A scan from `centre`; `skip_first` leaves out the heading `first_yaw_rad` (the take-off
  /// pair looked there). `floor_z` is the height the lower views keep min_height_m above.
  LookAround(const Vec3& centre, double first_yaw_rad, bool skip_first, double floor_z, const LookAroundParams& params);

  Step step() const { return step_; }
  /// The heading of the current pair.
  double yaw() const;
  /// Where the current pair's second view is taken: straight above or below `from`.
  Vec3 hopGoal(const Vec3& from) const;
  /// The current step is done: on to the next (after a second view, the next heading; after
  /// the last, kDone: the agent flies kBack itself when awayFromHeight).
  void next();
  /// The current heading cannot be flown (its hop was rejected): on to the next.
  void skipHeading();
  /// After the last heading: true when `at` is off the scan's height, and kBack should fly to it.
  bool awayFromHeight(const Vec3& at) const;
  /// kDone -> kBack.
  void back() { step_ = Step::kBack; }
  /// kBack: the scan's own height, above or below `from`.
  Vec3 backGoal(const Vec3& from) const { return Vec3(from.x(), from.y(), centre_.z()); }
  int headingsLeft() const { return headings_ - heading_; }
  const Vec3& centre() const { return centre_; }

 private:
  Vec3 centre_;
  double first_yaw_;
  double floor_z_;
  LookAroundParams params_;
  int heading_ = 0;
  int headings_ = 0;
  Step step_ = Step::kTurn;
};

}  // namespace parallax::mission
